#pragma once
/// Grasp planning after the paper: for every segment of every extrusion
/// polygon, a top (Grasp 1) and a side (Grasp 2) candidate per gripper, the
/// seven criteria (and five more, weight 0 by default) at the gripper's widest
/// opening, and a weighted rank.
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/cancel.hpp"
#include "core/grasp.hpp"
#include "core/params.hpp"
#include "model/model.hpp"
#include "plan/elimination.hpp"
#include "scene/gripper.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// The lift trial's path as the planner checks it (criterion 1), taken from
/// the loaded LiftProtocol by approach_path(): the gripper starts
/// `pregrasp_offset` back from the grasp along -z_G with the fingers at the
/// planned opening, moves straight to the grasp, closes, and rises
/// `lift_height` along +z_W.
struct ApproachPath {
  double pregrasp_offset = 0.0;  ///< m, >= 0: pre-grasp pose = grasp pose moved this far along -z_G (LiftProtocol::pregrasp_offset)
  double lift_height = 0.0;      ///< m, >= 0: rise along +z_W after closing (LiftProtocol::lift_height)
};

/// The path the lift trial runs with `protocol`.
ApproachPath approach_path(const LiftProtocol& protocol);

/// Grasp 1 approaches from the top, finger faces parallel to the segment;
/// Grasp 2 approaches from the side, a finger on the segment.
enum class GraspKind { Top, Side };

/// Raw values of the seven criteria and the five extra ones (units as documented
/// per field), at the gripper's widest opening. Every fully evaluated candidate
/// gets all of them, eliminated or not; a candidate that was not (Candidate::bound)
/// only the pose-only ones: height, centroid_distance, gravity_torque (and
/// collision, if that eliminated it).
struct CriteriaValues {
  bool collision = false;            ///< any overlap of the gripper along the trial's path (grasp pose, approach, lift) with the model, obstacles or platform (docs/criteria.md)
  double clearance = 0.0;            ///< m, [0, opening] (+inf if no pad ray meets the object): smallest gap between an open finger face and the object
  double centroid_distance = 0.0;    ///< m, >= 0: grasp centre (G's origin) to object centroid
  double height = 0.0;               ///< m: grasp centre z above the platform top (z = 0)
  double angle_stddev = 0.0;         ///< rad, [0, pi/2]: population stddev of the signed edge-to-finger-face angles at the ray hits
  double clearance_deviation = 0.0;  ///< m, [0, opening]: max over finger faces of (max - min) ray gap on that face
  int surface_contact = 0;           ///< count, >= 0: extrusions within contact_tolerance of the first contact of either side
  double friction_alignment = 0.0;   ///< dimensionless, >= 0 (+inf for a frictionless pad at an angle): worst angle between the closing direction and a touched face's inward normal, over the friction-cone half-angle atan(friction)
  double gravity_torque = 0.0;       ///< m, >= 0: lever arm of gravity about the closing axis, |((centroid - G origin) x -z_W) . y_G| (torque / (m g); the mass is unknown)
  /// dimensionless, >= 0: Ferrari-Canny epsilon of the predicted pad contacts under the gripper's friction
  /// (wrenches [f; tau / rho], unit normal force per contact); NaN where not computed: plan() computes it
  /// only for candidates that survive collision, no_contact and clearance, and only if the weights weigh it;
  /// complete_wrench_quality() adds it where it is wanted for the record (a 6-D hull costs milliseconds;
  /// docs/criteria.md)
  double wrench_quality = std::numeric_limits<double>::quiet_NaN();
  double contact_area = 0.0;         ///< m^2, >= 0: predicted touched pad area, the smaller of the two sides
  double grasp_depth = 0.0;          ///< m, [0, finger_length]: extent along the approach axis z_G of the object's part between the pads
};

/// The same criteria normalised to [0, 1], 1 best (docs/criteria.md).
struct CriteriaScores {
  double clearance = 0.0;
  double centroid_distance = 0.0;
  double height = 0.0;
  double angle_stddev = 0.0;
  double clearance_deviation = 0.0;
  double surface_contact = 0.0;
  double friction_alignment = 0.0;
  double gravity_torque = 0.0;
  double wrench_quality = 0.0;
  double contact_area = 0.0;
  double grasp_depth = 0.0;
};

/// One candidate, eliminated or not.
struct Candidate {
  int id = 0;               ///< index in PlanResult::candidates
  int gripper = 0;          ///< index into the grippers given to plan()
  GraspKind kind = GraspKind::Top;
  int object = 0;           ///< ModelObject::id
  int extrusion = 0;        ///< index in the object's extrusions
  int segment = 0;          ///< polygon edge from vertex `segment` to `segment + 1`
  Grasp grasp;
  CriteriaValues values;
  CriteriaScores scores;
  double score = 0.0;       ///< weighted sum of the scores
  std::optional<Elimination> eliminated;  ///< null, or the first reason that applies (Elimination's order)
  /// True if the candidate was not fully evaluated (pruning: Pruned, or
  /// eliminated by a cheap exact test): then `scores` and `score` are upper
  /// bounds, and of `values` only the pose-only ones (and collision) are computed.
  bool bound = false;
};

/// How much work plan() did. `ms` is wall time and the only non-deterministic
/// field of a PlanResult.
struct PlanTiming {
  int candidates_evaluated = 0;  ///< candidates fully evaluated: collision and every pad ray
  int candidates_coarse = 0;     ///< candidates whose collision and coarse pad rays were computed (the evaluated ones included)
  int candidates_pruned = 0;     ///< candidates eliminated as Elimination::Pruned
  double ms = 0.0;               ///< wall time of plan(), ms
};

/// All candidates and the chosen one.
struct PlanResult {
  std::vector<Candidate> candidates;
  std::optional<int> best;  ///< id of the best accepted candidate, if any
  std::vector<std::optional<int>> best_per_gripper;  ///< per gripper given to plan(): id of its best accepted candidate
  std::map<int, std::optional<int>> best_per_object; ///< ModelObject::id -> id of its best accepted evaluated candidate
  std::map<int, bool> best_per_object_exact;         ///< ModelObject::id -> best_per_object is certainly the exhaustive plan's (always true if exhaustive)
  PlanTiming timing;
};

/// Plans over a read-only surface model. `obstacles` are the workcell's
/// known static objects. Deterministic; candidates are ordered by object,
/// extrusion, segment, gripper, kind. Unless `params.exhaustive`, candidates
/// are refined (cheap bound, coarse bound, full evaluation) best bound first,
/// and those that cannot beat the best so far of their gripper are eliminated
/// as Elimination::Pruned: best and best_per_gripper are identical to an exhaustive
/// plan; best_per_object is, wherever best_per_object_exact says so
/// (docs/criteria.md, Pruning).
PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights);

/// As above with explicit candidate, sampling and threading parameters
/// (the overload above uses PlanParams{}), and the path of the default
/// protocol, approach_path(LiftProtocol{}).
PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights,
                const PlanParams& params);

/// As above, criterion 1 along `path` (the lift protocol's that will run the
/// grasps: approach_path(protocol)). Results are identical for any
/// `params.threads`. Throws std::invalid_argument if the criterion weights
/// sum to <= 0, a ray count is < 1, threads < 0, tip_clearance < 0, or a
/// path length is < 0. With `cancel` set, throws Cancelled at the next of
/// its cancellation points: before each batch of candidates refined
/// together (16 when pruning, 64 when exhaustive). Unset or null, it changes
/// nothing.
PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights,
                const PlanParams& params, const ApproachPath& path, const CancelToken* cancel = nullptr);

/// Normalised criterion scores for flat fingers (pure; docs/criteria.md).
CriteriaScores normalise(const CriteriaValues& values, const CriteriaWeights& weights);

/// Normalised criterion scores for a finger interface: grooved fingers divide
/// the angle_stddev penalty by `grooved_angle_stddev_factor`, padded ones the
/// clearance_deviation penalty by `padded_clearance_deviation_factor`.
CriteriaScores normalise(const CriteriaValues& values, const CriteriaWeights& weights, FingerInterface interface);

/// Weighted mean of normalised scores: sum(w_i s_i) / sum(w_i), in [0, 1].
/// Throws std::invalid_argument if the weights sum to <= 0.
double weighted_score(const CriteriaScores& scores, const CriterionWeights& weights);

/// Computes wrench_quality for the candidates `ids` of `result` (a plan of
/// `model` with `grippers`, `weights` and `params`) that plan() left NaN and
/// that it scored (fully evaluated; not eliminated, or only below min_score).
/// plan() leaves it NaN only where its weight is 0, so no score or choice
/// changes: it is for the record, e.g. of the candidates an experiment executes.
/// With `cancel` set, throws Cancelled before the next of `ids`.
void complete_wrench_quality(PlanResult& result, const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                             const CriteriaWeights& weights, const PlanParams& params, const std::vector<int>& ids,
                             const CancelToken* cancel = nullptr);

}  // namespace graspcell
