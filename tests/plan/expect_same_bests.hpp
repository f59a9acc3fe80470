#pragma once
/// The check shared by the pruning tests: a pruned plan against the
/// exhaustive plan of the same model.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "plan/plan.hpp"

namespace graspcell::test {

/// Pruned and exhaustive plans agree on every best; every candidate either
/// has identical results, or was not fully evaluated (Candidate::bound): then
/// its score is not below its exhaustive score and, unless it was pruned, it
/// was eliminated for the same reason by a cheap exact test (platform,
/// collision, coarse clearance).
inline void expect_same_bests(const PlanResult& full, const PlanResult& pruned, const std::string& label) {
  ASSERT_EQ(full.candidates.size(), pruned.candidates.size()) << label;
  EXPECT_EQ(full.best, pruned.best) << label;
  EXPECT_EQ(full.best_per_gripper, pruned.best_per_gripper) << label;
  for (const auto& [object, exact] : full.best_per_object_exact) EXPECT_TRUE(exact) << label;
  for (const auto& [object, exact] : pruned.best_per_object_exact) {
    if (exact) {
      EXPECT_EQ(full.best_per_object.at(object), pruned.best_per_object.at(object)) << label << " object " << object;
    } else {
      // Not certified: an evaluated candidate of the object, no better than the true best.
      ASSERT_TRUE(full.best_per_object.at(object)) << label;
      const auto& p = pruned.best_per_object.at(object);
      if (p) {
        EXPECT_LE(full.candidates[static_cast<size_t>(*p)].score,
                  full.candidates[static_cast<size_t>(*full.best_per_object.at(object))].score);
      }
    }
  }
  if (pruned.best) {
    EXPECT_TRUE(pruned.best_per_object_exact.at(pruned.candidates[static_cast<size_t>(*pruned.best)].object));
  }
  int pruned_count = 0;
  for (size_t i = 0; i < full.candidates.size(); ++i) {
    const Candidate& a = full.candidates[i];
    const Candidate& b = pruned.candidates[i];
    EXPECT_EQ(a.values.height, b.values.height);
    EXPECT_EQ(a.values.centroid_distance, b.values.centroid_distance);
    EXPECT_EQ(a.values.gravity_torque, b.values.gravity_torque);
    EXPECT_FALSE(a.bound) << label << " candidate " << i;
    if (b.bound) {
      // Not fully evaluated: its score is a bound of the true one.
      EXPECT_LE(a.score, b.score) << label << " candidate " << i << ": the bound is below the score";
    }
    if (b.eliminated == Elimination::Pruned) {
      ++pruned_count;
      EXPECT_TRUE(b.bound) << label << " candidate " << i;
      continue;
    }
    // Eliminated by a cheap exact test, or evaluated: the same reason.
    EXPECT_EQ(a.eliminated, b.eliminated) << label << " candidate " << i;
    if (b.eliminated == Elimination::DegenerateSegment || b.bound) continue;
    EXPECT_EQ(a.values.clearance, b.values.clearance);
    EXPECT_EQ(a.values.friction_alignment, b.values.friction_alignment);
    EXPECT_EQ(a.values.surface_contact, b.values.surface_contact);
    // Epsilon where both computed it (a pruned plan that does not weigh it leaves it NaN).
    if (!std::isnan(a.values.wrench_quality) && !std::isnan(b.values.wrench_quality)) {
      EXPECT_EQ(a.values.wrench_quality, b.values.wrench_quality);
    }
    EXPECT_EQ(a.values.contact_area, b.values.contact_area);
    EXPECT_EQ(a.values.grasp_depth, b.values.grasp_depth);
    EXPECT_EQ(a.score, b.score) << label << " candidate " << i;
  }
  EXPECT_EQ(pruned.timing.candidates_pruned, pruned_count) << label;
  EXPECT_LE(pruned.timing.candidates_evaluated + pruned_count, static_cast<int>(pruned.candidates.size())) << label;
  EXPECT_LE(pruned.timing.candidates_evaluated, pruned.timing.candidates_coarse) << label;
}

}  // namespace graspcell::test
