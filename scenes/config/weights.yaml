# Criteria weights, thresholds and normalisation scales (CriteriaWeights).
# These are the defaults of src/scene/params.hpp. Format: docs/formats.md.
weights:                        # dimensionless, >= 0, sum > 0
  clearance: 1.0                # object clearance
  centroid_distance: 1.0        # gripper centre to object centroid
  height: 1.0                   # grasp height
  angle_stddev: 1.0             # surface-angle standard deviation
  clearance_deviation: 1.0      # maximum clearance deviation
  surface_contact: 1.0          # extrusions touched
  friction_alignment: 0.0       # worst contact angle vs the friction cone (not in the paper: 0 keeps its ranking)
  gravity_torque: 0.0           # gravity lever arm about the closing axis (not in the paper: 0 keeps its ranking)
  wrench_quality: 0.0           # Ferrari-Canny epsilon of the predicted pad contacts (not in the paper: 0 keeps its ranking)
  contact_area: 0.0             # predicted pad contact area, the smaller side (not in the paper: 0 keeps its ranking)
  grasp_depth: 0.0              # object extent between the pads along the approach (not in the paper: 0 keeps its ranking)
clearance_min: 0.003            # m: a smaller gap eliminates the candidate
clearance_max: 0.03             # m: the normalised clearance peaks here, degrades beyond
centroid_distance_scale: 0.1    # m: distance at which the normalised value reaches 0
height_scale: 0.3               # m: grasp height at which the normalised value reaches 1
angle_stddev_scale: 0.5         # rad: stddev at which the normalised value reaches 0
clearance_deviation_scale: 0.03 # m: deviation at which the normalised value reaches 0
surface_contact_scale: 10.0     # extrusions at which the normalised value reaches 1
contact_tolerance: 0.003        # m: an extrusion this close to a closed finger face touches it
min_score: 0.0                  # accept only candidates ranking above this
friction_alignment_scale: 1.0   # worst contact angle / atan(friction) at which the normalised value reaches 0
gravity_torque_scale: 0.05      # m: gravity lever arm about the closing axis at which the normalised value reaches 0
wrench_quality_scale: 0.5       # wrench-space epsilon at which the normalised value reaches 1
contact_area_scale: 0.0014      # m^2: pad contact area at which the normalised value reaches 1 (one default pad)
grasp_depth_scale: 0.07         # m: grasp depth at which the normalised value reaches 1 (the default finger length)
grooved_angle_stddev_factor: 2.0        # grooved fingers: angle_stddev_scale x this (a V-groove centres round faces)
padded_clearance_deviation_factor: 2.0  # padded fingers: clearance_deviation_scale x this (a pad conforms)
plan:                           # candidate generation and ray sampling (PlanParams)
  tip_clearance: 0.005          # m: gap kept between the finger tips / lower finger edge and the surface below
  palm_clearance: 0.005         # m: gap kept between the palm and the object's modelled top (top grasps)
  pad_rays_across: 5            # rays per finger pad along its width (x_G), >= 1
  pad_rays_along: 7             # rays per finger pad along its length (z_G), >= 1
  threads: 0                    # evaluation threads; 0 = hardware concurrency capped at 2
  exhaustive: false             # true: evaluate every candidate fully (no pruning; same bests, slower)
