#pragma once
/// Why the planner eliminated a candidate: one enumerator per reason, with the
/// one table of the names that grasps.json and results.jsonl carry.
#include <optional>
#include <string_view>

namespace graspcell {

/// The reason a candidate grasp was eliminated; the first that applies, in this order.
enum class Elimination {
  DegenerateSegment,  ///< "degenerate_segment": its segment gives no usable extrusion
  Collision,          ///< "collision": the gripper at the grasp intersects the scene
  ApproachCollision,  ///< "approach_collision": the open gripper's approach from the pre-grasp pose does
  UnseenApproach,     ///< "unseen_approach": the open gripper's approach reaches into space the cameras could not see (SurfaceModel::unseen)
  LiftCollision,      ///< "lift_collision": the closed gripper's lift meets another object, an obstacle or the platform
  NoContact,          ///< "no_contact": the closed fingers touch no object
  Clearance,          ///< "clearance": the clearance is below the gripper's minimum
  BelowMinScore,      ///< "below_min_score": the weighted score is below the minimum
  Pruned,             ///< "pruned": its score bound cannot beat its gripper's best
};

/// The reason's name as written to JSON, e.g. "no_contact".
const char* name(Elimination elimination);

/// The reason named `text` (as name() spells it), or null if no reason has that name.
std::optional<Elimination> elimination_from_name(std::string_view text);

}  // namespace graspcell
