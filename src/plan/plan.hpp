#pragma once
/// Grasp planning after the paper: for every segment of every extrusion
/// polygon, a top (Grasp 1) and a side (Grasp 2) candidate per gripper, the
/// seven criteria at the gripper's widest opening, and a weighted rank.
#include <optional>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "scene/gripper.hpp"
#include "scene/params.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// Grasp 1 approaches from the top, finger faces parallel to the segment;
/// Grasp 2 approaches from the side, a finger on the segment.
enum class GraspKind { Top, Side };

/// A grasp to execute: gripper pose X_WG (frame G of scene/gripper.hpp) and
/// the opening (m) before closing.
struct Grasp {
  std::string gripper;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  double opening = 0.0;
};

/// Raw values of the seven criteria (units as documented per field), at the
/// gripper's widest opening. Every candidate gets all seven, eliminated or not.
struct CriteriaValues {
  bool collision = false;            ///< any overlap of the open gripper with the model, obstacles or platform
  double clearance = 0.0;            ///< m, [0, opening] (+inf if no pad ray meets the object): smallest gap between an open finger face and the object
  double centroid_distance = 0.0;    ///< m, >= 0: grasp centre (G's origin) to object centroid
  double height = 0.0;               ///< m: grasp centre z above the platform top (z = 0)
  double angle_stddev = 0.0;         ///< rad, [0, pi/2]: population stddev of the signed edge-to-finger-face angles at the ray hits
  double clearance_deviation = 0.0;  ///< m, [0, opening]: max over finger faces of (max - min) ray gap on that face
  int surface_contact = 0;           ///< count, >= 0: extrusions within contact_tolerance of the first contact of either side
};

/// The same criteria normalised to [0, 1], 1 best (docs/criteria.md).
struct CriteriaScores {
  double clearance = 0.0;
  double centroid_distance = 0.0;
  double height = 0.0;
  double angle_stddev = 0.0;
  double clearance_deviation = 0.0;
  double surface_contact = 0.0;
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
  std::optional<std::string> eliminated;  ///< null, or (first that applies) "degenerate_segment",
                                          ///< "collision", "no_contact", "clearance", "below_min_score"
};

/// All candidates and the chosen one.
struct PlanResult {
  std::vector<Candidate> candidates;
  std::optional<int> best;  ///< id of the best accepted candidate, if any
};

/// Plans over a read-only surface model. `obstacles` are the workcell's
/// known static objects. Deterministic; candidates are ordered by object,
/// extrusion, segment, gripper, kind.
PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights);

/// As above with explicit candidate, sampling and threading parameters
/// (the overload above uses PlanParams{}). Results are identical for any
/// `params.threads`. Throws std::invalid_argument if the criterion weights
/// sum to <= 0, a ray count is < 1, threads < 0 or tip_clearance < 0.
PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights,
                const PlanParams& params);

/// Normalised criterion scores (pure; docs/criteria.md).
CriteriaScores normalise(const CriteriaValues& values, const CriteriaWeights& weights);

/// Weighted mean of normalised scores: sum(w_i s_i) / sum(w_i), in [0, 1].
/// Throws std::invalid_argument if the weights sum to <= 0.
double weighted_score(const CriteriaScores& scores, const CriterionWeights& weights);

}  // namespace graspcell
