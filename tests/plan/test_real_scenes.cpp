/// Plans on real surface models: scenes written as YAML, rendered, matched by
/// SGBM and modelled (real_scenes.hpp), then planned with the shipped grippers.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <string>

#include "expect_same_bests.hpp"
#include "fixtures.hpp"
#include "plan/plan.hpp"
#include "real_scenes.hpp"

/// LeakSanitizer hook (read only in sanitizer builds): Mesa 22's OSMesa keeps
/// about 200 bytes per context after OSMesaDestroyContext (tools/lsan.supp).
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace graspcell {
namespace {

/// One loop (one OSMesa context) for the whole suite (creating one costs tens of ms).
Loop& loop() {
  static Loop l(640, 480);
  return l;
}

SurfaceModel sensed_model(const std::string& yaml, const std::string& stem) {
  return test::sense_scene(test::load_scene_text(yaml, stem), loop()).model;
}

PlanResult run(const SurfaceModel& m, const std::vector<GripperSpec>& g, bool exhaustive, int threads = 0,
               const CriteriaWeights& w = CriteriaWeights{}) {
  PlanParams p;
  p.exhaustive = exhaustive;
  p.threads = threads;
  return plan(m, g, {}, w, p);
}

/// Scene text around `objects` (YAML list items), under the demo's rig.
std::string scene_with(const std::string& objects) {
  return "name: plan_real\nseed: 3\n"
         "platform: {size: [0.6, 0.6], texture: {colour: [0.35, 0.35, 0.38], contrast: 0.7, feature_size: 0.004}}\n"
         "camera: {width: 640, height: 480, focal_length: 600, baseline: 0.06,\n"
         "         pose: {position: [0, 0, 0.75], quaternion: [1, 0, 0, 0]}}\n"
         "sensor: {num_disparities: 64, min_disparity: 16, noise_stddev: 2}\n"
         "objects:\n" +
         objects;
}

std::string box(const std::string& name, double sx, double sy, double sz, double x, double y, double z,
                double yaw) {
  return "  - name: " + name + "\n    shape: {type: box, size: [" + std::to_string(sx) + ", " + std::to_string(sy) +
         ", " + std::to_string(sz) + "]}\n    pose: {position: [" + std::to_string(x) + ", " + std::to_string(y) +
         ", " + std::to_string(z) + "], rpy: [0, 0, " + std::to_string(yaw) +
         "]}\n    mass: 0.2\n    texture: {colour: [0.8, 0.45, 0.2], contrast: 0.6, feature_size: 0.003}\n";
}

TEST(RealScenes, FiveObjectScenesSameBestsEvaluatingAtMostHalf) {
  // The goal: on five-object scenes with the three grippers, the
  // pruned plan's best and per-gripper bests are the exhaustive plan's, and
  // at most half of the candidates are fully evaluated.
  const auto grippers = test::shipped_grippers();
  int evaluated = 0, candidates = 0, five = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const std::string label = "seed " + std::to_string(seed);
    const SurfaceModel m = sensed_model(test::seeded_scene_yaml(seed), "seeded");
    const PlanResult full = run(m, grippers, true);
    const PlanResult pruned = run(m, grippers, false);
    ASSERT_TRUE(full.best) << label;
    test::expect_same_bests(full, pruned, label);
    if (m.objects.size() != 5) continue;  // segmentation merged or split objects: bests checked, not the work
    ++five;
    const int n = static_cast<int>(pruned.candidates.size());
    EXPECT_LE(2 * pruned.timing.candidates_evaluated, n) << label << ": " << pruned.timing.candidates_evaluated
                                                         << " of " << n << " evaluated";
    evaluated += pruned.timing.candidates_evaluated;
    candidates += n;
  }
  EXPECT_GE(five, 6);                    // the model stage sees five objects in most of them
  EXPECT_LE(5 * evaluated, candidates);  // in all, at most a fifth (measured: under a tenth)
}

TEST(RealScenes, ExtraCriteriaAtWeightZeroLeaveTheRankingAlone) {
  // The paper's ranking on a sensed five-object scene with the three
  // grippers: with the new criteria's weights 0 (the default), scaling their
  // normalisation wildly changes their scores but no candidate's score,
  // elimination or the bests; each score is the weighted sum of the paper's
  // criteria alone, and the new criteria are filled for evaluated candidates
  // (epsilon, unweighed, in neither plan: complete_wrench_quality() fills it
  // in without changing a score).
  const SurfaceModel m = sensed_model(test::seeded_scene_yaml(2), "extra");
  const auto grippers = test::shipped_grippers();
  CriteriaWeights rescaled;
  rescaled.wrench_quality_scale = 1e-3;
  rescaled.contact_area_scale = 1e-6;
  rescaled.grasp_depth_scale = 1e-3;
  for (bool exhaustive : {true, false}) {
    PlanResult a = run(m, grippers, exhaustive);
    const PlanResult b = run(m, grippers, exhaustive, 0, rescaled);
    std::vector<int> all(a.candidates.size());
    std::iota(all.begin(), all.end(), 0);
    const std::vector<Candidate> before = a.candidates;
    complete_wrench_quality(a, m, grippers, CriteriaWeights{}, PlanParams{}, all);
    ASSERT_TRUE(a.best);
    EXPECT_EQ(a.best, b.best);
    EXPECT_EQ(a.best_per_gripper, b.best_per_gripper);
    ASSERT_EQ(a.candidates.size(), b.candidates.size());
    int with_epsilon = 0;
    for (size_t i = 0; i < a.candidates.size(); ++i) {
      const Candidate& c = a.candidates[i];
      EXPECT_EQ(c.score, b.candidates[i].score) << i;
      EXPECT_EQ(c.score, before[i].score) << i;
      EXPECT_TRUE(std::isnan(before[i].values.wrench_quality)) << i;
      EXPECT_TRUE(std::isnan(b.candidates[i].values.wrench_quality)) << i;
      EXPECT_EQ(c.eliminated, b.candidates[i].eliminated) << i;
      CriteriaScores paper = c.scores;
      paper.wrench_quality = paper.contact_area = paper.grasp_depth = 0.0;
      EXPECT_EQ(c.score, weighted_score(paper, CriterionWeights{})) << i;
      if (c.bound || c.eliminated) continue;
      EXPECT_GT(c.values.contact_area, 0.0) << i;
      EXPECT_GT(c.values.grasp_depth, 0.0) << i;
      with_epsilon += c.values.wrench_quality > 0.0;
      EXPECT_FALSE(std::isnan(c.values.wrench_quality)) << i;
    }
    EXPECT_GT(with_epsilon, 0);
  }
}

TEST(RealScenes, PrunedPlanIdenticalForAnyThreadCount) {
  const SurfaceModel m = sensed_model(test::seeded_scene_yaml(3), "threads");
  const auto grippers = test::shipped_grippers();
  const PlanResult one = run(m, grippers, false, 1);
  for (int threads : {2, 3}) {
    const PlanResult many = run(m, grippers, false, threads);
    EXPECT_EQ(one.best, many.best);
    EXPECT_EQ(one.best_per_gripper, many.best_per_gripper);
    EXPECT_EQ(one.best_per_object, many.best_per_object);
    EXPECT_EQ(one.timing.candidates_evaluated, many.timing.candidates_evaluated);
    EXPECT_EQ(one.timing.candidates_coarse, many.timing.candidates_coarse);
    EXPECT_EQ(one.timing.candidates_pruned, many.timing.candidates_pruned);
    ASSERT_EQ(one.candidates.size(), many.candidates.size());
    for (size_t i = 0; i < one.candidates.size(); ++i) {
      EXPECT_EQ(one.candidates[i].eliminated, many.candidates[i].eliminated) << i;
      EXPECT_EQ(one.candidates[i].score, many.candidates[i].score) << i;
      EXPECT_EQ(one.candidates[i].bound, many.candidates[i].bound) << i;
    }
  }
}

TEST(RealScenes, BoxBestIsCentredClosingAcrossItsShortSide) {
  // 0.12 x 0.05 x 0.06 box turned by 0.4 rad: the flat gripper (opening 0.10)
  // can only close across the 0.05 side. The best grasp is on the box's
  // centre and closes along its short axis.
  const double yaw = 0.4, cx = 0.03, cy = -0.02;
  const SurfaceModel m = sensed_model(scene_with(box("box", 0.12, 0.05, 0.06, cx, cy, 0.03, yaw)), "box");
  ASSERT_EQ(m.objects.size(), 1u);
  const std::vector<GripperSpec> flat{test::shipped_grippers()[0]};
  for (bool exhaustive : {true, false}) {
    const PlanResult r = run(m, flat, exhaustive);
    ASSERT_TRUE(r.best);
    const Candidate& best = r.candidates[static_cast<size_t>(*r.best)];
    EXPECT_EQ(best.kind, GraspKind::Top);
    const Eigen::Vector2d short_axis(-std::sin(yaw), std::cos(yaw));
    const Eigen::Vector2d long_axis(std::cos(yaw), std::sin(yaw));
    const Eigen::Vector2d closing = best.grasp.X_WG.linear().col(1).head<2>();
    EXPECT_GT(std::abs(closing.dot(short_axis)), std::cos(5.0 * M_PI / 180.0));  // within 5 deg
    const Eigen::Vector2d offset = best.grasp.X_WG.translation().head<2>() - Eigen::Vector2d(cx, cy);
    // Across: the chord midpoint, off by the stereo outline's few mm. Along:
    // the midpoint of the long side's segment (approxPolyDP cuts the noisy
    // outline into several), the centred ones winning on centroid distance.
    EXPECT_LT(std::abs(offset.dot(short_axis)), 0.004);
    EXPECT_LT(std::abs(offset.dot(long_axis)), 0.025);
  }
}

TEST(ModelledScenes, TopOfAPileWinsOnHeight) {
  // Two equal 0.05 m cubes as the model stage makes them (1 cm layers, 2 mm
  // jitter), one on the platform, one on a 0.16 x 0.16 x 0.03 slab (its
  // extrusions from the slab's top, the surface below it): the same
  // geometry 3 cm higher. Top grasp heights (finger length L): the low cube
  // max(0.005, 0.05 - L) + L/2, the raised one max(0.035, 0.08 - L) + L/2,
  // higher by 0.03 with every shipped gripper (L 0.06 to 0.09). Everything
  // else equal up to the jitter, the raised cube wins, for every gripper.
  // (On a rendered pile the model stage currently extends the raised cube
  // down to the platform, through the slab; this tests the planner alone.)
  std::mt19937_64 rng(7);
  SurfaceModel m;
  m.objects.push_back(test::box_object(0, 0.08, 0.0, 0.16, 0.16, 0.03));
  m.objects.push_back(test::layered_object(1, -0.12, 0.0, 0.05, 0.05, 0.2, 5, 0.01, 0.002, rng));
  ModelObject raised = test::layered_object(2, 0.08, 0.0, 0.05, 0.05, 0.2, 5, 0.01, 0.002, rng);
  for (auto& e : raised.extrusions) {
    e.z_bottom += 0.03;
    e.z_top += 0.03;
  }
  m.objects.push_back(test::make_object(2, raised.extrusions));
  const auto grippers = test::shipped_grippers();
  for (bool exhaustive : {true, false}) {
    const PlanResult r = run(m, grippers, exhaustive);
    ASSERT_TRUE(r.best);
    EXPECT_EQ(r.candidates[static_cast<size_t>(*r.best)].object, 2);
    for (size_t g = 0; g < grippers.size(); ++g) {
      ASSERT_TRUE(r.best_per_gripper[g]) << grippers[g].name;
      const Candidate& b = r.candidates[static_cast<size_t>(*r.best_per_gripper[g])];
      EXPECT_EQ(b.object, 2) << grippers[g].name;
      if (exhaustive) {  // the low cube's best with the same gripper: 3 cm lower
        std::optional<int> low;
        for (const auto& c : r.candidates)
          if (!c.eliminated && c.object == 1 && c.gripper == static_cast<int>(g) &&
              (!low || c.score > r.candidates[static_cast<size_t>(*low)].score))
            low = c.id;
        ASSERT_TRUE(low) << grippers[g].name;
        EXPECT_NEAR(b.values.height - r.candidates[static_cast<size_t>(*low)].values.height, 0.03, 1e-9)
            << grippers[g].name;
      }
    }
  }
}

TEST(RealScenes, ThePaddedGripperTakesAWideBox) {
  // 0.105 m square box: wider than the flat (0.10) and grooved (0.08)
  // openings, within the padded one (0.12), whose best is the overall best
  // and closes across the box's full width. (On a clean
  // outline the flat and grooved grippers get no grasp at all; the
  // stereo outline's corner spikes can give them a poor one, so that is
  // tested on the hand-built box, Grippers.OnlyThePaddedOneSpansAWideBox.)
  const SurfaceModel m = sensed_model(scene_with(box("wide", 0.105, 0.105, 0.05, -0.02, 0.03, 0.025, 0.3)), "wide");
  ASSERT_EQ(m.objects.size(), 1u);
  const auto grippers = test::shipped_grippers();
  for (bool exhaustive : {true, false}) {
    const PlanResult r = run(m, grippers, exhaustive);
    ASSERT_TRUE(r.best_per_gripper[2]);
    EXPECT_EQ(r.best, r.best_per_gripper[2]);
    const Candidate& best = r.candidates[static_cast<size_t>(*r.best)];
    EXPECT_LT(best.values.clearance, (0.12 - 0.1) / 2);  // the box fills the opening but for a few mm a side
  }
}

}  // namespace
}  // namespace graspcell
