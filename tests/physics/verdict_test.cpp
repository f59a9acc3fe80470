#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/stats.hpp"
#include "grasps.hpp"
#include "parsing/load.hpp"
#include "physics/physics.hpp"
#include "physics/verdict.hpp"

namespace graspcell {
namespace {
using test::top_grasp;
using test::top_height;

TEST(Wilson, HandComputedIntervals) {
  // 4 of 4 at z 1.96: lo = n / (n + z^2) = 4 / 7.8416.
  auto [lo, hi] = wilson_interval(4, 4, 1.96);
  EXPECT_NEAR(lo, 4.0 / (4.0 + 1.96 * 1.96), 1e-12);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  // 0 of 4 mirrors it.
  std::tie(lo, hi) = wilson_interval(0, 4, 1.96);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 1.0 - 4.0 / (4.0 + 1.96 * 1.96), 1e-12);
  // 5 of 10: centred on 0.5, half width z sqrt(0.025 + z^2/400) / (1 + z^2/10).
  std::tie(lo, hi) = wilson_interval(5, 10, 1.96);
  const double half = 1.96 * std::sqrt(0.025 + 1.96 * 1.96 / 400.0) / (1.0 + 1.96 * 1.96 / 10.0);
  EXPECT_NEAR(lo, 0.5 - half, 1e-12);
  EXPECT_NEAR(hi, 0.5 + half, 1e-12);
  EXPECT_TRUE(std::isnan(wilson_interval(0, 0).first));
}

TEST(SequentialStop, UnanimousFourStopAndSplitsRunToTheLimit) {
  const VerdictParams p;  // min 4, max 16, batch 2, threshold 0.5, z 1.96
  EXPECT_EQ(next_batch(p, 0, 0), 4);
  EXPECT_FALSE(verdict_settled(p, 3, 3));
  EXPECT_TRUE(verdict_settled(p, 4, 4));   // lo 0.51 > 0.5
  EXPECT_TRUE(verdict_settled(p, 0, 4));   // hi 0.49 < 0.5
  EXPECT_EQ(next_batch(p, 4, 4), 0);
  EXPECT_FALSE(verdict_settled(p, 3, 4));  // 3 of 4: [0.30, 0.95] holds 0.5
  EXPECT_EQ(next_batch(p, 3, 4), 2);
  EXPECT_EQ(next_batch(p, 8, 15), 1);      // never past max_trials
  EXPECT_TRUE(verdict_settled(p, 8, 16));  // the limit
  EXPECT_EQ(next_batch(p, 8, 16), 0);
}

TEST(Perturbation, SeededPureAndOfTheDocumentedSpread) {
  const VerdictParams p;
  const TrialPerturbation a = sample_perturbation(p, 7, 3, 2);
  const TrialPerturbation b = sample_perturbation(p, 7, 3, 2);
  EXPECT_TRUE(a.X_GG.isApprox(b.X_GG, 0.0));
  EXPECT_EQ(a.mass_scale, b.mass_scale);
  EXPECT_FALSE(a.X_GG.isApprox(sample_perturbation(p, 7, 4, 2).X_GG));
  // Over many draws: position error sd ~ 2 mm per axis, angle ~ 1 deg per
  // axis, scales within [0.8, 1.2] with mean ~ 1.
  const int n = 4000;
  double sum2 = 0.0, angle2 = 0.0, scale_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const TrialPerturbation t = sample_perturbation(p, 11, i, 1);
    sum2 += t.X_GG.translation().squaredNorm() / 3.0;
    angle2 += std::pow(Eigen::AngleAxisd(t.X_GG.linear()).angle(), 2) / 3.0;
    ASSERT_GE(t.mass_scale[0], 0.8);
    ASSERT_LE(t.mass_scale[0], 1.2);
    ASSERT_GE(t.friction_scale[0], 0.8);
    ASSERT_LE(t.friction_scale[0], 1.2);
    scale_sum += t.friction_scale[0];
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.002, 0.0001);
  EXPECT_NEAR(std::sqrt(angle2 / n) * 180.0 / 3.14159265358979, 1.0, 0.05);
  EXPECT_NEAR(scale_sum / n, 1.0, 0.01);
}

TEST(Verdict, SummaryCountsSuccessesAndFailuresByReason) {
  std::vector<LiftOutcome> o(5);
  o[0].success = o[1].success = o[2].success = true;
  o[3].failure = LiftFailure::Missed;
  o[4].failure = LiftFailure::DroppedDuringLift;
  for (LiftOutcome& x : o) x.sim_s = 2.0;
  const LiftVerdict v = summarize_verdict(VerdictParams{}, o);
  EXPECT_EQ(v.trials, 5);
  EXPECT_EQ(v.successes, 3);
  EXPECT_DOUBLE_EQ(v.p_success, 0.6);
  EXPECT_EQ(v.failures.at(LiftFailure::Missed), 1);
  EXPECT_EQ(v.failures.at(LiftFailure::DroppedDuringLift), 1);
  EXPECT_DOUBLE_EQ(v.sim_s, 10.0);
  const auto [lo, hi] = wilson_interval(3, 5, VerdictParams{}.z);
  EXPECT_DOUBLE_EQ(v.lo, lo);
  EXPECT_DOUBLE_EQ(v.hi, hi);
  EXPECT_TRUE(v.unstable.empty());
}

TEST(Verdict, SummaryNamesEachUnstableTrialWithItsPhaseBodiesAndCondition) {
  std::vector<LiftOutcome> o(4);
  o[0].success = o[2].success = true;
  for (const int j : {1, 3}) {
    o[j].failure = LiftFailure::UnstableSimulation;
    o[j].instability = Instability{j == 1 ? "close" : "shake", {"paired finger 2", "object 0 (box_0)"},
                                   "penetration 11.2 mm > max_penetration 10.0 mm"};
  }
  const LiftVerdict v = summarize_verdict(VerdictParams{}, o);
  EXPECT_EQ(v.failures.at(LiftFailure::UnstableSimulation), 2);
  ASSERT_EQ(v.unstable.size(), 2u);
  EXPECT_EQ(v.unstable[0].trial, 1);
  EXPECT_EQ(v.unstable[0].instability.phase, "close");
  EXPECT_EQ(v.unstable[1].trial, 3);
  EXPECT_EQ(v.unstable[1].instability.phase, "shake");
  EXPECT_EQ(v.unstable[1].instability.bodies, o[3].instability->bodies);
  EXPECT_EQ(v.refined, 0);
  // A trial refined after an unstable run counts as refined, whatever its end.
  o[0].refinements = 1;
  o[3].refinements = 2;
  EXPECT_EQ(summarize_verdict(VerdictParams{}, o).refined, 2);
}

Scene demo_scene() { return load_scene(std::filesystem::path(GRASPCELL_SOURCE_DIR) / "scenes/demo.yaml"); }

TEST(PerturbedTrial, TheGraspMovesByTheErrorAndAHeavierBoxIsDropped) {
  const Scene s = demo_scene();
  const SettledScene st = settle(s, SettleParams{});
  const GripperSpec g;
  const Eigen::Vector3d c = st.X_WO[0].translation();
  const Grasp grasp = top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.06);
  // 3 cm sideways along x_G: the fingers close beside the box, on nothing.
  TrialPerturbation off;
  off.X_GG.translation() = Eigen::Vector3d(0.0, 0.0, 0.0);
  off.X_GG.translation().x() = 0.06;
  const LiftOutcome missed = run_lift_trial(s, st, g, grasp, {}, &off);
  EXPECT_FALSE(missed.success);
  // The box 40 times heavier (8 kg) than the grip can hold.
  TrialPerturbation heavy;
  heavy.mass_scale = {40.0, 1.0};
  const LiftOutcome dropped = run_lift_trial(s, st, g, grasp, {}, &heavy);
  EXPECT_FALSE(dropped.success);
  EXPECT_TRUE(run_lift_trial(s, st, g, grasp, {}, nullptr).success);
}

TEST(Instability, NamesThePhaseTheBodiesAndTheCondition) {
  const Scene s = demo_scene();
  const SettledScene st = settle(s, SettleParams{});
  const GripperSpec g;
  const Eigen::Vector3d c = st.X_WO[0].translation();
  LiftProtocol p;
  p.max_penetration = 1e-6;  // any resting contact of the held box breaks it
  const LiftOutcome out = run_lift_trial(s, st, g, top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.06), p);
  ASSERT_EQ(out.failure, LiftFailure::UnstableSimulation);
  ASSERT_TRUE(out.instability.has_value());
  EXPECT_NE(out.instability->condition.find("penetration"), std::string::npos) << out.instability->condition;
  EXPECT_NE(out.instability->condition.find("> max_penetration 0.0 mm"), std::string::npos);
  ASSERT_EQ(out.instability->bodies.size(), 2u);
  const std::string pair = out.instability->bodies[0] + " & " + out.instability->bodies[1];
  EXPECT_NE(pair.find("object 0 (" + s.objects[0].name + ")"), std::string::npos) << pair;
  EXPECT_FALSE(out.instability->phase.empty());
  // Refined at finer steps as often as the protocol allows, unstable each time.
  EXPECT_EQ(out.refinements, p.refine_attempts);
  ASSERT_TRUE(out.refined_from.has_value());
  EXPECT_NE(out.refined_from->condition.find("penetration"), std::string::npos);
  p.refine_attempts = 0;
  const LiftOutcome once = run_lift_trial(s, st, g, top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.06), p);
  EXPECT_EQ(once.failure, LiftFailure::UnstableSimulation);
  EXPECT_EQ(once.refinements, 0);
  EXPECT_FALSE(once.refined_from.has_value());
  EXPECT_LT(once.wall_ms, out.wall_ms);
  // A stable trial carries none.
  const LiftOutcome stable = run_lift_trial(s, st, g, top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.06), {});
  EXPECT_FALSE(stable.instability.has_value());
  EXPECT_EQ(stable.refinements, 0);
}

}  // namespace
}  // namespace graspcell
