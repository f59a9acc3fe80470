#pragma once
/// Parameters of every stage: plain structs with documented defaults and
/// units, loaded and validated in one place (parsing/load.hpp).
#include <cstdint>
#include <string>

namespace graspcell {

/// Rendering noise and OpenCV StereoSGBM settings (`sensor:` in a scene file).
struct SensorParams {
  double noise_stddev = 2.0;   ///< Gaussian image noise, grey levels (0..255), >= 0
  int num_disparities = 128;   ///< SGBM search range, px, positive multiple of 16
  int min_disparity = 0;       ///< px
  int block_size = 5;          ///< SGBM block, px, odd, 1..11
  int p1_per_channel = 8;      ///< P1 = p1_per_channel * block_size^2
  int p2_per_channel = 32;     ///< P2 = p2_per_channel * block_size^2 (> P1)
  int uniqueness = 10;         ///< percent
  int speckle_window = 100;    ///< px, 0 disables speckle filtering
  int speckle_range = 2;       ///< px
  int disp12_max_diff = 1;     ///< px, left-right consistency; < 0 disables
  int pre_filter_cap = 63;     ///< SGBM x-derivative prefilter clip, 1..63 (OpenCV preFilterCap)
  int subpixel_window = 15;    ///< px, odd, 0 = off: window of the gradient sub-pixel re-fit after SGBM (docs/sensing.md)
  int max_hole_fill = 6;       ///< px, >= 0: invalid row/column runs up to this long between two valid pixels are filled (0 = off)
  int edge_trim = 4;           ///< px, 0..16: at most this many nearer pixels per disparity step return to the farther side (fattening trim, 0 = off)
  double workspace_height = 0.25; ///< m, >= 0: tallest point above the platform top the cell admits; with
                                  ///< workspace_below it bounds where stereo searches (docs/sensing.md, "Workspace"); 0 = off
  double workspace_below = 0.02;  ///< m, >= 0: how far below the platform top (its fit may sit lower) the search reaches
  double detail_height = 0.003;   ///< m, >= 0: a half-resolution pass finds what rises more than this above the
                                  ///< platform; only there is the pair matched at full resolution (docs/sensing.md,
                                  ///< "Coarse to fine"); 0 = full resolution everywhere
  int detail_margin = 16;         ///< px, >= 0: the full-resolution regions reach this far beyond what rises
};

/// Surface-model construction (`model:` in a scene file).
struct ModelParams {
  double cell_size = 0.002;          ///< height-map resolution (m), > 0
  double platform_tolerance = 0.006; ///< points within this of the fitted platform plane are platform (m)
  double discontinuity = 0.012;      ///< height jump that separates touching objects (m)
  double layer_height = 0.01;        ///< extrusion layer thickness (m), > 0
  double polygon_tolerance = 0.002;  ///< approxPolyDP epsilon (m)
  double min_object_area = 4e-4;     ///< smaller segments are noise (m^2)
  double workspace_margin = 0.0;     ///< cloud points beyond the platform edge + margin are ignored (m)
  double plane_search_band = 0.02;   ///< RANSAC platform candidates: points with |z_W| below this (m), > 0
  int ransac_iterations = 200;       ///< RANSAC hypotheses for the platform plane, > 0
  double max_platform_tilt = 0.2;    ///< rad: plane hypotheses tilted more than this from z_W are rejected
  double layer_merge_tolerance = 0.006; ///< m: consecutive layers whose polygons differ by less than this merge
                                        ///< into one extrusion (absorbs SGBM edge fattening, about a block)
  int colour_band = 4;                  ///< px, 0..16: with a left image, silhouettes are re-drawn by colour
                                        ///< this far inside and out (docs/sensing.md, "Silhouettes by colour"); 0 = off
  bool colour_refit = true;             ///< re-build the extrusions without the points the colour step moved off
                                        ///< their object (tighter footprints; docs/sensing.md, "Silhouettes by colour")
  bool unseen_space = true;             ///< add the space the rig's cameras could not see (SurfaceModel::unseen), which the
                                        ///< planner treats as occupied on the approach (docs/sensing.md, "Unseen space")
};

/// One weight per criterion (dimensionless, >= 0) of the weighted rank.
struct CriterionWeights {
  double clearance = 1.0;
  double centroid_distance = 1.0;
  double height = 1.0;
  double angle_stddev = 1.0;
  double clearance_deviation = 1.0;
  double surface_contact = 1.0;
  double friction_alignment = 0.0;  ///< beyond the paper's seven; 0 reproduces its ranking
  double gravity_torque = 0.0;      ///< beyond the paper's seven; 0 reproduces its ranking
  double wrench_quality = 0.0;      ///< beyond the paper's seven; 0 reproduces its ranking
  double contact_area = 0.0;        ///< beyond the paper's seven; 0 reproduces its ranking
  double grasp_depth = 0.0;         ///< beyond the paper's seven; 0 reproduces its ranking
};

/// Weights, thresholds and normalisation scales of the seven criteria
/// (a weights YAML file; see docs/criteria.md).
struct CriteriaWeights {
  CriterionWeights weights;
  double clearance_min = 0.003;         ///< m: less eliminates the candidate
  double clearance_max = 0.03;          ///< m: normalised value peaks here, degrades beyond
  double centroid_distance_scale = 0.1; ///< m: distance at which the normalised value reaches 0
  double height_scale = 0.3;            ///< m: grasp height at which the normalised value reaches 1
  double angle_stddev_scale = 0.5;      ///< rad: stddev at which the normalised value reaches 0
  double clearance_deviation_scale = 0.03; ///< m: deviation at which the normalised value reaches 0
  double surface_contact_scale = 10.0;  ///< extrusions at which the normalised value reaches 1
  double contact_tolerance = 0.003;     ///< m: an extrusion this close to a closed finger face touches it
  double min_score = 0.0;               ///< accept only candidates scoring above this
  double friction_alignment_scale = 1.0; ///< dimensionless: worst contact angle / friction-cone half-angle at which the normalised value reaches 0
  double gravity_torque_scale = 0.05;   ///< m: gravity lever arm about the closing axis at which the normalised value reaches 0
  double wrench_quality_scale = 0.5;    ///< dimensionless: wrench-space epsilon at which the normalised value reaches 1
  double contact_area_scale = 0.0014;   ///< m^2: pad contact area at which the normalised value reaches 1 (one default pad, 0.02 x 0.07 m)
  double grasp_depth_scale = 0.07;      ///< m: grasp depth at which the normalised value reaches 1 (the default finger length)
  double grooved_angle_stddev_factor = 2.0;       ///< > 0 (> 1 forgives): angle_stddev_scale multiplier for grooved fingers (a V-groove centres round and angled faces)
  double padded_clearance_deviation_factor = 2.0; ///< > 0 (> 1 forgives): clearance_deviation_scale multiplier for padded fingers (a pad conforms to uneven faces)
};

/// A grasp's robust verdict (docs/physics.md, "Robust verdict"): seeded
/// trials of the grasp under the errors a real cell has, the success rate and
/// its Wilson interval, stopped early once the interval clears `threshold`.
struct VerdictParams {
  int min_trials = 4;             ///< perturbed trials before the first stop test, >= 1
  int max_trials = 16;            ///< perturbed trials at most, >= min_trials; 0: no verdict, the single nominal trial only
  int batch = 2;                  ///< trials added between stop tests after min_trials, >= 1 (fixed: outcomes never depend on threads)
  double threshold = 0.5;         ///< success rate the interval is tested against, in (0, 1)
  double z = 1.96;                ///< Wilson interval's normal quantile (1.96: 95 %), > 0
  double position_sigma = 0.002;  ///< m, standard deviation of the gripper's position error along each axis of G, >= 0
  double angle_sigma_deg = 1.0;   ///< deg, standard deviation of its rotation error about each axis of G, >= 0
  double friction_spread = 0.2;   ///< each object's friction scaled by a uniform factor in [1 - s, 1 + s], in [0, 1)
  double mass_spread = 0.2;       ///< each object's mass scaled by a uniform factor in [1 - s, 1 + s], in [0, 1)
  std::uint64_t seed = 0;         ///< perturbation seed, mixed with the scene's seed and the grasp's key
};

/// The lift trial (a protocol YAML file; see docs/physics.md).
struct LiftProtocol {
  double time_step = 1.0 / 240.0;  ///< s, fixed physics step
  int solver_iterations = 20;
  double pregrasp_offset = 0.05;   ///< m, start this far back along the approach axis
  double approach_speed = 0.1;     ///< m/s
  double close_speed = 0.05;       ///< m/s per finger
  double close_timeout = 1.5;      ///< s
  double lift_height = 0.10;       ///< m
  double lift_speed = 0.1;         ///< m/s
  double hold_time = 1.0;          ///< s
  double success_min_rise = 0.05;  ///< m the object must rise with the gripper
  double approach_max_push = 0.003; ///< m: an object pushed, or a finger deflected, farther during approach fails the trial
  double stall_speed = 0.002;      ///< m/s: fingers slower than this are stalled
  double stall_time = 0.1;         ///< s the fingers must stay stalled (after contact) to end closing
  double missed_margin = 0.002;    ///< m: fingers closed to within this of opening_min grasp nothing
  double touch_distance = 0.001;   ///< m: a contact point this close (or penetrating) is a touch
  double rolling_friction = 1e-4;  ///< objects' rolling friction coefficient (dimensionless)
  double spinning_friction = 0.003; ///< objects' spinning friction coefficient (m)
  /// Bullet's two rolling-friction rows at every gripper-object contact
  /// point. false: gripper contacts keep only their spinning-friction row,
  /// 16 % fewer instructions per trial but a bagged box fails its approach
  /// (docs/physics.md, "Where a trial's time goes").
  bool pad_rolling_friction = true;
  /// true: every object (with its bag shell) starts the trial frozen (held
  /// still like the platform) and is released, for good, once an awake body
  /// (palm, finger, released object) comes within wake_distance of it.
  /// Objects nothing reaches then cost nothing (docs/physics.md, "Objects
  /// frozen until reached").
  bool freeze_until_reached = true;
  double wake_distance = 0.01;     ///< m: contact distance that releases a frozen object
  double max_body_speed = 50.0;    ///< m/s: any body faster is an unstable simulation
  double max_angular_speed = 500.0; ///< rad/s: any body faster is an unstable simulation
  double max_penetration = 0.01;   ///< m: any deeper contact is an unstable simulation
  double score_slip_scale = 0.01;  ///< m of slip that costs the full slip half of the score
  double score_tilt_scale = 20.0;  ///< deg of tilt that costs the full tilt half of the score
  double approach_max_penetration = 0.001; ///< m: a gripper body deeper in an object during approach fails the trial
  bool shake_enabled = true;       ///< after hold, five tugs on the held object (docs/physics.md, "Shake")
  double shake_force_g = 1.0;      ///< tug force in multiples of the held object's weight m g (dimensionless), >= 0
  double shake_lateral = 2.0;      ///< lateral part L of the tug directions (0,0,1), (0,±L,1), (±L,0,1) in frame G, >= 0
  double shake_tug_time = 0.5;     ///< s each tug lasts, ramps included
  double shake_ramp_time = 0.05;   ///< s of minimum-jerk force ramp at each end of a tug, <= shake_tug_time / 2
  double groove_depth = 0.003;     ///< m a grooved pad's V (across the full pad width) is cut into the pad face, in (0, 0.1], < finger_thickness
  double pad_stiffness = 20000.0;  ///< N/m, contact stiffness of a padded finger (interface: padded)
  double pad_damping = 100.0;      ///< N s/m, contact damping of a padded finger
  double pad_friction_scale = 1.5; ///< padded pads' friction = gripper friction × this (rubber), > 0
  /// Pairs with a palm or finger body go through Bullet's SAT polyhedral
  /// narrow phase (false: GJK/EPA, whose contacts come late and deep;
  /// docs/physics.md, "Narrow phase").
  bool gripper_sat = true;
  /// With gripper_sat: a hull pair whose SAT pass finds no contact point
  /// while GJK/EPA finds the two penetrating gets GJK/EPA's deepest point
  /// (Bullet's face clipping can miss a contact; docs/physics.md, "Narrow phase").
  bool gripper_sat_fallback = true;
  /// With gripper_sat: pairs with an object taking part in the grasp (one
  /// touched by the gripper or by an object taking part) go through SAT too,
  /// not GJK/EPA: every pair the instability check watches (docs/physics.md,
  /// "Narrow phase").
  bool taking_part_sat = true;
  /// m, > 0: collision margin of the palm and finger shapes, inside their
  /// envelope (at most 80 % of a box's smallest half extent).
  double gripper_margin = 0.001;
  /// Sides of the right prism a cylinder object is simulated as in the
  /// trial (a hull with polyhedral features, so the gripper's SAT narrow
  /// phase applies; same area and inertia), >= 8; 0: Bullet's implicit
  /// cylinder (GJK/EPA; docs/physics.md, "Narrow phase").
  int cylinder_sides = 32;
  /// >= 0 (dimensionless): each finger is simulated with at most this ×
  /// the mass of the grasp's target (the object whose bounding box is
  /// nearest the point between the pads at the grasp pose), never more than
  /// the gripper's finger_mass. The finger drives are force-limited, so the
  /// finger's own mass barely enters a grasp, but a light object squeezed
  /// between heavy fingers is beyond the solver's iterations (docs/physics.md,
  /// "Finger mass"). 0: always finger_mass.
  double finger_mass_ratio = 1.0;
  /// A trial that ends as an unstable simulation is run again from the
  /// start, up to this many times, each time with steps refine_step_divisor
  /// times shorter and at least refine_solver_iterations iterations; the last
  /// run is the outcome (docs/physics.md, "Refinement"). 0: never, in [0, 4].
  int refine_attempts = 2;
  int refine_step_divisor = 2;         ///< each refinement divides the step by this, in [1, 16]
  int refine_solver_iterations = 100;  ///< solver iterations of a refined run, at least, in [1, 10000]
  VerdictParams verdict;           ///< the robust verdict's ensemble (`verdict:` in the protocol file)
};

/// Settling of the scene before rendering (Bullet).
struct SettleParams {
  double time_step = 1.0 / 240.0;  ///< s
  double max_time = 4.0;           ///< s
  double rest_speed = 0.002;       ///< m/s: bodies whose mean speed over rest_duration is below this (and its angular analogue) are at rest
  double rest_angular_speed = 0.02; ///< rad/s: the angular analogue of rest_speed
  double rest_duration = 0.25;     ///< s: the window over which the mean speeds are taken
  int solver_iterations = 20;      ///< sequential-impulse iterations per step
  double rolling_friction = 1e-4;  ///< objects' rolling friction coefficient (dimensionless)
  double spinning_friction = 0.003; ///< objects' spinning friction coefficient (m)
  /// m, >= 0: an object whose settled centre of mass is more than this below
  /// the platform top (z = 0) is lost (SettledScene::lost), as is one whose
  /// centre ends outside the platform's x-y extents. A resting object's
  /// centre lies above z = 0 (less the few mm a contact may sink), so 1 cm,
  /// half the default platform thickness, only catches objects that fell
  /// through or off.
  double lost_depth = 0.01;
};

/// Candidate generation and ray sampling of the grasp planner (docs/criteria.md).
struct PlanParams {
  double tip_clearance = 0.005; ///< m, >= 0: gap kept between the finger tips (top grasps) or the lower finger edge (side grasps) and the surface below
  double palm_clearance = 0.005; ///< m, >= 0: gap kept between the palm and the object's modelled top (top grasps)
  int pad_rays_across = 5;      ///< rays per finger pad along its width (x_G), >= 1; samples include both pad edges
  int pad_rays_along = 7;       ///< rays per finger pad along its length (z_G), >= 1; samples include both pad edges
  int threads = 0;              ///< evaluation threads, >= 0; 0 = hardware concurrency capped at 2 (results never depend on it)
  bool exhaustive = false;      ///< evaluate every candidate fully; false prunes those that cannot be their gripper's best (docs/criteria.md, Pruning)
};

}  // namespace graspcell
