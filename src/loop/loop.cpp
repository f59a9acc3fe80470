#include "loop/loop.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/clock.hpp"
#include "core/data_dir.hpp"
#include "core/seeds.hpp"
#include "core/worker_pool.hpp"
#include "evaluate/sensing_report.hpp"
#include "parsing/load.hpp"
#include "stereo/stereo.hpp"

namespace graspcell {
namespace fs = std::filesystem;

const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::Settle: return "settle";
    case Stage::Render: return "render";
    case Stage::Stereo: return "stereo";
    case Stage::Model: return "model";
    case Stage::Plan: return "plan";
    case Stage::Execute: return "execute";
  }
  return "?";
}

std::vector<fs::path> gripper_files(const Scene& scene, const std::vector<fs::path>& overrides) {
  if (!overrides.empty()) return overrides;
  if (!scene.grippers.empty()) return scene.grippers;
  return {data_dir() / "grippers/two_one_flat.yaml"};
}

std::vector<GripperSpec> load_grippers(const std::vector<fs::path>& files) {
  std::vector<GripperSpec> grippers;
  for (const fs::path& file : files) {
    grippers.push_back(load_gripper(file));
    for (std::size_t i = 0; i + 1 < grippers.size(); ++i)
      if (grippers[i].name == grippers.back().name)
        throw InputError(file, 0, "name", "gripper name '" + grippers.back().name + "' is used twice");
  }
  return grippers;
}

const GripperSpec& gripper_named(const std::vector<GripperSpec>& grippers, const std::string& name,
                                 const fs::path& file) {
  const auto g = std::find_if(grippers.begin(), grippers.end(), [&](const GripperSpec& s) { return s.name == name; });
  if (g == grippers.end())
    throw InputError(file, 0, "gripper", "the grasp uses gripper '" + name + "', which this run does not load");
  return *g;
}

LoopInputs load_loop_inputs(const fs::path& scene_file, const std::vector<fs::path>& gripper_overrides,
                            const fs::path& weights_file, const fs::path& protocol_file) {
  LoopInputs in;
  in.scene = load_scene(scene_file);
  in.grippers = load_grippers(gripper_files(in.scene, gripper_overrides));
  in.weights = load_weights(weights_file);
  in.plan_params = load_plan_params(weights_file);
  in.protocol = load_protocol(protocol_file);
  in.settle = load_settle(protocol_file);
  return in;
}

namespace {

std::string lost_objects_message(const Scene& scene, const std::vector<LostObject>& lost) {
  std::string text = "settling lost ";
  for (std::size_t k = 0; k < lost.size(); ++k) {
    const LostObject& l = lost[k];
    char where[128];
    std::snprintf(where, sizeof where, "(%.3f, %.3f, %.3f)", l.p_WC.x(), l.p_WC.y(), l.p_WC.z());  // mm
    text += (k == 0 ? "object '" : "; object '") + scene.objects[static_cast<std::size_t>(l.object)].name +
            "' (index " + std::to_string(l.object) + "): its centre of mass ended at " + where + " m, off the " +
            detail::fmt(scene.platform.size.x()) + " x " + detail::fmt(scene.platform.size.y()) + " m platform";
  }
  return text + " (every object must come to rest on the platform: move it, or lower it onto the platform)";
}

}  // namespace

LostObjectsError::LostObjectsError(const Scene& scene, std::vector<LostObject> lost)
    : InputError(scene.source, 0, "objects", lost_objects_message(scene, lost)), lost_(std::move(lost)) {}

void check_candidate_limit(const SurfaceModel& model, std::size_t grippers, const fs::path& scene_file) {
  long candidates = 0;
  for (const ModelObject& o : model.objects)
    for (const Extrusion& e : o.extrusions) candidates += 2 * static_cast<long>(e.polygon.size() * grippers);
  if (candidates > Limits::max_candidates)
    throw InputError(scene_file, 0, "model",
                     "the surface model gives " + std::to_string(candidates) + " grasp candidates, over the limit of " +
                         std::to_string(Limits::max_candidates) +
                         " (coarser model settings: layer_height, polygon_tolerance; or fewer grippers)");
}

std::vector<LiftOutcome> run_trials(const Scene& scene, const SettledScene& settled,
                                    const std::vector<const GripperSpec*>& grippers, const std::vector<Grasp>& grasps,
                                    const LiftProtocol& protocol, int jobs,
                                    const std::vector<TrialPerturbation>& perturbations, const CancelToken* cancel) {
  if (jobs < 1) throw std::invalid_argument("run_trials: jobs must be >= 1, got " + std::to_string(jobs));
  if (grippers.size() != grasps.size() || (!perturbations.empty() && perturbations.size() != grasps.size())) {
    throw std::invalid_argument("run_trials: one gripper (and perturbation, if any) per grasp expected");
  }
  const std::size_t n = grasps.size();
  std::vector<LiftOutcome> outcomes(n);
  std::vector<std::exception_ptr> errors(n);
  // Each call writes only its own slot; errors are kept per index so that the
  // lowest-index one is rethrown whatever the schedule.
  WorkerPool pool(std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(n, 1)));
  pool.run(n, [&](std::size_t i) {
    try {
      check_cancelled(cancel, "before a lift trial");
      outcomes[i] = run_lift_trial(scene, settled, *grippers[i], grasps[i], protocol,
                                   perturbations.empty() ? nullptr : &perturbations[i]);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return outcomes;
}

std::uint64_t verdict_seed(const Scene& scene, const VerdictParams& params, const TrialRequest& request,
                           std::size_t position) {
  const std::string key = request.grasp.gripper + "/" +
                          (request.candidate ? std::to_string(*request.candidate) : "given-" + std::to_string(position));
  return derive_seed(derive_seed(scene.seed, params.seed), fnv1a64(key));
}

std::vector<Judgement> judge_grasps(const Scene& scene, const SettledScene& settled,
                                    const std::vector<const GripperSpec*>& grippers, const std::vector<Grasp>& grasps,
                                    const std::vector<std::uint64_t>& seeds, const LiftProtocol& protocol, int jobs,
                                    const CancelToken* cancel) {
  if (seeds.size() != grasps.size()) throw std::invalid_argument("judge_grasps: one seed per grasp expected");
  const VerdictParams& vp = protocol.verdict;
  const std::size_t n = grasps.size();
  std::vector<Judgement> judged(n);
  std::vector<std::vector<LiftOutcome>> ensembles(n);
  // A round's trials: grasp i's nominal (trial -1) or its perturbed trial j.
  std::vector<std::pair<std::size_t, int>> round;
  for (std::size_t i = 0; i < n; ++i) round.emplace_back(i, -1);
  while (true) {
    for (std::size_t i = 0; i < n && vp.max_trials > 0; ++i) {
      const int have = static_cast<int>(ensembles[i].size());
      const int ok = static_cast<int>(std::count_if(ensembles[i].begin(), ensembles[i].end(),
                                                    [](const LiftOutcome& o) { return o.success; }));
      for (int j = 0; j < next_batch(vp, ok, have); ++j) round.emplace_back(i, have + j);
    }
    if (round.empty()) break;
    std::vector<const GripperSpec*> round_grippers;
    std::vector<Grasp> round_grasps;
    std::vector<TrialPerturbation> round_errors;
    for (const auto& [i, j] : round) {
      round_grippers.push_back(grippers[i]);
      round_grasps.push_back(grasps[i]);
      round_errors.push_back(j < 0 ? TrialPerturbation{}
                                   : sample_perturbation(vp, seeds[i], j, scene.objects.size()));
    }
    const std::vector<LiftOutcome> outcomes =
        run_trials(scene, settled, round_grippers, round_grasps, protocol, jobs, round_errors, cancel);
    for (std::size_t k = 0; k < round.size(); ++k) {
      const auto [i, j] = round[k];
      if (j < 0) {
        judged[i].nominal = outcomes[k];
      } else {
        ensembles[i].push_back(outcomes[k]);
      }
    }
    round.clear();
  }
  if (vp.max_trials > 0)
    for (std::size_t i = 0; i < n; ++i) judged[i].verdict = summarize_verdict(vp, ensembles[i]);
  return judged;
}

namespace {

/// Which stages a run computes, from the request and what is given.
struct StagePlan {
  bool settle = false, render = false, stereo = false, model = false, plan = false, execute = false;
};

StagePlan stages_to_run(const LoopRequest& request, const LoopGiven& given) {
  const auto upto = [&](Stage s) { return static_cast<int>(request.last) >= static_cast<int>(s); };
  StagePlan p;
  p.execute = request.last == Stage::Execute;
  p.plan = upto(Stage::Plan) && !given.grasps;
  p.model = upto(Stage::Model) && !given.model && (p.plan || !upto(Stage::Plan));
  const bool cloud_given = given.cloud || given.borrowed_cloud;
  p.stereo = upto(Stage::Stereo) && !cloud_given && !given.model && (p.model || request.last == Stage::Stereo);
  p.render = !given.frame && (p.stereo || request.last == Stage::Render);
  p.settle = !given.settled && (p.render || p.execute || request.last == Stage::Settle);
  return p;
}

/// The grasps to execute: given ones, an experiment's selection, or the best.
std::vector<TrialRequest> trials_to_run(const LoopRequest& request, const LoopGiven& given, const PlanResult* plan) {
  if (given.grasps) return *given.grasps;
  std::vector<TrialRequest> trials;
  if (!plan) return trials;
  const auto from_plan = [&](int id, std::string why) {
    const Candidate& c = plan->candidates[static_cast<std::size_t>(id)];
    trials.push_back({c.grasp, id, std::move(why)});
  };
  if (request.selection) {
    for (const auto& [id, why] : select_candidates(*plan, *request.selection, request.selection_seed)) from_plan(id, why);
  } else if (plan->best) {
    from_plan(*plan->best, "best");
  }
  return trials;
}

/// One run of the stages: the inputs, the result so far and the observer.
class Run {
 public:
  Run(const LoopInputs& in, const LoopRequest& request, std::optional<PointCloudView> borrowed_cloud,
      LoopObserver* observer)
      : in_(in), request_(request), borrowed_cloud_(borrowed_cloud), observer_(observer) {}

  LoopResult& result() { return result_; }

  /// Ends stage `s`: its time since `start` (unless already taken), then the observer.
  void done(Stage s, bool computed, std::chrono::steady_clock::time_point start) {
    if (result_.timing_ms[s] < 0) result_.timing_ms[s] = ms_since(start);
    if (observer_) observer_->stage_done(s, computed, result_);
  }

  void settle() {
    result_.settled = graspcell::settle(in_.scene, in_.settle);
    if (!result_.settled->lost.empty()) throw LostObjectsError(in_.scene, result_.settled->lost);
  }

  void render(Renderer& renderer) {
    result_.frame = renderer.render(in_.scene, result_.settled->X_WO, request_.ground_truth);
  }

  void stereo() {
    const Scene& scene = in_.scene;
    result_.disparity = compute_scene_disparity(result_.frame->left, result_.frame->right, scene);
    result_.cloud = triangulate(result_.disparity, result_.frame->left, scene.rig);
  }

  void model() {
    const Scene& scene = in_.scene;
    // Without colour_refit the colour step changes only the point labels.
    const bool colour = result_.frame && (request_.label_by_colour || scene.model.colour_refit);
    result_.model = build_model(cloud(), scene.platform, scene.obstacles, scene.model, scene.seed,
                                colour ? result_.frame->left : cv::Mat());
    add_unseen_space();
  }

  /// The model's unseen space (ModelParams::unseen_space), from the rig's
  /// cameras; also for a model given from an earlier run (model.json does
  /// not hold it).
  void add_unseen_space() {
    const Scene& scene = in_.scene;
    if (!scene.model.unseen_space || !result_.model->unseen.empty()) return;
    result_.model->unseen = unseen_space(*result_.model, {scene.rig.X_WL.translation(), scene.rig.X_WR().translation()},
                                         scene.model.cell_size);
  }

  /// With ground truth and stereo run: the sensing figures (timed apart from the model).
  void evaluate() {
    if (!request_.evaluate_sensing || !result_.frame || result_.frame->depth.empty() || result_.disparity.empty())
      return;
    const auto start = std::chrono::steady_clock::now();
    evaluate_sensing();
    result_.timing_ms.evaluate = ms_since(start);
  }

  void plan() {
    check_candidate_limit(*result_.model, in_.grippers.size(), in_.scene.source);
    add_unseen_space();
    PlanParams params = in_.plan_params;
    if (in_.ranker) params.exhaustive = true;  // pruning bounds the weighted sum, not the model
    result_.plan = graspcell::plan(*result_.model, in_.grippers, in_.scene.obstacles, in_.weights, params,
                                   approach_path(in_.protocol), request_.cancel.get());
    if (!in_.ranker) return;
    std::vector<int> scored;
    for (const Candidate& c : result_.plan->candidates)
      if (!c.bound) scored.push_back(c.id);
    complete_wrench_quality(*result_.plan, *result_.model, in_.grippers, in_.weights, params, scored,
                            request_.cancel.get());
    rank_by_model(*result_.plan, *in_.ranker);
  }

  /// The criteria plan() leaves out unless weighed (wrench_quality), for the
  /// planned candidates that `trials` will execute, so their records have them.
  void complete_executed(const std::vector<TrialRequest>& trials) {
    std::vector<int> ids;
    for (const TrialRequest& t : trials)
      if (t.candidate) ids.push_back(*t.candidate);
    complete_wrench_quality(*result_.plan, *result_.model, in_.grippers, in_.weights, in_.plan_params, ids);
  }

  void execute(const std::vector<TrialRequest>& trials) {
    std::vector<const GripperSpec*> grippers;
    std::vector<Grasp> grasps;
    std::vector<std::uint64_t> seeds;
    for (const TrialRequest& t : trials) {
      grippers.push_back(&gripper_named(in_.grippers, t.grasp.gripper, in_.scene.source));
      grasps.push_back(t.grasp);
      seeds.push_back(verdict_seed(in_.scene, in_.protocol.verdict, t, seeds.size()));
    }
    const std::vector<Judgement> judged =
        judge_grasps(in_.scene, *result_.settled, grippers, grasps, seeds, in_.protocol, request_.trial_jobs,
                     request_.cancel.get());
    for (std::size_t i = 0; i < trials.size(); ++i)
      result_.trials.push_back({trials[i], judged[i].nominal, judged[i].verdict});
  }

 private:
  /// The cloud the model is built from: stereo's, given or borrowed.
  PointCloudView cloud() const { return result_.cloud ? PointCloudView(*result_.cloud) : *borrowed_cloud_; }

  void evaluate_sensing() {
    const Scene& scene = in_.scene;
    const StereoFrame& frame = *result_.frame;
    std::vector<std::string> names;
    for (const ObjectSpec& o : scene.objects) names.push_back(o.name);
    SensingEvaluation e;
    e.depth_error = depth_error_report(depth_from_disparity(result_.disparity, scene.rig), frame.depth, frame.mask,
                                       scene.rig.fx * scene.rig.baseline);
    e.segmentation = segmentation_report(*result_.model, cloud(), scene.rig, frame.mask, names);
    result_.sensing = std::move(e);
  }

  const LoopInputs& in_;
  const LoopRequest& request_;
  std::optional<PointCloudView> borrowed_cloud_;
  LoopObserver* observer_;
  LoopResult result_;
};

}  // namespace

Loop::Loop() = default;
Loop::Loop(int width, int height) { renderer(width, height); }
Loop::~Loop() = default;

Renderer& Loop::renderer(int width, int height) {
  if (!renderer_ || width > width_ || height > height_) {
    renderer_.reset();
    width_ = std::max(width, width_);
    height_ = std::max(height, height_);
    renderer_ = std::make_unique<Renderer>(width_, height_);
  }
  return *renderer_;
}

LoopResult Loop::run(const LoopInputs& inputs, const LoopRequest& request, LoopGiven given, LoopObserver* observer) {
  if (request.trial_jobs < 1) throw std::invalid_argument("Loop::run: trial_jobs must be >= 1");
  const StagePlan p = stages_to_run(request, given);
  Run run(inputs, request, given.borrowed_cloud, observer);
  LoopResult& r = run.result();
  auto start = std::chrono::steady_clock::now();
  // The cancellation point before a stage that computes.
  const auto check = [&](Stage s, bool compute) {
    if (compute && request.cancel && request.cancel->cancelled())
      throw Cancelled(std::string("before the ") + stage_name(s) + " stage");
  };
  // Each stage: take the given output or compute it, then report it.
  const auto stage = [&](Stage s, bool compute, bool is_given, auto&& work) {
    check(s, compute);
    start = std::chrono::steady_clock::now();
    if (compute) work();
    if (compute || is_given) run.done(s, compute, start);
  };
  r.settled = std::move(given.settled);
  stage(Stage::Settle, p.settle, r.settled.has_value(), [&] { run.settle(); });
  r.frame = std::move(given.frame);
  stage(Stage::Render, p.render, r.frame.has_value(),
        [&] { run.render(renderer(inputs.scene.rig.width, inputs.scene.rig.height)); });
  r.cloud = std::move(given.cloud);
  stage(Stage::Stereo, p.stereo, r.cloud.has_value(), [&] { run.stereo(); });
  r.model = std::move(given.model);
  check(Stage::Model, p.model);
  start = std::chrono::steady_clock::now();
  if (p.model) {
    run.model();
    r.timing_ms[Stage::Model] = ms_since(start);
    run.evaluate();
  }
  if (p.model || r.model) run.done(Stage::Model, p.model, start);
  // Chosen once the plan is known, so the plan stage can complete their criteria before it reports.
  std::optional<std::vector<TrialRequest>> trials;
  stage(Stage::Plan, p.plan, false, [&] {
    run.plan();
    if (p.execute) {
      trials = trials_to_run(request, given, &*r.plan);
      run.complete_executed(*trials);
    }
  });
  if (p.execute) {
    if (!trials) trials = trials_to_run(request, given, r.plan ? &*r.plan : nullptr);
    stage(Stage::Execute, true, false, [&] { run.execute(*trials); });
  }
  return std::move(r);
}

}  // namespace graspcell
