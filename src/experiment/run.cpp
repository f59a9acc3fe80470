// `graspcell experiment`: a fixed pool of scene workers, each scene's rows
// appended to results.jsonl as one fsynced write (docs/experiments.md).
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "evaluate/sensing_report.hpp"
#include "experiment/experiment.hpp"
#include "experiment/progress.hpp"
#include "core/clock.hpp"
#include "core/worker_pool.hpp"
#include "io/io.hpp"
#include "parsing/load.hpp"
#include "rank/success_model.hpp"
#include "records/json.hpp"
#include "records/results.hpp"
#include "scenegen/generate.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Everything every scene reads, loaded once.
struct RunInputs {
  ExperimentSpec spec;
  CriteriaWeights weights;
  PlanParams plan_params;
  LiftProtocol protocol;
  SettleParams settle;
  std::vector<GripperSpec> grippers;  ///< the experiment's grippers (empty: each scene's own)
  std::optional<SuccessModel> ranker;
  bool timing = true;
};

/// A finished scene: its rows as one block of lines, the scene row last.
struct SceneBlock {
  std::string text;
  int trials = 0;
  int lifted = 0;
  bool failed = false;
};

/// A scene row's `sensing` (docs/outputs.md): the stereo depth and the
/// segmentation against the render's ground truth, the figures of
/// `graspcell sense`'s depth_error.json and segmentation.json.
json sensing_against_truth(const SensingEvaluation& sensing) {
  const json& depth = sensing.depth_error;
  const json& segmentation = sensing.segmentation;
  auto region = [&](const char* name) {
    const json& r = depth[name];
    return json{{"valid_fraction", r["valid_fraction"]},
                {"median_abs_mm", r["median_abs_mm"]},
                {"percentiles_abs_mm", r["percentiles_abs_mm"]}};
  };
  return {{"objects", region("objects")},
          {"platform", region("platform")},
          {"mean_iou", segmentation["mean_iou"]},
          {"mean_model_iou", segmentation["mean_model_iou"]},
          {"ground_truth_objects", segmentation["ground_truth_objects"]},
          {"model_objects", segmentation["model_objects"]},
          {"merged_model_objects", segmentation["merged_model_objects"]}};
}

/// Fills a scene row as the loop's stages end: each stage's time, the
/// settle's at_rest, the model's object count and sensing figures. A stage
/// that throws leaves the fields of the stages before it.
class SceneRowObserver : public LoopObserver {
 public:
  SceneRowObserver(SceneRecord& summary, std::map<std::string, double>& timing) : summary_(summary), timing_(timing) {}
  void stage_done(Stage stage, bool, const LoopResult& result) override {
    timing_[stage_name(stage)] = result.timing_ms[stage];
    if (stage == Stage::Settle) summary_.at_rest = result.settled->at_rest;
    if (stage == Stage::Model) {
      summary_.model_objects = result.model->objects.size();
      if (result.sensing) summary_.sensing = sensing_against_truth(*result.sensing);
    }
  }

 private:
  SceneRecord& summary_;
  std::map<std::string, double>& timing_;
};

/// Writes a generated scene's file (job.file) of draw `draw` and records
/// its origin in the scene row.
void write_generated_scene(const ExperimentSpec& spec, const SceneJob& job, int draw, SceneRecord& summary) {
  write_text(job.file, generated_scene_yaml(spec, job, draw));
  summary.generation_index = job.generation_index;
  if (!job.mesh_dir.empty()) summary.mesh_dir = job.mesh_dir.string();
}

/// The loop's inputs for one scene: the experiment's parameters, its grippers
/// (or the scene's own), every candidate fully evaluated on one thread.
LoopInputs scene_inputs(const SceneJob& job, const RunInputs& in) {
  LoopInputs inputs;
  inputs.scene = load_scene(job.file);
  inputs.grippers = in.grippers.empty() ? load_grippers(gripper_files(inputs.scene, {})) : in.grippers;
  inputs.weights = in.weights;
  inputs.plan_params = in.plan_params;
  inputs.plan_params.exhaustive = true;  // every candidate gets all its criteria
  inputs.plan_params.threads = 1;        // scenes are the unit of parallelism (--jobs)
  inputs.protocol = in.protocol;
  inputs.settle = in.settle;
  inputs.ranker = in.ranker;
  return inputs;
}

/// The scene row's description of the loaded scene.
void describe_scene(const Scene& scene, const std::vector<GripperSpec>& grippers, SceneRecord& summary) {
  summary.seed = scene.seed;
  summary.objects = scene.objects.size();
  std::vector<std::string> kinds;
  int bagged = 0;
  for (const ObjectSpec& o : scene.objects) {
    kinds.push_back(o.shape.generator);
    bagged += o.bag ? 1 : 0;
  }
  summary.object_kinds = kinds;
  summary.bagged_objects = bagged;
  std::vector<std::string> gripper_names;
  for (const GripperSpec& g : grippers) gripper_names.push_back(g.name);
  summary.grippers = gripper_names;
}

/// A scene's loop inputs and what the loop made of them.
struct SceneRun {
  LoopInputs inputs;
  LoopResult result;
};

/// Loads a scene and runs it through the loop. A generated scene is drawn
/// again from its next draw seed (scene_draw_seed) when its objects do not fit
/// apart or its settle loses one, up to ExperimentLimits::max_scene_draws
/// draws (then the last draw's error is thrown); the scene row gets the
/// draws taken. `timing` gets "load" summed over the draws.
SceneRun run_drawn_scene(const SceneJob& job, const RunInputs& in, Loop& loop, const LoopRequest& request,
                         LoopObserver& observer, SceneRecord& summary, std::map<std::string, double>& timing) {
  for (int draw = 0;; ++draw) {
    const auto t = std::chrono::steady_clock::now();
    try {
      if (job.generated) {
        summary.draws = draw + 1;
        write_generated_scene(in.spec, job, draw, summary);
      }
      SceneRun run{scene_inputs(job, in), {}};
      timing["load"] += ms_since(t);  // generation, scene file, meshes, grippers
      describe_scene(run.inputs.scene, run.inputs.grippers, summary);
      run.result = loop.run(run.inputs, request, {}, &observer);
      return run;
    } catch (const InputError& e) {
      if (!job.generated || !is_redrawn(e)) throw;
      if (draw + 1 == ExperimentLimits::max_scene_draws)
        throw std::runtime_error("no draw of " + std::to_string(draw + 1) + " gave a scene; the last: " + e.what());
    }
  }
}

/// Candidate id -> 1-based rank among the accepted candidates (score
/// descending, ties to the lower id).
std::map<int, int> accepted_ranks(const PlanResult& result) {
  std::vector<int> accepted;
  for (const Candidate& c : result.candidates)
    if (!c.eliminated) accepted.push_back(c.id);
  std::sort(accepted.begin(), accepted.end(), [&](int a, int b) {
    const double sa = result.candidates[static_cast<std::size_t>(a)].score;
    const double sb = result.candidates[static_cast<std::size_t>(b)].score;
    return sa > sb || (sa == sb && a < b);
  });
  std::map<int, int> rank;
  for (std::size_t i = 0; i < accepted.size(); ++i) rank[accepted[i]] = static_cast<int>(i) + 1;
  return rank;
}

/// The results.jsonl row of one executed candidate: the candidate, the
/// ground-truth object nearest its grasp centre, and the lift.
TrialRecord trial_record(const SceneJob& job, const std::string& scene_file, const LoopInputs& inputs,
                         const SettledScene& settled, const PlanResult& result, const std::map<int, int>& rank,
                         const TrialResult& trial, bool timing) {
  const Scene& scene = inputs.scene;
  const int id = *trial.request.candidate;
  const Candidate& c = result.candidates[static_cast<std::size_t>(id)];
  const GripperSpec& gripper = inputs.grippers[static_cast<std::size_t>(c.gripper)];
  const int nearest = nearest_origin(settled.X_WO, c.grasp.X_WG.translation());
  const ObjectSpec* gt = nearest >= 0 ? &scene.objects[static_cast<std::size_t>(nearest)] : nullptr;
  TrialRecord row;
  row.key = job.id + "/" + gripper.name + "/" + std::to_string(id);
  row.scene = job.id;
  row.seed = scene.seed;
  row.scene_file = scene_file;
  row.pile = job.pile;
  row.objects = scene.objects.size();
  row.object = c.object;
  if (gt) {
    row.gt_object = gt->name;
    row.object_kind = gt->shape.generator;
    row.bagged = gt->bag.has_value();
  }
  row.gripper = gripper.name;
  row.candidate = id;
  row.candidate_kind = kind_name(c.kind);
  row.selection = trial.request.selection;
  row.eliminated = c.eliminated;
  row.criteria_raw = criteria_record(c.values, c.bound);
  row.criteria = c.scores;
  row.score = c.score;
  if (const auto r = rank.find(id); r != rank.end()) row.rank = r->second;
  row.opening = c.grasp.opening;
  row.lift = lift_record(trial.outcome, timing);
  if (trial.verdict) row.verdict = verdict_record(*trial.verdict, timing);
  return row;
}

SceneBlock run_scene(const SceneJob& job, const RunInputs& in, Loop& loop) {
  const auto scene_start = std::chrono::steady_clock::now();
  // Generated scenes are named relative to the output directory, so that rows
  // do not depend on where a run (or a shard) wrote them.
  const std::string scene_file = job.generated ? "scenes/" + job.file.filename().string() : job.file.string();
  SceneRecord summary;
  summary.key = job.id + "/scene";
  summary.scene = job.id;
  summary.index = job.index;
  summary.generated = job.generated;
  summary.scene_file = scene_file;
  summary.pile = job.pile;
  summary.seed = job.seed;
  std::map<std::string, double> timing;
  SceneBlock block;
  std::string rows;
  try {
    LoopRequest request;
    // Ground truth only with sensing_truth: an experiment scores lifts.
    request.ground_truth = request.label_by_colour = request.evaluate_sensing = in.spec.sensing_truth;
    request.selection = in.spec.execute;
    request.selection_seed = derive_seed(in.spec.seed, fnv1a64(job.id));
    SceneRowObserver observer(summary, timing);
    const SceneRun run = run_drawn_scene(job, in, loop, request, observer, summary, timing);
    const LoopInputs& inputs = run.inputs;
    const LoopResult& loop_result = run.result;
    const PlanResult& result = *loop_result.plan;

    const std::map<int, int> rank = accepted_ranks(result);
    summary.plan = ScenePlanRecord{result.candidates.size(), rank.size(), result.best};
    std::optional<bool> best_lifted;
    for (const TrialResult& trial : loop_result.trials) {
      const TrialRecord row = trial_record(job, scene_file, inputs, *loop_result.settled, result, rank, trial, in.timing);
      rows += to_json(row).dump() + "\n";
      ++block.trials;
      block.lifted += trial.outcome.success ? 1 : 0;
      if (result.best && row.candidate == *result.best) best_lifted = trial.outcome.success;
    }
    summary.execution = SceneExecutionRecord{block.trials, block.lifted, best_lifted};
  } catch (const std::exception& e) {
    // A failed scene is a result: its rows so far are dropped, the error kept.
    rows.clear();
    block.trials = block.lifted = 0;
    block.failed = true;
    summary.error = e.what();
  }
  timing["total"] = ms_since(scene_start);
  if (in.timing) summary.timing_ms = timing;
  block.text = rows + to_json(summary).dump() + "\n";
  return block;
}

/// results.jsonl opened for appending; each scene's block is one write + fsync.
class ResultsLog {
 public:
  explicit ResultsLog(const fs::path& file) : file_(file) {
    fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open " + file.string() + ": " + std::strerror(errno));
  }
  ~ResultsLog() {
    if (fd_ >= 0) ::close(fd_);
  }
  ResultsLog(const ResultsLog&) = delete;
  ResultsLog& operator=(const ResultsLog&) = delete;

  void append(const std::string& text) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw std::runtime_error("cannot write " + file_.string() + ": " + std::strerror(errno));
      done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd_) != 0) throw std::runtime_error("cannot sync " + file_.string() + ": " + std::strerror(errno));
  }

 private:
  fs::path file_;
  int fd_ = -1;
  std::mutex mutex_;
};

std::string shell_quote(const std::string& s) {
  if (s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789/._-=") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Means over scene rows of their `sensing` figures (each over the rows
/// where it is a number: a scene without object pixels has null ones).
struct SensingMeans {
  struct Mean {
    double sum = 0.0;
    int n = 0;
    void add(const json& v) {
      if (!v.is_number()) return;
      sum += v.get<double>();
      ++n;
    }
    double mean() const { return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN(); }
  };
  int scenes = 0;
  Mean median_abs_mm, valid_fraction, mean_iou, mean_model_iou;
  void add(const json& s) {
    ++scenes;
    median_abs_mm.add(s["objects"]["median_abs_mm"]);
    valid_fraction.add(s["objects"]["valid_fraction"]);
    mean_iou.add(s["mean_iou"]);
    mean_model_iou.add(s["mean_model_iou"]);
  }
};

/// Validates the request and loads everything every scene reads.
RunInputs load_run_inputs(const ExperimentRequest& request) {
  if (request.jobs < 1) throw InputError("", 0, "--jobs", "must be >= 1");
  if (request.shard_count < 1 || request.shard_index < 0 || request.shard_index >= request.shard_count)
    throw InputError("", 0, "--shard",
                     "need 0 <= i < N in i/N, got " + std::to_string(request.shard_index) + "/" +
                         std::to_string(request.shard_count));
  RunInputs in;
  in.spec = load_experiment(request.experiment, {request.mesh_dir, request.protocol, request.weights, request.ranker});
  if (in.spec.ranker) in.ranker = SuccessModel::load(*in.spec.ranker);
  in.weights = load_weights(in.spec.weights);
  in.plan_params = load_plan_params(in.spec.weights);
  in.protocol = load_protocol(in.spec.protocol);
  in.settle = load_settle(in.spec.protocol);
  in.grippers = load_grippers(in.spec.grippers);
  in.timing = request.timing;
  return in;
}

/// The output directory's files and this shard's scenes.
struct RunLayout {
  fs::path results, meta_file;
  std::vector<SceneJob> mine;  ///< this shard's scenes
  json shard, meta;            ///< experiment.json's shard and whole content
};

RunLayout run_layout(const ExperimentRequest& request, const RunInputs& in) {
  RunLayout l;
  const std::vector<SceneJob> all = experiment_scenes(in.spec, request.out);
  for (const SceneJob& j : all)
    if (j.index % request.shard_count == request.shard_index) l.mine.push_back(j);
  l.results = request.out / "results.jsonl";
  l.meta_file = request.out / "experiment.json";
  l.shard = request.shard_count > 1 ? json({request.shard_index, request.shard_count}) : json(nullptr);
  l.meta = {{"spec", spec_to_json(in.spec)}, {"shard", l.shard}, {"scenes_total", all.size()},
            {"scenes_in_shard", l.mine.size()}};
  return l;
}

/// With --resume, the finished scenes' rows of the run in the directory
/// (`rewrite`: unfinished rows were dropped, so the file must be rewritten).
/// Throws InputError if the directory holds results without --resume, or of
/// another experiment or shard.
std::vector<StoredRow> resumable_rows(const ExperimentRequest& request, const RunLayout& l, std::ostream& log,
                                      bool& rewrite) {
  std::error_code ec;
  rewrite = false;
  if (!fs::exists(l.results, ec) || fs::file_size(l.results, ec) == 0) return {};
  if (!request.resume)
    throw InputError(l.results, 0, "--out", "already holds results: add --resume to finish that run, or use another --out");
  if (!fs::is_regular_file(l.meta_file, ec))
    throw InputError(l.meta_file, 0, "--resume", "missing: this directory was not written by graspcell experiment");
  const json old = read_json(l.meta_file);
  if (old.value("spec", json()) != l.meta["spec"])
    throw InputError(l.meta_file, 0, "--resume",
                     "the experiment differs from the one this directory was started with (" +
                         old.value("spec", json()).value("file", std::string("?")) + ")");
  if (old.value("shard", json()) != l.shard)
    throw InputError(l.meta_file, 0, "--shard", "differs from the run being resumed (" + old["shard"].dump() + ")");
  bool truncated = false;
  int dropped = 0;
  std::vector<StoredRow> kept = complete_scenes(read_result_rows(l.results, log, &truncated), &dropped);
  rewrite = truncated || dropped > 0;
  if (rewrite)
    log << "resume: " << dropped + (truncated ? 1 : 0) << " rows of unfinished scenes dropped; those scenes rerun\n";
  return kept;
}

/// Writes the directory's experiment.json (and the kept rows, if they must
/// be rewritten) and returns the scenes still to run.
std::vector<SceneJob> prepare_output(const ExperimentRequest& request, const RunLayout& l,
                                     const std::vector<StoredRow>& kept, bool rewrite, std::set<std::string>& done,
                                     std::ostream& log) {
  fs::create_directories(request.out);
  if (std::any_of(l.mine.begin(), l.mine.end(), [](const SceneJob& j) { return j.generated; }))
    fs::create_directories(request.out / "scenes");
  write_json(l.meta_file, l.meta);
  for (const StoredRow& r : kept)
    if (r.row["type"] == "scene") done.insert(r.row["scene"].get<std::string>());
  if (rewrite) {
    std::string text;
    for (const StoredRow& r : kept) text += r.row.dump() + "\n";
    write_text(l.results, text);
  }
  std::vector<SceneJob> pending;
  for (const SceneJob& j : l.mine)
    if (!done.count(j.id)) pending.push_back(j);
  if (!done.empty()) log << "resume: " << done.size() << " of " << l.mine.size() << " scenes already done\n";
  return pending;
}

/// How the scene workers ended.
struct WorkDone {
  std::size_t appended = 0;  ///< scenes whose rows are on disk
  int failed = 0;            ///< of those, scenes that failed (their scene row holds the error)
};

/// Runs `pending` on request.jobs workers (one Loop each), each finished
/// scene appended to results.jsonl at once; stops taking scenes once the stop
/// token is set. Rethrows a write error after every worker has stopped.
WorkDone run_scenes(const ExperimentRequest& request, const RunInputs& in, const std::vector<SceneJob>& pending,
                    const fs::path& results, Progress& progress) {
  ResultsLog log_file(results);
  const auto stop_requested = [&] { return request.stop_signal && request.stop_signal->load() != 0; };
  std::atomic<bool> write_failed{false};
  std::atomic<int> failed{0};
  std::atomic<std::size_t> appended{0};
  std::exception_ptr write_error;
  const std::size_t workers =
      std::min<std::size_t>(static_cast<std::size_t>(request.jobs), std::max<std::size_t>(pending.size(), 1));
  std::vector<Loop> loops(workers);  // one OSMesa context per worker thread
  WorkerPool pool(workers);
  pool.run_on_workers(pending.size(), [&](std::size_t i, std::size_t worker) {
    if (stop_requested() || write_failed.load()) return;
    const SceneBlock block = run_scene(pending[i], in, loops[worker]);
    try {
      log_file.append(block.text);
    } catch (...) {
      if (!write_failed.exchange(true)) write_error = std::current_exception();
      return;
    }
    ++appended;
    if (block.failed) ++failed;
    progress.scene_done(block.trials, block.lifted, block.failed);
  });
  progress.finish();
  if (write_error) std::rethrow_exception(write_error);
  return {appended.load(), failed.load()};
}

/// What an interrupted run prints: how far it got and the command that finishes it.
void report_interrupted(const ExperimentRequest& request, const RunLayout& l, int done, std::ostream& log) {
  const int stop = request.stop_signal ? request.stop_signal->load() : 0;
  std::string command = "graspcell experiment " + shell_quote(request.experiment.string()) + " --out " +
                        shell_quote(request.out.string()) + " --resume";
  if (request.shard_count > 1)
    command += " --shard " + std::to_string(request.shard_index) + "/" + std::to_string(request.shard_count);
  if (!request.timing) command += " --no-timing";
  log << "interrupted (" << (stop == SIGTERM ? "SIGTERM" : "SIGINT") << "): " << done << " of " << l.mine.size()
      << " scenes done, their rows kept in " << l.results.string() << "\nfinish with: " << command << "\n";
}

/// Rewrites a complete run's results.jsonl sorted (atomically) and returns
/// its result line: scenes, trials, lifted, time, and the sensing means.
std::string finish_results(const ExperimentRequest& request, const RunInputs& in, const RunLayout& l,
                           double seconds, std::ostream& log) {
  std::vector<json> rows;
  for (StoredRow& r : read_result_rows(l.results, log)) rows.push_back(std::move(r.row));
  sort_rows(rows);
  std::string text;
  int trials = 0, lifted = 0;
  SensingMeans sensing;
  for (const json& r : rows) {
    text += r.dump() + "\n";
    if (r["type"] == "trial") {
      ++trials;
      lifted += r["lift"].value("success", false) ? 1 : 0;
    } else if (r.contains("sensing")) {
      sensing.add(r["sensing"]);
    }
  }
  write_text(l.results, text);
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(1);
  line << "experiment " << in.spec.name << ": " << l.mine.size() << " scenes";
  if (request.shard_count > 1) line << " (shard " << request.shard_index << "/" << request.shard_count << ")";
  line << ", " << trials << " trials, " << lifted << " lifted";
  if (trials > 0) line << " (" << 100.0 * lifted / trials << " %)";
  line << "; " << seconds << " s with " << request.jobs << " jobs -> " << l.results.string() << "\n";
  if (sensing.scenes > 0) {
    line.precision(3);
    line << "sensing over " << sensing.scenes << " scenes (means of the scenes' figures): object depth error "
         << sensing.median_abs_mm.mean() << " mm (median), valid " << 100.0 * sensing.valid_fraction.mean()
         << " %, mean IoU " << sensing.mean_iou.mean() << ", model IoU " << sensing.mean_model_iou.mean() << "\n";
  }
  return line.str();
}

}  // namespace

std::string generated_scene_yaml(const ExperimentSpec& spec, const SceneJob& job, int draw) {
  const GeneratedScenes& generated = *spec.generated;
  GenerateOptions options;
  options.seed = scene_draw_seed(job.seed, draw);
  options.objects = job.objects;
  options.pile = job.pile;
  options.bagged_fraction = generated.bagged_fraction;
  options.kinds = generated.kinds;
  options.mesh_dir = job.mesh_dir;
  options.mesh_names = generated.mesh_names;
  options.mesh_fraction = generated.mesh_fraction;
  options.projector = generated.projector;
  options.focal_length = generated.focal_length;
  options.baseline = generated.baseline;
  options.scale_min = generated.scale_min;
  options.scale_max = generated.scale_max;
  options.thin_fraction = generated.thin_fraction;
  options.grippers = spec.grippers;
  return generate_scene_yaml(options);
}

bool is_redrawn(const InputError& error) {
  return dynamic_cast<const LayoutDoesNotFit*>(&error) || dynamic_cast<const LostObjectsError*>(&error);
}

int run_experiment(const ExperimentRequest& request, std::ostream& out, std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  // Validate everything before anything is written.
  const RunInputs in = load_run_inputs(request);
  const RunLayout layout = run_layout(request, in);
  bool rewrite = false;
  const std::vector<StoredRow> kept = resumable_rows(request, layout, log, rewrite);

  // From here on the output directory is written.
  std::set<std::string> done;
  const std::vector<SceneJob> pending = prepare_output(request, layout, kept, rewrite, done, log);
  const bool tty = request.progress_tty ? *request.progress_tty != 0 : ::isatty(STDERR_FILENO) != 0;
  Progress progress(log, tty, static_cast<int>(layout.mine.size()), static_cast<int>(done.size()));
  const WorkDone work = run_scenes(request, in, pending, layout.results, progress);
  if (work.appended != pending.size()) {
    report_interrupted(request, layout, progress.done(), log);
    return 130;
  }
  out << finish_results(request, in, layout, ms_since(start) / 1000.0, log);
  if (work.failed > 0) {
    log << "graspcell: " << work.failed << " scenes failed; their scene rows hold the error\n";
    return 1;
  }
  return 0;
}

}  // namespace graspcell
