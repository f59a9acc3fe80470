# Lift trial protocol (LiftProtocol) and scene settling (SettleParams).
# These are the defaults of src/scene/params.hpp. Format: docs/formats.md.
time_step: 0.004166666666666667 # s, fixed physics step (1/240)
solver_iterations: 20           # constraint solver iterations per step
pregrasp_offset: 0.05           # m, start this far back along the approach axis
approach_speed: 0.1             # m/s
close_speed: 0.05               # m/s per finger
close_timeout: 1.5              # s
lift_height: 0.10               # m
lift_speed: 0.1                 # m/s
hold_time: 1.0                  # s
success_min_rise: 0.05          # m the object must rise with the gripper
approach_max_push: 0.003        # m: an object pushed, or a finger deflected, farther during approach fails
stall_speed: 0.002              # m/s: fingers slower than this are stalled
stall_time: 0.1                 # s the fingers must stay stalled (after contact) to end closing
missed_margin: 0.002            # m: fingers closed to within this of opening_min grasp nothing
touch_distance: 0.001           # m: a contact point this close (or penetrating) is a touch
rolling_friction: 0.0001        # objects' rolling friction coefficient (dimensionless)
spinning_friction: 0.003        # m, objects' spinning friction coefficient
pad_rolling_friction: true      # false: no rolling-friction rows at gripper contacts (faster, see docs/physics.md)
freeze_until_reached: true      # objects held still until the gripper (or a released object) comes near (docs/physics.md)
wake_distance: 0.01             # m: bounding-box distance that releases a frozen object
max_body_speed: 50.0            # m/s: any body faster is an unstable simulation
max_angular_speed: 500.0        # rad/s: any body faster is an unstable simulation
max_penetration: 0.01           # m: any deeper contact is an unstable simulation
score_slip_scale: 0.01          # m of slip that costs the full slip half of the score
score_tilt_scale: 20.0          # deg of tilt that costs the full tilt half of the score
approach_max_penetration: 0.001 # m: a gripper body deeper in an object during approach fails
shake_enabled: true             # after hold, five tugs on the held object (docs/physics.md, Shake)
shake_force_g: 1.0              # tug force, multiples of the held object's weight m g
shake_lateral: 2.0              # L of the tug directions (0,0,1), (0,+-L,1), (+-L,0,1) in frame G (normalised)
shake_tug_time: 0.5             # s per tug, ramps included
shake_ramp_time: 0.05           # s, minimum-jerk force ramp at each end of a tug (<= shake_tug_time / 2)
groove_depth: 0.003             # m a grooved pad's V (full pad width) is cut into the face (interface: grooved)
pad_stiffness: 20000.0          # N/m, contact stiffness of padded fingers (interface: padded)
pad_damping: 100.0              # N s/m, contact damping of padded fingers
pad_friction_scale: 1.5         # padded pads' friction = gripper friction x this
gripper_sat: true               # SAT narrow phase for pairs with a palm or finger (docs/physics.md, Narrow phase)
gripper_sat_fallback: true      # GJK/EPA's point for a hull pair SAT's clipping left without one while they penetrate
taking_part_sat: true           # pairs with an object taking part in the grasp go through SAT too
gripper_margin: 0.001           # m, collision margin of palm and fingers, inside their envelope
cylinder_sides: 32              # cylinders as 32-sided prisms with features, so SAT applies (0: implicit cylinder)
finger_mass_ratio: 1.0          # fingers simulated at most this x the grasp target's mass (0: the gripper's finger_mass)
refine_attempts: 2              # an unstable trial is run again from the start, up to this many times, at finer steps (docs/physics.md, Refinement)
refine_step_divisor: 2          # each refinement divides the step by this
refine_solver_iterations: 100   # solver iterations of a refined run, at least
verdict:                        # a grasp's robust verdict: seeded perturbed trials (docs/physics.md, Robust verdict)
  min_trials: 4                 # perturbed trials before the first stop test
  max_trials: 16                # at most (0: no verdict, the nominal trial only)
  batch: 2                      # trials added between stop tests
  threshold: 0.5                # the Wilson interval wholly above or below this stops the ensemble
  z: 1.96                       # the interval's normal quantile (95 %)
  position_sigma: 0.002         # m, gripper position error along each axis of G (standard deviation)
  angle_sigma_deg: 1.0          # deg, gripper rotation error about each axis of G (standard deviation)
  friction_spread: 0.2          # each object's friction x uniform [1 - s, 1 + s]
  mass_spread: 0.2              # each object's mass x uniform [1 - s, 1 + s]
  seed: 0                       # perturbation seed (mixed with the scene's seed and the grasp)
settle:                         # dropping the objects before rendering
  time_step: 0.004166666666666667 # s (1/240)
  max_time: 4.0                 # s
  rest_speed: 0.002             # m/s: slower bodies are at rest
  rest_angular_speed: 0.02      # rad/s: the angular analogue of rest_speed
  rest_duration: 0.25           # s all bodies must stay below both speeds to be at rest
  solver_iterations: 20         # sequential-impulse iterations per step
  rolling_friction: 0.0001      # objects' rolling friction coefficient (dimensionless)
  spinning_friction: 0.003      # m, objects' spinning friction coefficient
  lost_depth: 0.01              # m: a settled centre of mass this far below the platform top (or off its x-y extents) is lost
