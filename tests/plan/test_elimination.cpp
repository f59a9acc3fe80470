/// The elimination name table: the names that grasps.json and results.jsonl carry.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "plan/elimination.hpp"

namespace graspcell {
namespace {

/// Every reason with the name files have always used for it.
const std::vector<std::pair<Elimination, std::string>> kExpected = {
    {Elimination::DegenerateSegment, "degenerate_segment"},
    {Elimination::Collision, "collision"},
    {Elimination::ApproachCollision, "approach_collision"},
    {Elimination::UnseenApproach, "unseen_approach"},
    {Elimination::LiftCollision, "lift_collision"},
    {Elimination::NoContact, "no_contact"},
    {Elimination::Clearance, "clearance"},
    {Elimination::BelowMinScore, "below_min_score"},
    {Elimination::Pruned, "pruned"},
};

TEST(EliminationNames, EveryReasonRoundTripsThroughItsName) {
  for (const auto& [elimination, text] : kExpected) {
    EXPECT_EQ(name(elimination), text);
    EXPECT_EQ(elimination_from_name(text), elimination) << text;
  }
}

TEST(EliminationNames, UnknownNamesAreRejected) {
  for (const char* text : {"", "collided", "Collision", "no contact", "pruned ", "none"}) {
    EXPECT_FALSE(elimination_from_name(text).has_value()) << '"' << text << '"';
  }
}

}  // namespace
}  // namespace graspcell
