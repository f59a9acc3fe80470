#pragma once
/// Why a lift trial failed: one enumerator per reason, with the one table of
/// the names that trial.json, results.jsonl and the reports carry.
#include <optional>
#include <string_view>

namespace graspcell {

/// The reason a lift trial did not lift its object (docs/physics.md).
enum class LiftFailure {
  CollisionDuringApproach,  ///< "collision during approach": the gripper hit or pushed something on its way in
  Missed,                   ///< "missed": the fingers closed without holding an object from both sides
  DroppedDuringLift,        ///< "dropped during lift": the object was not raised with the gripper
  DroppedDuringShake,       ///< "dropped during shake": the object was lost during the tug test
  UnstableSimulation,       ///< "unstable simulation": a body exceeded the speed or penetration limits
  NoGrasp,                  ///< "no grasp": the planner gave no grasp to execute
};

/// The reason's name as written to JSON and shown to users, e.g. "missed".
const char* name(LiftFailure failure);

/// The reason named `text` (as name() spells it), or null if no reason has that name.
std::optional<LiftFailure> lift_failure_from_name(std::string_view text);

}  // namespace graspcell
