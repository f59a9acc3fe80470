/// Pruning: the bests are identical to an exhaustive plan, the work is not.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fixtures.hpp"
#include "scene/load.hpp"

namespace graspcell {
namespace {

std::vector<GripperSpec> shipped_grippers() {
  std::vector<GripperSpec> g;
  for (const char* name : {"two_one_flat", "two_one_grooved", "two_one_padded"})
    g.push_back(load_gripper(std::string(GRASPCELL_SOURCE_DIR) + "/grippers/" + name + ".yaml"));
  return g;
}

PlanResult run(const SurfaceModel& m, const std::vector<GripperSpec>& g, const CriteriaWeights& w, bool exhaustive,
               int threads = 0) {
  PlanParams p;
  p.exhaustive = exhaustive;
  p.threads = threads;
  return plan(m, g, {}, w, p);
}

/// Pruned and exhaustive plans agree on every best; every candidate either
/// has identical results or was pruned (and its score bound is then not
/// below its exhaustive score); collisions may be found by the cheap
/// platform test, without rays.
void expect_same_bests(const PlanResult& full, const PlanResult& pruned, const std::string& label) {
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
    if (b.eliminated == std::optional<std::string>("pruned")) {
      ++pruned_count;
      EXPECT_LE(a.score, b.score) << label << " candidate " << i << ": the bound is below the score";
      continue;
    }
    EXPECT_EQ(a.eliminated, b.eliminated) << label << " candidate " << i;
    if (b.eliminated == std::optional<std::string>("degenerate_segment") ||
        b.eliminated == std::optional<std::string>("collision"))
      continue;
    EXPECT_EQ(a.values.clearance, b.values.clearance);
    EXPECT_EQ(a.values.friction_alignment, b.values.friction_alignment);
    EXPECT_EQ(a.values.surface_contact, b.values.surface_contact);
    EXPECT_EQ(a.score, b.score) << label << " candidate " << i;
  }
  EXPECT_EQ(pruned.timing.candidates_pruned, pruned_count) << label;
  EXPECT_LE(pruned.timing.candidates_evaluated + pruned_count, static_cast<int>(pruned.candidates.size())) << label;
}

TEST(Pruning, SameBestsOnSeededRandomModels) {
  const auto grippers = shipped_grippers();
  CriteriaWeights gravity;  // the extra criteria weighing too
  gravity.weights.friction_alignment = 1.0;
  gravity.weights.gravity_torque = 2.0;
  int pruned_somewhere = 0;
  for (std::uint64_t seed = 1; seed <= 32; ++seed) {
    const SurfaceModel m = test::random_model(seed);
    for (const CriteriaWeights& w : {CriteriaWeights{}, gravity}) {
      const PlanResult full = run(m, grippers, w, true);
      const PlanResult pruned = run(m, grippers, w, false);
      expect_same_bests(full, pruned, "seed " + std::to_string(seed));
      EXPECT_EQ(full.timing.candidates_pruned, 0);
      pruned_somewhere += pruned.timing.candidates_pruned > 0;
    }
  }
  EXPECT_GT(pruned_somewhere, 32);  // the comparison is not vacuous
}

TEST(Pruning, SameBestsWithOneGripper) {
  // One gripper: per-gripper best = overall best, so pruning is tighter.
  const std::vector<GripperSpec> grippers{test::default_gripper()};
  for (std::uint64_t seed = 100; seed < 110; ++seed) {
    const SurfaceModel m = test::random_model(seed);
    expect_same_bests(run(m, grippers, CriteriaWeights{}, true), run(m, grippers, CriteriaWeights{}, false),
                      "seed " + std::to_string(seed));
  }
}

TEST(Pruning, IdenticalForAnyThreadCount) {
  const SurfaceModel m = test::five_object_model();
  const auto grippers = shipped_grippers();
  const PlanResult one = run(m, grippers, CriteriaWeights{}, false, 1);
  for (int threads : {2, 3}) {
    const PlanResult many = run(m, grippers, CriteriaWeights{}, false, threads);
    EXPECT_EQ(one.best, many.best);
    EXPECT_EQ(one.timing.candidates_evaluated, many.timing.candidates_evaluated);
    EXPECT_EQ(one.timing.candidates_pruned, many.timing.candidates_pruned);
    for (size_t i = 0; i < one.candidates.size(); ++i) {
      EXPECT_EQ(one.candidates[i].eliminated, many.candidates[i].eliminated) << i;
      EXPECT_EQ(one.candidates[i].score, many.candidates[i].score) << i;
    }
  }
}

TEST(Pruning, FiveObjectModelEvaluatesAtMostHalf) {
  // The demo's single gripper: the other objects' bounds fall below the best.
  const SurfaceModel m = test::five_object_model();
  const std::vector<GripperSpec> one{test::default_gripper()};
  const PlanResult full = run(m, one, CriteriaWeights{}, true);
  const PlanResult pruned = run(m, one, CriteriaWeights{}, false);
  expect_same_bests(full, pruned, "one gripper");
  ASSERT_TRUE(pruned.best);
  const int n = static_cast<int>(pruned.candidates.size());
  EXPECT_EQ(full.timing.candidates_evaluated, n);
  EXPECT_LE(2 * pruned.timing.candidates_evaluated, n)
      << pruned.timing.candidates_evaluated << " of " << n << " evaluated";
}

TEST(Pruning, ThreeGrippersStillPrune) {
  // Each gripper's best must stay exact, so fewer candidates can be pruned.
  const SurfaceModel m = test::five_object_model();
  const PlanResult full = run(m, shipped_grippers(), CriteriaWeights{}, true);
  const PlanResult pruned = run(m, shipped_grippers(), CriteriaWeights{}, false);
  expect_same_bests(full, pruned, "three grippers");
  EXPECT_GT(pruned.timing.candidates_pruned, 0);
  EXPECT_LT(pruned.timing.candidates_evaluated, full.timing.candidates_evaluated);
}

TEST(Pruning, BestPerGripperAndObjectAreArgmaxes) {
  const SurfaceModel m = test::five_object_model();
  const auto grippers = shipped_grippers();
  const PlanResult r = run(m, grippers, CriteriaWeights{}, true);
  ASSERT_EQ(r.best_per_gripper.size(), grippers.size());
  ASSERT_EQ(r.best_per_object.size(), m.objects.size());
  for (size_t g = 0; g < grippers.size(); ++g) {
    std::optional<int> best;
    for (const auto& c : r.candidates)
      if (!c.eliminated && c.gripper == static_cast<int>(g) && (!best || c.score > r.candidates[*best].score))
        best = c.id;
    EXPECT_EQ(r.best_per_gripper[g], best) << grippers[g].name;
  }
  for (const auto& o : m.objects) {
    std::optional<int> best;
    for (const auto& c : r.candidates)
      if (!c.eliminated && c.object == o.id && (!best || c.score > r.candidates[*best].score)) best = c.id;
    EXPECT_EQ(r.best_per_object.at(o.id), best) << o.id;
  }
  EXPECT_TRUE(r.best == r.best_per_gripper[static_cast<size_t>(r.candidates[*r.best].gripper)]);
}

TEST(Pruning, WeightsFileSetsExhaustive) {
  // The plan: section's exhaustive flag (scene/load.cpp), and its check.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "graspcell_test_pruning";
  std::filesystem::create_directories(dir);
  auto write = [&](const char* name, const char* text) {
    const auto file = dir / name;
    std::ofstream(file) << text;
    return file;
  };
  EXPECT_TRUE(load_plan_params(write("on.yaml", "plan: {exhaustive: true}\n")).exhaustive);
  EXPECT_FALSE(load_plan_params(write("off.yaml", "plan: {threads: 1}\n")).exhaustive);
  EXPECT_THROW(load_plan_params(write("bad.yaml", "plan: {exhaustive: maybe}\n")), InputError);
  const CriteriaWeights w =
      load_weights(write("w.yaml", "weights: {friction_alignment: 0.5, gravity_torque: 2}\ngravity_torque_scale: 0.1\n"));
  EXPECT_EQ(w.weights.friction_alignment, 0.5);
  EXPECT_EQ(w.weights.gravity_torque, 2.0);
  EXPECT_EQ(w.gravity_torque_scale, 0.1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace graspcell
