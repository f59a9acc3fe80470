/// The lift-failure name table: the names that trial.json and results.jsonl carry.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "physics/lift_failure.hpp"

namespace graspcell {
namespace {

/// Every reason with the name files have always used for it.
const std::vector<std::pair<LiftFailure, std::string>> kExpected = {
    {LiftFailure::CollisionDuringApproach, "collision during approach"},
    {LiftFailure::Missed, "missed"},
    {LiftFailure::DroppedDuringLift, "dropped during lift"},
    {LiftFailure::DroppedDuringShake, "dropped during shake"},
    {LiftFailure::UnstableSimulation, "unstable simulation"},
    {LiftFailure::NoGrasp, "no grasp"},
};

TEST(LiftFailureNames, EveryReasonRoundTripsThroughItsName) {
  for (const auto& [failure, text] : kExpected) {
    EXPECT_EQ(name(failure), text);
    EXPECT_EQ(lift_failure_from_name(text), failure) << text;
  }
}

TEST(LiftFailureNames, UnknownNamesAreRejected) {
  for (const char* text : {"", "slipped", "Missed", "missed ", "collision_during_approach", "success"}) {
    EXPECT_FALSE(lift_failure_from_name(text).has_value()) << '"' << text << '"';
  }
}

}  // namespace
}  // namespace graspcell
