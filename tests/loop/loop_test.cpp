// The one loop: stages up to a requested one, given outputs taken as they
// are, the observer told of each stage, on the real demo scene.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <vector>

#include "core/errors.hpp"
#include "loop/loop.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;

const fs::path kSource = GRASPCELL_SOURCE_DIR;

LoopInputs demo_inputs() {
  return load_loop_inputs(kSource / "scenes/demo.yaml", {}, kSource / "scenes/config/weights.yaml",
                          kSource / "scenes/config/lift_protocol.yaml");
}

/// Records the stages in the order the loop reports them.
struct StageLog : LoopObserver {
  std::vector<std::pair<Stage, bool>> seen;
  void stage_done(Stage stage, bool computed, const LoopResult&) override { seen.emplace_back(stage, computed); }
};

/// The demo scene through the whole loop, shared by the tests that compare with it.
class DemoLoop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    inputs_ = new LoopInputs(demo_inputs());
    full_ = new LoopResult(Loop().run(*inputs_, LoopRequest{}));
  }
  static void TearDownTestSuite() {
    delete inputs_;
    delete full_;
  }
  /// The full run's settled scene and model, given: the loop plans and executes only.
  static LoopGiven sensed() {
    LoopGiven given;
    given.settled = full_->settled;
    given.model = full_->model;
    return given;
  }
  /// A request executing `selection` seeded by `seed`.
  static LoopRequest selecting(const ExecuteSelection& selection, std::uint64_t seed) {
    LoopRequest request;
    request.selection = selection;
    request.selection_seed = seed;
    return request;
  }
  static LoopInputs* inputs_;
  static LoopResult* full_;
};
LoopInputs* DemoLoop::inputs_ = nullptr;
LoopResult* DemoLoop::full_ = nullptr;

TEST_F(DemoLoop, RunsEveryStageInOrderAndExecutesTheBest) {
  ASSERT_TRUE(full_->plan && full_->plan->best);
  ASSERT_EQ(full_->trials.size(), 1u);
  EXPECT_EQ(full_->trials[0].request.candidate, full_->plan->best);
  EXPECT_EQ(full_->trials[0].request.selection, "best");
  EXPECT_TRUE(full_->trials[0].outcome.success) << "the demo's chosen grasp lifts its object";
  for (int s = 0; s <= static_cast<int>(Stage::Execute); ++s) EXPECT_GE(full_->timing_ms.ms[s], 0.0) << s;
}

TEST_F(DemoLoop, StopsAtTheRequestedStage) {
  StageLog log;
  LoopRequest request;
  request.last = Stage::Render;
  const LoopResult r = Loop().run(*inputs_, request, {}, &log);
  EXPECT_TRUE(r.settled && r.frame);
  EXPECT_FALSE(r.cloud || r.model || r.plan);
  EXPECT_TRUE(r.trials.empty());
  const std::vector<std::pair<Stage, bool>> expected{{Stage::Settle, true}, {Stage::Render, true}};
  EXPECT_EQ(log.seen, expected);
  // Same scene, same seed: the same images as the full run's.
  EXPECT_EQ(cv::norm(r.frame->left, full_->frame->left, cv::NORM_INF), 0.0);
}

TEST_F(DemoLoop, AGivenModelSkipsRenderAndStereoAndPlansTheSame) {
  StageLog log;
  LoopRequest request;
  request.last = Stage::Plan;
  LoopGiven given;
  given.settled = full_->settled;
  given.model = full_->model;
  const LoopResult r = Loop().run(*inputs_, request, given, &log);
  EXPECT_FALSE(r.frame || r.cloud);
  const std::vector<std::pair<Stage, bool>> expected{
      {Stage::Settle, false}, {Stage::Model, false}, {Stage::Plan, true}};
  EXPECT_EQ(log.seen, expected);
  ASSERT_TRUE(r.plan);
  EXPECT_EQ(r.plan->best, full_->plan->best);
  ASSERT_EQ(r.plan->candidates.size(), full_->plan->candidates.size());
  for (std::size_t i = 0; i < r.plan->candidates.size(); ++i)
    EXPECT_EQ(r.plan->candidates[i].score, full_->plan->candidates[i].score) << i;
}

TEST_F(DemoLoop, ABorrowedCloudIsModelledAndPlannedAsTheSameCloudGiven) {
  LoopRequest request;
  request.last = Stage::Plan;
  request.ground_truth = false;
  LoopGiven owned;
  owned.settled = full_->settled;
  owned.frame = full_->frame;
  owned.cloud = full_->cloud;
  const LoopResult a = Loop().run(*inputs_, request, owned);
  StageLog log;
  LoopGiven borrowed;
  borrowed.settled = full_->settled;
  borrowed.frame = full_->frame;
  borrowed.borrowed_cloud = PointCloudView(*full_->cloud);
  const LoopResult b = Loop().run(*inputs_, request, borrowed, &log);
  EXPECT_FALSE(b.cloud) << "a borrowed cloud is not copied into the result";
  const std::vector<std::pair<Stage, bool>> expected{
      {Stage::Settle, false}, {Stage::Render, false}, {Stage::Model, true}, {Stage::Plan, true}};
  EXPECT_EQ(log.seen, expected);
  ASSERT_TRUE(a.model && b.model && a.plan && b.plan);
  EXPECT_EQ(b.model->point_object, a.model->point_object);
  EXPECT_EQ(b.model->point_object, full_->model->point_object) << "the full run's model, from its own stereo cloud";
  EXPECT_EQ(b.plan->best, a.plan->best);
  ASSERT_EQ(b.plan->candidates.size(), a.plan->candidates.size());
  for (std::size_t i = 0; i < b.plan->candidates.size(); ++i)
    EXPECT_EQ(b.plan->candidates[i].score, a.plan->candidates[i].score) << i;
}

/// A logistic success model that predicts success for side grasps only
/// (`side` = 1) or top grasps only, whatever the criteria.
SuccessModel prefers(GraspKind kind) {
  std::vector<SuccessFeatures> features;
  std::vector<double> targets;
  for (int i = 0; i < 40; ++i) {
    SuccessFeatures f{};
    f.fill(0.1 * (i % 10));
    f[kSuccessFeatureCount - 1] = i % 2;
    features.push_back(f);
    targets.push_back((i % 2 == 1) == (kind == GraspKind::Side) ? 1.0 : 0.0);
  }
  return SuccessModel::fit(SuccessModelKind::Logistic, features, targets, {});
}

TEST_F(DemoLoop, ARankerChoosesTheCandidateItPredictsBestAndTheWeightsStillEliminate) {
  LoopRequest request;
  request.last = Stage::Plan;
  for (GraspKind kind : {GraspKind::Side, GraspKind::Top}) {
    LoopInputs in = *inputs_;
    in.ranker = prefers(kind);
    const LoopResult r = Loop().run(in, request, sensed());
    ASSERT_TRUE(r.plan && r.plan->best);
    ASSERT_EQ(r.plan->candidates.size(), full_->plan->candidates.size());
    const Candidate& best = r.plan->candidates[static_cast<std::size_t>(*r.plan->best)];
    EXPECT_EQ(best.kind, kind);
    EXPECT_FALSE(best.eliminated);
    for (std::size_t i = 0; i < r.plan->candidates.size(); ++i) {
      const Candidate& c = r.plan->candidates[i];
      EXPECT_NE(c.eliminated, Elimination::Pruned) << i;
      // The weights decide what is eliminated, the model only the order (the
      // weighted plan prunes, the ranked one cannot).
      if (full_->plan->candidates[i].eliminated != Elimination::Pruned) {
        EXPECT_EQ(c.eliminated, full_->plan->candidates[i].eliminated) << i;
      }
      if (c.bound) continue;
      EXPECT_EQ(c.score, in.ranker->predict(success_features(c.scores, c.kind))) << i;
      if (!c.eliminated) {
        EXPECT_FALSE(std::isnan(c.values.wrench_quality)) << i;
        EXPECT_LE(c.score, best.score) << i;
      }
    }
  }
}

TEST_F(DemoLoop, ThePlanChecksTheLoadedProtocolsPath) {
  // A shelf at z in [0.295, 0.305] over the whole platform: the demo's top
  // grasps (palm top under 0.15) clear it on the shipped path (approach from
  // 0.05 higher, lift 0.10), not with a 0.4 m lift.
  LoopInputs in = *inputs_;
  ObstacleSpec shelf;
  shelf.shape.kind = ShapeKind::Box;
  shelf.shape.size = Eigen::Vector3d(0.6, 0.6, 0.01);
  shelf.X_WO.translation() = Eigen::Vector3d(0, 0, 0.3);
  in.scene.obstacles.push_back(shelf);
  LoopRequest request;
  request.last = Stage::Plan;
  auto lift_collisions = [](const PlanResult& plan) {
    int n = 0;
    for (const auto& c : plan.candidates) n += c.eliminated == Elimination::LiftCollision;
    return n;
  };
  const LoopResult shipped = Loop().run(in, request, sensed());
  ASSERT_TRUE(shipped.plan && shipped.plan->best);
  EXPECT_EQ(lift_collisions(*shipped.plan), 0);
  in.protocol.lift_height = 0.4;
  const LoopResult high = Loop().run(in, request, sensed());
  ASSERT_TRUE(high.plan);
  EXPECT_GT(lift_collisions(*high.plan), 0);
  EXPECT_NE(high.plan->best, shipped.plan->best);
  // The same plan as plan() given the protocol's path.
  const PlanResult direct =
      plan(*full_->model, in.grippers, in.scene.obstacles, in.weights, in.plan_params, approach_path(in.protocol));
  ASSERT_EQ(direct.candidates.size(), high.plan->candidates.size());
  EXPECT_EQ(direct.best, high.plan->best);
  for (std::size_t i = 0; i < direct.candidates.size(); ++i)
    EXPECT_EQ(direct.candidates[i].eliminated, high.plan->candidates[i].eliminated) << i;
}

TEST_F(DemoLoop, GivenGraspsSkipEveryStageButSettleAndExecute) {
  StageLog log;
  LoopGiven given;
  const TrialRequest best = full_->trials[0].request;
  given.grasps = std::vector<TrialRequest>{best, best};
  LoopRequest request;
  request.trial_jobs = 2;
  const LoopResult r = Loop().run(*inputs_, request, given, &log);
  const std::vector<std::pair<Stage, bool>> expected{{Stage::Settle, true}, {Stage::Execute, true}};
  EXPECT_EQ(log.seen, expected);
  ASSERT_EQ(r.trials.size(), 2u);
  for (const TrialResult& t : r.trials) {
    EXPECT_EQ(t.outcome.success, full_->trials[0].outcome.success);
    EXPECT_EQ(t.outcome.slip_mm, full_->trials[0].outcome.slip_mm) << "a trial is deterministic on any thread";
    EXPECT_EQ(t.outcome.lift_height, full_->trials[0].outcome.lift_height);
  }
}

TEST_F(DemoLoop, ASelectionRunsTheSelectedCandidatesInOrder) {
  const LoopRequest request = selecting(ExecuteSelection{2, 2, false}, 42);
  const LoopResult r = Loop().run(*inputs_, request, sensed());
  const auto chosen = select_candidates(*r.plan, *request.selection, request.selection_seed);
  ASSERT_EQ(r.trials.size(), chosen.size());
  ASSERT_EQ(chosen.size(), 4u);
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    EXPECT_EQ(r.trials[i].request.candidate, chosen[i].first);
    EXPECT_EQ(r.trials[i].request.selection, chosen[i].second);
  }
  EXPECT_EQ(r.trials[0].request.candidate, full_->plan->best);
  EXPECT_EQ(r.trials[0].outcome.slip_mm, full_->trials[0].outcome.slip_mm);
}

TEST_F(DemoLoop, VerdictsDoNotDependOnJobsOrOnTheOtherGrasps) {
  ASSERT_TRUE(full_->trials[0].verdict.has_value()) << "the shipped protocol judges every grasp";
  const LiftVerdict& alone = *full_->trials[0].verdict;
  EXPECT_GE(alone.trials, VerdictParams{}.min_trials);
  EXPECT_LE(alone.trials, VerdictParams{}.max_trials);
  LoopRequest request = selecting(ExecuteSelection{3, 1, false}, 7);
  for (const int jobs : {1, 2}) {
    request.trial_jobs = jobs;
    const LoopResult r = Loop().run(*inputs_, request, sensed());
    ASSERT_FALSE(r.trials.empty());
    ASSERT_EQ(r.trials[0].request.candidate, full_->trials[0].request.candidate);
    const LiftVerdict& v = *r.trials[0].verdict;
    EXPECT_EQ(v.trials, alone.trials) << jobs << " jobs";
    EXPECT_EQ(v.successes, alone.successes);
    EXPECT_EQ(v.sim_s, alone.sim_s) << "the same perturbed trials, bit for bit";
    EXPECT_EQ(v.failures, alone.failures);
  }
  LoopInputs single = *inputs_;
  single.protocol.verdict.max_trials = 0;
  LoopGiven best;
  best.grasps = std::vector<TrialRequest>{full_->trials[0].request};
  const LoopResult r = Loop().run(single, LoopRequest{}, best);
  EXPECT_FALSE(r.trials[0].verdict.has_value());
  EXPECT_EQ(r.trials[0].outcome.slip_mm, full_->trials[0].outcome.slip_mm) << "the nominal trial is unperturbed";
}

TEST_F(DemoLoop, AGraspForAGripperNotLoadedIsAnInputError) {
  LoopGiven given;
  TrialRequest t = full_->trials[0].request;
  t.grasp.gripper = "no_such_gripper";
  given.grasps = std::vector<TrialRequest>{t};
  EXPECT_THROW(Loop().run(*inputs_, LoopRequest{}, given), InputError);
}

/// Sets its token when the stage it watches ends (a deadline passing then).
struct CancelAfter : StageLog {
  CancelAfter(Stage s, std::shared_ptr<CancelToken> t) : stage(s), token(std::move(t)) {}
  void stage_done(Stage s, bool computed, const LoopResult& result) override {
    StageLog::stage_done(s, computed, result);
    if (s == stage) token->cancel();
  }
  Stage stage;
  std::shared_ptr<CancelToken> token;
};

TEST_F(DemoLoop, ACancelledRunStopsAtTheNextStage) {
  const auto token = std::make_shared<CancelToken>();
  LoopRequest request;
  request.cancel = token;
  token->cancel();
  StageLog none;
  EXPECT_THROW(Loop().run(*inputs_, request, {}, &none), Cancelled);
  EXPECT_TRUE(none.seen.empty()) << "a token set before the run: no stage runs";
  // Set when the settle ends: the given grasps' trials never run.
  const auto late = std::make_shared<CancelToken>();
  request.cancel = late;
  CancelAfter settle(Stage::Settle, late);
  LoopGiven given;
  given.grasps = std::vector<TrialRequest>{full_->trials[0].request};
  EXPECT_THROW(Loop().run(*inputs_, request, given, &settle), Cancelled);
  const std::vector<std::pair<Stage, bool>> settled_only{{Stage::Settle, true}};
  EXPECT_EQ(settle.seen, settled_only);
}

TEST_F(DemoLoop, ACancelledTrialRunRunsNoTrial) {
  const GripperSpec& g = inputs_->grippers[0];
  const Grasp grasp = full_->trials[0].request.grasp;
  CancelToken token;
  token.cancel();
  EXPECT_THROW(run_trials(inputs_->scene, *full_->settled, {&g, &g}, {grasp, grasp}, inputs_->protocol, 2, {}, &token),
               Cancelled);
  EXPECT_THROW(judge_grasps(inputs_->scene, *full_->settled, {&g}, {grasp}, {1}, inputs_->protocol, 1, &token),
               Cancelled);
}

TEST_F(DemoLoop, AnUnsetTokenChangesNothing) {
  LoopRequest request;
  request.cancel = std::make_shared<CancelToken>();
  const LoopResult r = Loop().run(*inputs_, request, sensed());
  ASSERT_EQ(r.trials.size(), 1u);
  EXPECT_EQ(r.plan->best, full_->plan->best);
  EXPECT_EQ(r.trials[0].outcome.slip_mm, full_->trials[0].outcome.slip_mm) << "bit for bit";
  EXPECT_EQ(r.trials[0].outcome.lift_height, full_->trials[0].outcome.lift_height);
  EXPECT_EQ(r.trials[0].verdict->sim_s, full_->trials[0].verdict->sim_s);
  EXPECT_EQ(r.trials[0].verdict->successes, full_->trials[0].verdict->successes);
}

// A settle that loses an object stops the loop at the settle stage with an
// InputError naming the scene file and the object: no stage after it runs.
TEST(LostObjects, ASettleThatLosesAnObjectIsAnInputErrorNamingIt) {
  LoopInputs inputs = demo_inputs();
  ASSERT_EQ(inputs.scene.objects.size(), 2u);
  inputs.scene.objects[1].X_WO.translation().x() = 0.45;  // beyond the 0.6 m platform's +x edge
  StageLog log;
  try {
    Loop().run(inputs, LoopRequest{}, {}, &log);
    ADD_FAILURE() << "the lost object was not reported";
  } catch (const LostObjectsError& e) {
    ASSERT_EQ(e.lost().size(), 1u);
    EXPECT_EQ(e.lost()[0].object, 1);
    EXPECT_LT(e.lost()[0].p_WC.z(), -1.0);  // still falling after the 4 s settle
    const std::string what = e.what();
    const std::string expected = (kSource / "scenes/demo.yaml").string() + ": objects: settling lost object '" +
                                 inputs.scene.objects[1].name + "' (index 1): its centre of mass ended at (0.450, -0.050, ";
    EXPECT_NE(what.find(expected), std::string::npos) << what;
  }
  EXPECT_TRUE(log.seen.empty());
}

TEST(CandidateLimit, CountsTwoCandidatesPerSegmentAndGripper) {
  SurfaceModel model;
  ModelObject object;
  Extrusion e;
  // One polygon of n vertices: 2 n candidates per gripper.
  const long n = Limits::max_candidates / 2;
  e.polygon.resize(static_cast<std::size_t>(n), Eigen::Vector2d::Zero());
  object.extrusions.push_back(e);
  model.objects.push_back(object);
  EXPECT_NO_THROW(check_candidate_limit(model, 1, "scene.yaml"));
  try {
    check_candidate_limit(model, 2, "scene.yaml");
    FAIL() << "two grippers double the count past the limit";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find(std::to_string(4 * n)), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("scene.yaml"), std::string::npos) << err.what();
  }
}

TEST(Grippers, TheSameNameTwiceIsAnInputError) {
  const fs::path g = kSource / "grippers/two_one_flat.yaml";
  EXPECT_EQ(load_grippers({g}).size(), 1u);
  try {
    load_grippers({g, g});
    FAIL() << "two grippers named alike";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("used twice"), std::string::npos) << err.what();
  }
}

TEST(Grippers, TheSceneDecidesUnlessOverridden) {
  Scene scene;
  EXPECT_EQ(gripper_files(scene, {}).size(), 1u) << "the shipped default";
  EXPECT_TRUE(fs::is_regular_file(gripper_files(scene, {})[0]));
  scene.grippers = {"a.yaml", "b.yaml"};
  EXPECT_EQ(gripper_files(scene, {}), scene.grippers);
  EXPECT_EQ(gripper_files(scene, {"c.yaml"}), std::vector<fs::path>{"c.yaml"});
}

}  // namespace
}  // namespace graspcell
