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
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "experiment/experiment.hpp"
#include "experiment/progress.hpp"
#include "evaluate/sensing_report.hpp"
#include "io/io.hpp"
#include "model/model.hpp"
#include "physics/physics.hpp"
#include "records/json.hpp"
#include "records/results.hpp"
#include "render/render.hpp"
#include "scene/generate.hpp"
#include "scene/load.hpp"
#include "stereo/stereo.hpp"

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
  bool timing = true;
};

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// 64-bit FNV-1a of a scene id: the scene's sampling stream, stable across runs.
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

std::vector<GripperSpec> scene_grippers(const RunInputs& in, const Scene& scene) {
  if (!in.grippers.empty()) return in.grippers;
  std::vector<fs::path> files = scene.grippers;
  if (files.empty()) files.push_back(fs::path(GRASPCELL_DATA_DIR) / "grippers/two_one_flat.yaml");
  std::vector<GripperSpec> grippers;
  for (const fs::path& f : files) grippers.push_back(load_gripper(f));
  return grippers;
}

/// A finished scene: its rows as one block of lines, the scene row last.
struct SceneBlock {
  std::string text;
  int trials = 0;
  int lifted = 0;
  bool failed = false;
};

/// The renderer of one worker thread (an OSMesa context is per thread),
/// recreated only when a scene needs a larger image.
struct RendererSlot {
  std::unique_ptr<Renderer> renderer;
  int width = 0, height = 0;
  Renderer& get(int w, int h) {
    if (!renderer || w > width || h > height) {
      renderer.reset();
      width = std::max(w, width);
      height = std::max(h, height);
      renderer = std::make_unique<Renderer>(width, height);
    }
    return *renderer;
  }
};

/// A scene row's `sensing` (docs/outputs.md): the stereo depth and the
/// segmentation against the render's ground truth, the figures of
/// `graspcell sense`'s depth_error.json and segmentation.json.
json sensing_against_truth(const Scene& scene, const StereoFrame& frame, const cv::Mat& disparity,
                           const PointCloud& cloud, const SurfaceModel& model) {
  const json depth = depth_error_report(depth_from_disparity(disparity, scene.rig), frame.depth, frame.mask,
                                        scene.rig.fx * scene.rig.baseline);
  std::vector<std::string> names;
  for (const ObjectSpec& o : scene.objects) names.push_back(o.name);
  const json segmentation = segmentation_report(model, cloud, scene.rig, frame.mask, names);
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

SceneBlock run_scene(const SceneJob& job, const RunInputs& in, RendererSlot& slot) {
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
    auto t = std::chrono::steady_clock::now();
    if (job.generated) {
      GenerateOptions options;
      options.seed = job.seed;
      options.objects = job.objects;
      options.pile = job.pile;
      options.bagged_fraction = in.spec.generated->bagged_fraction;
      options.kinds = in.spec.generated->kinds;
      options.mesh_dir = job.mesh_dir;
      options.mesh_fraction = in.spec.generated->mesh_fraction;
      options.projector = in.spec.generated->projector;
      options.focal_length = in.spec.generated->focal_length;
      options.baseline = in.spec.generated->baseline;
      options.grippers = in.spec.grippers;
      write_text(job.file, generate_scene_yaml(options));
      summary.generation_index = job.generation_index;
      if (!job.mesh_dir.empty()) summary.mesh_dir = job.mesh_dir.string();
    }
    const Scene scene = load_scene(job.file);
    timing["load"] = ms_since(t);  // generation, scene file, meshes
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
    const std::vector<GripperSpec> grippers = scene_grippers(in, scene);
    std::vector<std::string> gripper_names;
    for (const GripperSpec& g : grippers) gripper_names.push_back(g.name);
    summary.grippers = gripper_names;

    t = std::chrono::steady_clock::now();
    const SettledScene settled = settle(scene, in.settle);
    timing["settle"] = ms_since(t);
    summary.at_rest = settled.at_rest;

    t = std::chrono::steady_clock::now();
    // Ground truth only with sensing_truth: an experiment scores lifts.
    const bool truth = in.spec.sensing_truth;
    const StereoFrame frame = slot.get(scene.rig.width, scene.rig.height).render(scene, settled.X_WO, truth);
    timing["render"] = ms_since(t);

    t = std::chrono::steady_clock::now();
    const cv::Mat disparity = compute_scene_disparity(frame.left, frame.right, scene);
    const PointCloud cloud = triangulate(disparity, frame.left, scene.rig);
    timing["stereo"] = ms_since(t);

    t = std::chrono::steady_clock::now();
    // Without colour_refit the colour step changes only the point labels,
    // which only the segmentation against ground truth uses.
    const SurfaceModel model = build_model(cloud, scene.platform, scene.obstacles, scene.model, scene.seed,
                                           scene.model.colour_refit || truth ? frame.left : cv::Mat());
    timing["model"] = ms_since(t);
    summary.model_objects = model.objects.size();
    if (truth) summary.sensing = sensing_against_truth(scene, frame, disparity, cloud, model);

    // The same limit as the single-scene pipeline (cli/pipeline.cpp).
    long count = 0;
    for (const ModelObject& o : model.objects)
      for (const Extrusion& e : o.extrusions) count += 2 * static_cast<long>(e.polygon.size() * grippers.size());
    if (count > Limits::max_candidates)
      throw InputError(job.file, 0, "model",
                       "the surface model gives " + std::to_string(count) + " grasp candidates, over the limit of " +
                           std::to_string(Limits::max_candidates));

    t = std::chrono::steady_clock::now();
    PlanParams params = in.plan_params;
    params.exhaustive = true;  // every candidate gets all its criteria
    params.threads = 1;        // scenes are the unit of parallelism (--jobs)
    const PlanResult result = plan(model, grippers, scene.obstacles, in.weights, params);
    timing["plan"] = ms_since(t);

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
    summary.plan = ScenePlanRecord{result.candidates.size(), accepted.size(), result.best};

    const auto chosen = select_candidates(result, in.spec.execute, derive_seed(in.spec.seed, fnv1a(job.id)));
    t = std::chrono::steady_clock::now();
    std::optional<bool> best_lifted;
    for (const auto& [id, selection] : chosen) {
      const Candidate& c = result.candidates[static_cast<std::size_t>(id)];
      const GripperSpec& gripper = grippers[static_cast<std::size_t>(c.gripper)];
      const LiftOutcome outcome = run_lift_trial(scene, settled, gripper, c.grasp, in.protocol);
      // The ground-truth object whose settled origin is nearest the grasp centre.
      int nearest = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const double d = (settled.X_WO[i].translation() - c.grasp.X_WG.translation()).norm();
        if (d < best_d) {
          best_d = d;
          nearest = static_cast<int>(i);
        }
      }
      const ObjectSpec* gt = nearest >= 0 ? &scene.objects[static_cast<std::size_t>(nearest)] : nullptr;
      const auto r = rank.find(id);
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
      row.selection = selection;
      row.eliminated = c.eliminated;
      row.criteria_raw = criteria_record(c.values, c.bound);
      row.criteria = c.scores;
      row.score = c.score;
      if (r != rank.end()) row.rank = r->second;
      row.opening = c.grasp.opening;
      row.lift = lift_record(outcome, in.timing);
      rows += to_json(row).dump() + "\n";
      ++block.trials;
      block.lifted += outcome.success ? 1 : 0;
      if (result.best && id == *result.best) best_lifted = outcome.success;
    }
    timing["execute"] = ms_since(t);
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

std::atomic<int> g_stop_signal{0};

extern "C" void on_stop_signal(int sig) {
  g_stop_signal.store(sig);
  // A second signal ends the process at once (finished rows are safe on disk).
  std::signal(sig, SIG_DFL);
}

/// Installs SIGINT/SIGTERM handlers for the run's lifetime.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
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

}  // namespace

int run_experiment(const ExperimentRequest& request, std::ostream& out, std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  // Validate everything before anything is written.
  if (request.jobs < 1) throw InputError("", 0, "--jobs", "must be >= 1");
  if (request.shard_count < 1 || request.shard_index < 0 || request.shard_index >= request.shard_count)
    throw InputError("", 0, "--shard",
                     "need 0 <= i < N in i/N, got " + std::to_string(request.shard_index) + "/" +
                         std::to_string(request.shard_count));
  RunInputs in;
  in.spec = load_experiment(request.experiment, {request.mesh_dir, request.protocol});
  in.weights = load_weights(in.spec.weights);
  in.plan_params = load_plan_params(in.spec.weights);
  in.protocol = load_protocol(in.spec.protocol);
  in.settle = load_settle(in.spec.protocol);
  for (const fs::path& g : in.spec.grippers) in.grippers.push_back(load_gripper(g));
  in.timing = request.timing;

  const std::vector<SceneJob> all = experiment_scenes(in.spec, request.out);
  std::vector<SceneJob> mine;
  for (const SceneJob& j : all)
    if (j.index % request.shard_count == request.shard_index) mine.push_back(j);

  const fs::path results = request.out / "results.jsonl";
  const fs::path meta_file = request.out / "experiment.json";
  const json shard = request.shard_count > 1 ? json({request.shard_index, request.shard_count}) : json(nullptr);
  const json meta = {{"spec", spec_to_json(in.spec)},
                     {"shard", shard},
                     {"scenes_total", all.size()},
                     {"scenes_in_shard", mine.size()}};
  std::error_code ec;
  std::vector<StoredRow> kept;
  bool rewrite = false;
  if (fs::exists(results, ec) && fs::file_size(results, ec) > 0) {
    if (!request.resume)
      throw InputError(results, 0, "--out", "already holds results: add --resume to finish that run, or use another --out");
    if (!fs::is_regular_file(meta_file, ec))
      throw InputError(meta_file, 0, "--resume", "missing: this directory was not written by graspcell experiment");
    const json old = read_json(meta_file);
    if (old.value("spec", json()) != meta["spec"])
      throw InputError(meta_file, 0, "--resume",
                       "the experiment differs from the one this directory was started with (" +
                           old.value("spec", json()).value("file", std::string("?")) + ")");
    if (old.value("shard", json()) != shard)
      throw InputError(meta_file, 0, "--shard", "differs from the run being resumed (" + old["shard"].dump() + ")");
    bool truncated = false;
    int dropped = 0;
    kept = complete_scenes(read_result_rows(results, log, &truncated), &dropped);
    rewrite = truncated || dropped > 0;
    if (rewrite)
      log << "resume: " << dropped + (truncated ? 1 : 0) << " rows of unfinished scenes dropped; those scenes rerun\n";
  }

  // From here on the output directory is written.
  fs::create_directories(request.out);
  if (std::any_of(mine.begin(), mine.end(), [](const SceneJob& j) { return j.generated; }))
    fs::create_directories(request.out / "scenes");
  write_json(meta_file, meta);
  std::set<std::string> done;
  for (const StoredRow& r : kept)
    if (r.row["type"] == "scene") done.insert(r.row["scene"].get<std::string>());
  if (rewrite) {
    std::string text;
    for (const StoredRow& r : kept) text += r.row.dump() + "\n";
    write_text(results, text);
  }
  std::vector<SceneJob> pending;
  for (const SceneJob& j : mine)
    if (!done.count(j.id)) pending.push_back(j);
  if (!done.empty()) log << "resume: " << done.size() << " of " << mine.size() << " scenes already done\n";

  // Each scene runs single-threaded; --jobs is the parallelism. llvmpipe reads
  // LP_NUM_THREADS when its first context is made (a user's value is kept).
  setenv("LP_NUM_THREADS", "1", 0);

  ResultsLog log_file(results);
  const bool tty = request.progress_tty ? *request.progress_tty != 0 : ::isatty(STDERR_FILENO) != 0;
  Progress progress(log, tty, static_cast<int>(mine.size()), static_cast<int>(done.size()));
  StopSignals signals;
  std::atomic<std::size_t> next{0};
  std::atomic<int> failed{0};
  std::atomic<std::size_t> appended{0};
  std::exception_ptr write_error;
  std::mutex error_mutex;
  auto work = [&]() {
    RendererSlot slot;
    while (g_stop_signal.load() == 0) {
      const std::size_t i = next++;
      if (i >= pending.size()) break;
      const SceneBlock block = run_scene(pending[i], in, slot);
      try {
        log_file.append(block.text);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!write_error) write_error = std::current_exception();
        g_stop_signal.store(-1);
        break;
      }
      ++appended;
      if (block.failed) ++failed;
      progress.scene_done(block.trials, block.lifted, block.failed);
    }
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(request.jobs), std::max<std::size_t>(pending.size(), 1));
  std::vector<std::thread> threads;
  for (std::size_t t = 1; t < workers; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  progress.finish();
  if (write_error) std::rethrow_exception(write_error);

  const int stop = g_stop_signal.load();
  const bool complete = appended.load() == pending.size();
  if (!complete) {
    std::string command = "graspcell experiment " + shell_quote(request.experiment.string()) + " --out " +
                          shell_quote(request.out.string()) + " --resume";
    if (request.shard_count > 1)
      command += " --shard " + std::to_string(request.shard_index) + "/" + std::to_string(request.shard_count);
    if (!request.timing) command += " --no-timing";
    log << "interrupted (" << (stop == SIGTERM ? "SIGTERM" : "SIGINT") << "): " << progress.done() << " of "
        << mine.size() << " scenes done, their rows kept in " << results.string() << "\nfinish with: " << command
        << "\n";
    return 130;
  }

  // The run is complete: rewrite results.jsonl sorted, atomically.
  std::vector<json> rows;
  for (StoredRow& r : read_result_rows(results, log)) rows.push_back(std::move(r.row));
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
  write_text(results, text);
  const double seconds = ms_since(start) / 1000.0;
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(1);
  line << "experiment " << in.spec.name << ": " << mine.size() << " scenes";
  if (request.shard_count > 1) line << " (shard " << request.shard_index << "/" << request.shard_count << ")";
  line << ", " << trials << " trials, " << lifted << " lifted";
  if (trials > 0) line << " (" << 100.0 * lifted / trials << " %)";
  line << "; " << seconds << " s with " << request.jobs << " jobs -> " << results.string() << "\n";
  if (sensing.scenes > 0) {
    line.precision(3);
    line << "sensing over " << sensing.scenes << " scenes (means of the scenes' figures): object depth error "
         << sensing.median_abs_mm.mean() << " mm (median), valid " << 100.0 * sensing.valid_fraction.mean()
         << " %, mean IoU " << sensing.mean_iou.mean() << ", model IoU " << sensing.mean_model_iou.mean() << "\n";
  }
  out << line.str();
  if (failed.load() > 0) {
    log << "graspcell: " << failed.load() << " scenes failed; their scene rows hold the error\n";
    return 1;
  }
  return 0;
}

}  // namespace graspcell
