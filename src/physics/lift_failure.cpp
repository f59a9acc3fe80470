#include "physics/lift_failure.hpp"

#include <array>
#include <utility>

namespace graspcell {
namespace {

/// Every reason with its name, in enumerator order.
constexpr std::array<std::pair<LiftFailure, const char*>, 6> kLiftFailureNames = {{
    {LiftFailure::CollisionDuringApproach, "collision during approach"},
    {LiftFailure::Missed, "missed"},
    {LiftFailure::DroppedDuringLift, "dropped during lift"},
    {LiftFailure::DroppedDuringShake, "dropped during shake"},
    {LiftFailure::UnstableSimulation, "unstable simulation"},
    {LiftFailure::NoGrasp, "no grasp"},
}};

}  // namespace

const char* name(LiftFailure failure) { return kLiftFailureNames.at(static_cast<std::size_t>(failure)).second; }

std::optional<LiftFailure> lift_failure_from_name(std::string_view text) {
  for (const auto& [failure, failure_name] : kLiftFailureNames) {
    if (text == failure_name) return failure;
  }
  return std::nullopt;
}

}  // namespace graspcell
