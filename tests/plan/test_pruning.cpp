/// Pruning: the bests are identical to an exhaustive plan, the work is not.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/errors.hpp"
#include "expect_same_bests.hpp"
#include "fixtures.hpp"
#include "parsing/load.hpp"
#include "real_scenes.hpp"
#include "../scene/test_files.hpp"

namespace graspcell {
namespace {

using test::expect_same_bests;
using test::shipped_grippers;

PlanResult run(const SurfaceModel& m, const std::vector<GripperSpec>& g, const CriteriaWeights& w, bool exhaustive,
               int threads = 0) {
  PlanParams p;
  p.exhaustive = exhaustive;
  p.threads = threads;
  return plan(m, g, {}, w, p);
}

TEST(Pruning, SameBestsOnSeededRandomModels) {
  const auto grippers = shipped_grippers();
  CriteriaWeights gravity;  // the extra criteria weighing too
  gravity.weights.friction_alignment = 1.0;
  gravity.weights.gravity_torque = 2.0;
  CriteriaWeights physical = gravity;  // and the wrench, area and depth criteria
  physical.weights.wrench_quality = 1.0;
  physical.weights.contact_area = 1.0;
  physical.weights.grasp_depth = 1.0;
  CriteriaWeights paper;
  int pruned_somewhere = 0;
  for (std::uint64_t seed = 1; seed <= 32; ++seed) {
    const SurfaceModel m = test::random_model(seed);
    for (const CriteriaWeights* w : {&paper, &gravity, &physical}) {
      // Weighing epsilon, an exhaustive plan hulls every candidate: one seed in sixteen.
      if (w == &physical && seed % 16 != 1) continue;
      const PlanResult full = run(m, grippers, *w, true);
      const PlanResult pruned = run(m, grippers, *w, false);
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
  const testing::TempDir dir;
  auto write = [&](const char* name, const char* text) { return dir.write(name, text); };
  EXPECT_TRUE(load_plan_params(write("on.yaml", "plan: {exhaustive: true}\n")).exhaustive);
  EXPECT_FALSE(load_plan_params(write("off.yaml", "plan: {threads: 1}\n")).exhaustive);
  EXPECT_THROW(load_plan_params(write("bad.yaml", "plan: {exhaustive: maybe}\n")), InputError);
  const CriteriaWeights w =
      load_weights(write("w.yaml", "weights: {friction_alignment: 0.5, gravity_torque: 2}\ngravity_torque_scale: 0.1\n"));
  EXPECT_EQ(w.weights.friction_alignment, 0.5);
  EXPECT_EQ(w.weights.gravity_torque, 2.0);
  EXPECT_EQ(w.gravity_torque_scale, 0.1);
}

}  // namespace
}  // namespace graspcell

namespace graspcell::plan_detail {
namespace {

/// The shipped protocol's path, as the loop passes it to plan().
const ApproachPath kPath = approach_path(LiftProtocol{});

/// Candidate poses of a model, and the same poses moved by up to 1 cm and
/// turned by up to 0.3 rad about z_W (so the bounds see poses the generator
/// never makes: off-centre, askew, into neighbouring objects).
std::vector<Candidate> jittered_candidates(const SurfaceModel& m, const std::vector<GripperSpec>& grippers,
                                           std::mt19937_64& rng) {
  std::vector<Candidate> out = generate_candidates(m, grippers, PlanParams{});
  std::uniform_real_distribution<double> offset(-0.01, 0.01), turn(-0.3, 0.3);
  const size_t n = out.size();
  for (size_t i = 0; i < n; ++i) {
    if (out[i].eliminated) continue;
    Candidate c = out[i];
    const Eigen::Vector3d shift(offset(rng), offset(rng), offset(rng));
    c.grasp.X_WG.linear() = Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitZ()) * c.grasp.X_WG.linear();
    c.grasp.X_WG.translation() += shift;
    out.push_back(c);
  }
  return out;
}

TEST(Bounds, NeverBelowTheFullEvaluation) {
  // Every stage's bound against the full evaluation, candidate by candidate,
  // for all candidates (accepted or not) of seeded random models, jittered,
  // with the three shipped grippers and three weightings.
  const auto grippers = test::shipped_grippers();
  CriteriaWeights extra;
  extra.weights.friction_alignment = 1.0;
  extra.weights.gravity_torque = 2.0;
  CriteriaWeights contact_heavy;
  contact_heavy.weights = CriterionWeights{0.5, 0.2, 1.0, 3.0, 3.0, 4.0, 0.5, 0.5};
  contact_heavy.surface_contact_scale = 2.0;
  CriteriaWeights physical;  // the criteria beyond the paper's seven only
  physical.weights = CriterionWeights{0, 0, 0, 0, 0, 0, 0, 0, 1.0, 1.0, 1.0};
  const PlanParams params;
  std::mt19937_64 rng(42);
  int checked = 0, tighter = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const SurfaceModel m = test::random_model(seed);
    const ModelBounds bounds = model_bounds(m);
    for (const Candidate& c : jittered_candidates(m, grippers, rng)) {
      if (c.eliminated) continue;
      const ModelObject& o = m.objects[static_cast<size_t>(c.object)];
      const GripperSpec& g = grippers[static_cast<size_t>(c.gripper)];
      const Eigen::Isometry3d& X = c.grasp.X_WG;
      const double opening = c.grasp.opening;
      const CriteriaValues pose = pose_criteria(o, X);
      const int reach = reachable_extrusions(o, g, X, opening);
      const Evaluation full = evaluate_criteria(m, o, {}, g, X, opening, params, 0.003, kPath);
      const CriteriaValues& v = full.values;
      const CoarseStage coarse =
          coarse_stage(m, bounds, o, {}, g, X, opening, params, 0.003, cheap_optimistic(pose, reach, CriteriaWeights{}),
                       kPath);
      // The raw bounds; the coarse stage decides criterion 1 but for the lift.
      EXPECT_EQ(coarse.collision, full.collision == CollisionPhase::Lift ? CollisionPhase::None : full.collision);
      EXPECT_LE(v.surface_contact, reach);
      EXPECT_LE(v.clearance, coarse.clearance_upper);
      EXPECT_TRUE(!coarse.contact || full.contact);
      EXPECT_LE(coarse.optimistic.clearance_deviation, v.clearance_deviation);
      EXPECT_LE(coarse.optimistic.angle_stddev, v.angle_stddev);
      EXPECT_GE(coarse.optimistic.surface_contact, v.surface_contact);
      // The coarse rays are the full probe's, and completing them gives the full probe.
      const auto all = probe_pads(o, g, X, opening, params);
      const auto completed = complete_probe(o, g, X, opening, params, coarse.faces);
      ASSERT_EQ(all.size(), completed.size());
      for (size_t f = 0; f < all.size(); ++f) {
        ASSERT_EQ(all[f].rays.size(), completed[f].rays.size());
        for (size_t r = 0; r < all[f].rays.size(); ++r) {
          ASSERT_EQ(all[f].rays[r].has_value(), completed[f].rays[r].has_value());
          if (all[f].rays[r]) {
            EXPECT_EQ(all[f].rays[r]->gap, completed[f].rays[r]->gap);
            EXPECT_EQ(all[f].rays[r]->extrusion, completed[f].rays[r]->extrusion);
          }
        }
      }
      // The score bounds, in the same arithmetic as the score.
      for (const CriteriaWeights& w : {CriteriaWeights{}, extra, contact_heavy, physical}) {
        const double score = weighted_score(normalise(v, w, g.interface), w.weights);
        const CoarseStage stage = coarse_stage(m, bounds, o, {}, g, X, opening, params, w.contact_tolerance,
                                               cheap_optimistic(pose, reach, w), kPath);
        const double cheap = score_upper_bound(pose, reach, w, g.interface);
        const double refined = bound_score(stage.optimistic, w, g.interface);
        EXPECT_LE(score, refined) << "seed " << seed << " candidate " << c.id;
        EXPECT_LE(refined, cheap) << "seed " << seed << " candidate " << c.id;
        tighter += refined < cheap;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20000);
  EXPECT_GT(tighter, checked / 2);  // the coarse stage does tighten
}

TEST(Cancel, ASetTokenStopsThePlanPrunedOrExhaustiveAnUnsetOneChangesNothing) {
  const SurfaceModel m = test::five_object_model();
  const auto grippers = shipped_grippers();
  for (const bool exhaustive : {false, true}) {
    PlanParams params;
    params.exhaustive = exhaustive;
    const PlanResult plain = plan(m, grippers, {}, CriteriaWeights{}, params, approach_path(LiftProtocol{}));
    CancelToken token;
    const PlanResult unset = plan(m, grippers, {}, CriteriaWeights{}, params, approach_path(LiftProtocol{}), &token);
    EXPECT_EQ(unset.best, plain.best);
    ASSERT_EQ(unset.candidates.size(), plain.candidates.size());
    for (size_t i = 0; i < plain.candidates.size(); ++i) {
      EXPECT_EQ(unset.candidates[i].eliminated, plain.candidates[i].eliminated) << i;
      EXPECT_EQ(unset.candidates[i].score, plain.candidates[i].score) << i;
    }
    token.cancel();
    EXPECT_THROW(plan(m, grippers, {}, CriteriaWeights{}, params, approach_path(LiftProtocol{}), &token), Cancelled)
        << (exhaustive ? "exhaustive" : "pruned");
    PlanResult copy = plain;
    EXPECT_THROW(complete_wrench_quality(copy, m, grippers, CriteriaWeights{}, params, {*plain.best}, &token),
                 Cancelled);
  }
}

}  // namespace
}  // namespace graspcell::plan_detail
