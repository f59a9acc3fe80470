#pragma once
/// Bullet physics of the workcell: settling the scene, and the lift trial
/// that executes a grasp (the paper's "reality check").
#include <optional>
#include <string>
#include <vector>

#include "core/grasp.hpp"
#include "core/params.hpp"
#include "physics/lift_failure.hpp"
#include "scene/gripper.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// A scene object the settle lost (docs/physics.md, "Lost objects"): its
/// centre of mass ended outside the platform's x-y extents, or more than
/// SettleParams::lost_depth below the platform top (z = 0), e.g. it fell off
/// the edge or is still falling.
struct LostObject {
  int object = -1;                                  ///< index in Scene::objects
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();   ///< where its centre of mass ended (m, world frame)
};

/// Object poses after settling, one per scene object, in scene order.
struct SettledScene {
  std::vector<Eigen::Isometry3d> X_WO;
  double settle_time = 0.0;  ///< simulated s until rest (or the limit)
  bool at_rest = false;      ///< all bodies came to rest within the limit
  std::vector<LostObject> lost;  ///< objects the settle lost, in object order (empty: none)
};

/// True if a centre of mass at p_WC (m, world) is off `platform`: outside its
/// x-y extents (centred at the world origin), or more than `lost_depth` (m)
/// below its top, z = 0. The rule behind SettledScene::lost.
bool off_platform(const Eigen::Vector3d& p_WC, const Platform& platform, double lost_depth);

/// Drops the scene's objects from their initial poses onto the platform and
/// steps until they are at rest; then lists the objects it lost
/// (off_platform at their settled poses). Deterministic.
SettledScene settle(const Scene& scene, const SettleParams& params);

/// Why a trial was an unstable simulation: where and what.
struct Instability {
  std::string phase;                ///< "approach", "close", "lift", "hold" or "shake"
  std::vector<std::string> bodies;  ///< e.g. "paired finger 2", "object 1 (mug)", "platform"
  std::string condition;            ///< the limit it broke, with the value, e.g. "penetration 12.3 mm > 10 mm"
};

/// Outcome of one lift trial.
struct LiftOutcome {
  bool success = false;          ///< object held between the fingers, raised with the gripper
  std::optional<LiftFailure> failure;  ///< null on success, else why the trial failed
  int object = -1;               ///< scene object held (or the nearest to the grasp), -1 if none
  double lift_height = 0.0;      ///< m the object rose
  double slip_mm = 0.0;          ///< object displacement in frame G, end of closing to end (of hold, or of shake) (mm)
  double tilt_deg = 0.0;         ///< object rotation in frame G, end of closing to end (deg)
  int min_contacts = 0;          ///< fewest finger-object contact points during lift, hold and shake
  double disturbance_mm = 0.0;   ///< largest displacement of any other object (mm)
  double score = 0.0;            ///< stability in [0, 1] (docs/physics.md)
  double sim_s = 0.0;            ///< simulated time (s)
  double wall_ms = 0.0;          ///< wall-clock time (ms)
  std::optional<Instability> instability;  ///< set when failure is UnstableSimulation
  /// Times the trial was run again at finer steps after ending as an unstable
  /// simulation (LiftProtocol::refine_attempts); the fields above are the last run's.
  int refinements = 0;
  std::optional<Instability> refined_from;  ///< the first run's instability, when refinements > 0
};

/// The errors of one perturbed trial: the gripper's pose error (applied in
/// frame G: X_WG' = X_WG * X_GG') and per-object scales of mass and friction.
struct TrialPerturbation {
  Eigen::Isometry3d X_GG = Eigen::Isometry3d::Identity();  ///< pose error of the executed grasp, frame G (m)
  std::vector<double> mass_scale;      ///< per scene object, > 0 (empty: all 1)
  std::vector<double> friction_scale;  ///< per scene object, >= 0 (empty: all 1)
};

/// Executes `grasp` with `gripper` in a fresh world built from the scene at
/// its settled poses, with the errors of `perturbation` if given. Never
/// throws on a simulation blow-up: that is a failure. The stability limits
/// apply to the bodies taking part in the grasp: the gripper, the objects it
/// touched, and the objects those touched in turn. A run that ends unstable
/// is refined (LiftProtocol::refine_attempts): run again from the start at
/// finer steps; wall_ms covers every run, sim_s the last.
LiftOutcome run_lift_trial(const Scene& scene, const SettledScene& settled, const GripperSpec& gripper,
                           const Grasp& grasp, const LiftProtocol& protocol,
                           const TrialPerturbation* perturbation = nullptr);

}  // namespace graspcell
