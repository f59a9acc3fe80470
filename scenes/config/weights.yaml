# Criteria weights, thresholds and normalisation scales (CriteriaWeights).
# These are the defaults of src/scene/params.hpp. Format: docs/formats.md.
weights:                        # dimensionless, >= 0, sum > 0
  clearance: 1.0                # object clearance
  centroid_distance: 1.0        # gripper centre to object centroid
  height: 1.0                   # grasp height
  angle_stddev: 1.0             # surface-angle standard deviation
  clearance_deviation: 1.0      # maximum clearance deviation
  surface_contact: 1.0          # extrusions touched
clearance_min: 0.003            # m: a smaller gap eliminates the candidate
clearance_max: 0.03             # m: the normalised clearance peaks here, degrades beyond
centroid_distance_scale: 0.1    # m: distance at which the normalised value reaches 0
height_scale: 0.3               # m: grasp height at which the normalised value reaches 1
angle_stddev_scale: 0.5         # rad: stddev at which the normalised value reaches 0
clearance_deviation_scale: 0.03 # m: deviation at which the normalised value reaches 0
surface_contact_scale: 10.0     # extrusions at which the normalised value reaches 1
contact_tolerance: 0.003        # m: an extrusion this close to a closed finger face touches it
min_score: 0.0                  # accept only candidates ranking above this
plan:                           # candidate generation and ray sampling (PlanParams)
  tip_clearance: 0.005          # m: gap kept between the finger tips / lower finger edge and the surface below
  pad_rays_across: 5            # rays per finger pad along its width (x_G), >= 1
  pad_rays_along: 7             # rays per finger pad along its length (z_G), >= 1
  threads: 0                    # evaluation threads; 0 = hardware concurrency capped at 2
