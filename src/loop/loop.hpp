#pragma once
/// The one loop: settle -> render -> stereo -> model -> plan -> execute, up to
/// a requested last stage, any stage's output given instead of computed.
/// Every front end (the `graspcell` verbs, experiments, benchmarks) runs the
/// stages through it; none sequences them itself (docs/architecture.md).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/cancel.hpp"
#include "core/errors.hpp"
#include "core/params.hpp"
#include "model/model.hpp"
#include "physics/physics.hpp"
#include "physics/verdict.hpp"
#include "plan/plan.hpp"
#include "rank/success_model.hpp"
#include "render/render.hpp"
#include "scene/gripper.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// The loop's stages, in order.
enum class Stage { Settle = 0, Render = 1, Stereo = 2, Model = 3, Plan = 4, Execute = 5 };

/// "settle", "render", "stereo", "model", "plan", "execute".
const char* stage_name(Stage stage);

/// What a run reads and never changes, loaded and validated once: the scene
/// and every stage's parameters.
struct LoopInputs {
  Scene scene;
  std::vector<GripperSpec> grippers;  ///< candidates are planned for each; names unique
  CriteriaWeights weights;
  PlanParams plan_params;
  LiftProtocol protocol;
  SettleParams settle;
  /// Rank by this success model instead of the weighted sum (rank_by_model;
  /// docs/calibration.md, "Fitted ranker"): the plan is then exhaustive and
  /// wrench_quality is computed for every scored candidate. Eliminations
  /// still follow `weights`.
  std::optional<SuccessModel> ranker;
};

/// The gripper files a scene uses: `overrides` if any, else the scene's
/// `grippers`, else the shipped default (data_dir()/grippers/two_one_flat.yaml).
std::vector<std::filesystem::path> gripper_files(const Scene& scene,
                                                 const std::vector<std::filesystem::path>& overrides);

/// Loads gripper files in order. Throws InputError(file, 0, "name", ...) when
/// two grippers share a name (a plan names its gripper by name).
std::vector<GripperSpec> load_grippers(const std::vector<std::filesystem::path>& files);

/// The gripper of that name. Throws InputError(file, 0, "gripper", ...) if
/// `grippers` has none (a grasp names a gripper this run does not load).
const GripperSpec& gripper_named(const std::vector<GripperSpec>& grippers, const std::string& name,
                                 const std::filesystem::path& file);

/// Loads the scene, its grippers (gripper_files(scene, gripper_overrides)),
/// the weights and plan parameters from `weights_file`, and the lift protocol
/// and settle parameters from `protocol_file`. Throws InputError.
LoopInputs load_loop_inputs(const std::filesystem::path& scene_file,
                            const std::vector<std::filesystem::path>& gripper_overrides,
                            const std::filesystem::path& weights_file, const std::filesystem::path& protocol_file);

/// Which candidates of a plan the execute stage runs besides (or instead of)
/// the best (`execute:` of an experiment file).
struct ExecuteSelection {
  int top = 5;      ///< the K best accepted candidates by score (ties: lower id), >= 0
  int sample = 5;   ///< M more, one drawn from each of M equal score-quantile strata of the rest, >= 0
  bool include_eliminated = false;  ///< the rest also holds eliminated candidates (not degenerate, not pruned)
};

/// Which candidates to execute and why: (candidate id, "top" | "sample"),
/// top ones first in rank order, then samples in stratum order. Top K: the
/// best accepted candidates (score descending, ties to the lower id). The
/// rest (accepted candidates below the top K, and with include_eliminated
/// the eliminated ones except "degenerate_segment" and "pruned"), ordered the
/// same way, is cut into `sample` strata of equal size (stratum s holds
/// positions [floor(s n / M), floor((s + 1) n / M))); one candidate is drawn
/// uniformly from each non-empty stratum with a std::mt19937_64 seeded by
/// `seed`. Pure and deterministic.
std::vector<std::pair<int, std::string>> select_candidates(const PlanResult& plan, const ExecuteSelection& selection,
                                                           std::uint64_t seed);

/// One grasp for the execute stage to run.
struct TrialRequest {
  Grasp grasp;
  std::optional<int> candidate;   ///< its id in the plan, if it came from one
  std::string selection;          ///< why it runs: "best", "top", "sample" or "given"
};

/// A grasp that was run and what happened.
struct TrialResult {
  TrialRequest request;
  LiftOutcome outcome;                 ///< the nominal trial: the grasp exactly as planned
  std::optional<LiftVerdict> verdict;  ///< the robust verdict (protocol.verdict.max_trials > 0)
};

/// What to run.
struct LoopRequest {
  Stage last = Stage::Execute;      ///< the last stage to run
  bool ground_truth = true;         ///< render the ground-truth depth and mask too
  bool label_by_colour = true;      ///< model: give it the left image (colour labels; colour_refit needs it anyway)
  bool evaluate_sensing = false;    ///< with ground truth: depth error and segmentation against it (LoopResult::sensing)
  /// Execute: these candidates (an experiment's selection, seeded by
  /// selection_seed) instead of the plan's best.
  std::optional<ExecuteSelection> selection;
  std::uint64_t selection_seed = 0;
  int trial_jobs = 1;               ///< execute: trial worker threads, >= 1 (outcomes never depend on it)
  /// Set from another thread to stop the run: checked before each stage and
  /// before each lift trial (Loop::run throws Cancelled there). Unset or
  /// absent, it changes nothing.
  std::shared_ptr<const CancelToken> cancel;
};

/// Stage outputs given instead of computed (`--from`, `--cloud`, `--grasps`).
/// A stage runs only when its output is neither given nor unneeded: a given
/// model skips render and stereo; given grasps skip everything before execute.
struct LoopGiven {
  std::optional<SettledScene> settled;
  std::optional<StereoFrame> frame;   ///< the images (ground truth may be empty; right may be empty if stereo is not run)
  std::optional<PointCloud> cloud;    ///< a world-frame point cloud: stereo is not run
  /// A world-frame point cloud read in place, not copied (instead of
  /// `cloud`): its owner keeps it alive and unchanged for the run. Stereo is
  /// not run; LoopResult::cloud stays empty and observers are not told of it.
  std::optional<PointCloudView> borrowed_cloud;
  std::optional<SurfaceModel> model;
  std::optional<std::vector<TrialRequest>> grasps;  ///< execute these: plan is not run
};

/// The sensing figures against the render's ground truth (evaluate/sensing_report.hpp).
struct SensingEvaluation {
  nlohmann::json depth_error;   ///< depth_error_report
  nlohmann::json segmentation;  ///< segmentation_report
};

/// Wall time of each stage that ran or was given (ms; -1: not reached).
struct StageTimes {
  double ms[6] = {-1, -1, -1, -1, -1, -1};
  double evaluate = -1;  ///< the sensing figures against ground truth (not a stage of the loop proper)
  double& operator[](Stage s) { return ms[static_cast<int>(s)]; }
  double operator[](Stage s) const { return ms[static_cast<int>(s)]; }
};

/// Every stage's output, given or computed (absent: not reached).
struct LoopResult {
  std::optional<SettledScene> settled;
  std::optional<StereoFrame> frame;
  cv::Mat disparity;                   ///< CV_32F px, empty unless stereo ran
  std::optional<PointCloud> cloud;
  std::optional<SurfaceModel> model;
  std::optional<SensingEvaluation> sensing;
  std::optional<PlanResult> plan;
  std::vector<TrialResult> trials;     ///< in request order (the best alone unless selection or given grasps)
  StageTimes timing_ms;
};

/// Told of every stage as it ends, with everything produced so far; for
/// progress and for writing a stage's files as soon as it is done.
class LoopObserver {
 public:
  virtual ~LoopObserver() = default;
  /// `computed`: the stage ran (false: its output was given).
  virtual void stage_done(Stage stage, bool computed, const LoopResult& result) = 0;
};

/// The settle stage's error when the settle lost objects (SettledScene::lost):
/// an InputError on the scene file, key "objects", naming each lost object
/// (name, index, where its centre of mass ended). A scene whose settle loses
/// an object is a scene problem, never a grasp outcome: the loop runs no
/// stage after it.
class LostObjectsError : public InputError {
 public:
  LostObjectsError(const Scene& scene, std::vector<LostObject> lost);
  /// The lost objects, in object order.
  const std::vector<LostObject>& lost() const { return lost_; }

 private:
  std::vector<LostObject> lost_;
};

/// The limit on grasp candidates of a model: Limits::max_candidates. Throws
/// InputError(scene_file, 0, "model", ...) with the count and what to coarsen.
void check_candidate_limit(const SurfaceModel& model, std::size_t grippers, const std::filesystem::path& scene_file);

/// The loop, with the resources it reuses across runs (an OSMesa context,
/// grown to the largest image asked for). One per thread.
class Loop {
 public:
  Loop();
  /// With its OSMesa context for images up to width x height made now (a
  /// static Loop must be made so, after OSMesa's own statics: destroyed
  /// after their exit-time teardown, its context would crash).
  Loop(int width, int height);
  ~Loop();
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;

  /// Runs the stages of `request` on `inputs`, taking `given` outputs as
  /// they are. Deterministic in the inputs (timing aside). Throws
  /// LostObjectsError when the settle it runs loses an object, InputError
  /// when the model exceeds the candidate limit or a given grasp names a
  /// gripper that `inputs` does not hold, Cancelled at the first check of
  /// request.cancel after it is set; other failures of a stage propagate.
  LoopResult run(const LoopInputs& inputs, const LoopRequest& request, LoopGiven given = {},
                 LoopObserver* observer = nullptr);

 private:
  Renderer& renderer(int width, int height);
  std::unique_ptr<Renderer> renderer_;
  int width_ = 0, height_ = 0;
};

/// Runs trial i = run_lift_trial(scene, settled, *grippers[i], grasps[i],
/// protocol) for every i on `jobs` threads (each trial its own world) and
/// returns the outcomes in input order; they do not depend on `jobs` (except
/// wall_ms). Rethrows the exception of the lowest-index trial that threw,
/// after every trial has returned. With `cancel` set, a trial not yet begun
/// is not run but throws Cancelled. Throws std::invalid_argument if jobs < 1
/// or the sizes differ.
std::vector<LiftOutcome> run_trials(const Scene& scene, const SettledScene& settled,
                                    const std::vector<const GripperSpec*>& grippers, const std::vector<Grasp>& grasps,
                                    const LiftProtocol& protocol, int jobs,
                                    const std::vector<TrialPerturbation>& perturbations = {},
                                    const CancelToken* cancel = nullptr);

/// A grasp's nominal trial and its robust verdict.
struct Judgement {
  LiftOutcome nominal;                 ///< the grasp exactly as planned
  std::optional<LiftVerdict> verdict;  ///< absent when protocol.verdict.max_trials is 0
};

/// The seed of a grasp's perturbation ensemble: from the scene's seed, the
/// verdict seed and the grasp's key (its gripper and candidate id, or its
/// position among given grasps), so it does not depend on which other grasps run.
std::uint64_t verdict_seed(const Scene& scene, const VerdictParams& params, const TrialRequest& request,
                           std::size_t position);

/// Judges every grasp: its nominal trial, and perturbed trial j of grasp i
/// with sample_perturbation(protocol.verdict, seeds[i], j, objects) until
/// verdict_settled. Trials run in rounds (every grasp's nominal and first
/// min_trials, then next_batch more for each unsettled grasp), each round on
/// `jobs` threads; outcomes do not depend on jobs (wall times aside).
/// Rethrows as run_trials does (given `cancel` for every round).
std::vector<Judgement> judge_grasps(const Scene& scene, const SettledScene& settled,
                                    const std::vector<const GripperSpec*>& grippers, const std::vector<Grasp>& grasps,
                                    const std::vector<std::uint64_t>& seeds, const LiftProtocol& protocol, int jobs,
                                    const CancelToken* cancel = nullptr);

}  // namespace graspcell
