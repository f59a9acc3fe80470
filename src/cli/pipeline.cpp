#include "cli/pipeline.hpp"

#include <algorithm>
#include <cctype>
#include <iomanip>
#include <map>
#include <sstream>

#include "cli/execute_grasps.hpp"
#include "core/errors.hpp"
#include "evaluate/sensing_report.hpp"
#include "io/io.hpp"
#include "parsing/load.hpp"
#include "records/grasps.hpp"
#include "records/json.hpp"
#include "rank/success_model.hpp"
#include "records/run_files.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void require_file(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw InputError(file, 0, "--from", "the earlier run has no such file");
}

/// The stereo pair (and ground truth, if the earlier run has it) of `dir`.
StereoFrame read_frame(const fs::path& dir, const Scene& scene, bool need_right) {
  StereoFrame frame;
  require_file(dir / "left.png");
  frame.left = read_image(dir / "left.png");
  if (!need_right) return frame;
  require_file(dir / "right.png");
  frame.right = read_image(dir / "right.png");
  if (frame.left.size() != frame.right.size() || frame.left.type() != frame.right.type())
    throw InputError(dir / "right.png", 0, "", "left and right images differ in size or type");
  if (frame.left.cols != scene.rig.width || frame.left.rows != scene.rig.height)
    throw InputError(dir / "left.png", 0, "", "image size differs from the scene's camera");
  if (fs::is_regular_file(dir / "depth_gt.pfm") && fs::is_regular_file(dir / "mask_gt.png")) {
    frame.depth = read_pfm(dir / "depth_gt.pfm");
    frame.mask = read_image(dir / "mask_gt.png");
    if (frame.depth.size() != frame.left.size() || frame.mask.size() != frame.left.size() ||
        frame.mask.type() != CV_16UC1)
      throw InputError(dir / "mask_gt.png", 0, "", "ground truth does not match the images");
  }
  return frame;
}

/// What `--from DIR` gives the loop, read and checked before anything is
/// written; `grasps_json` is the earlier grasps.json (execute), copied as is.
LoopGiven read_reused(const RunRequest& request, const LoopInputs& in, std::optional<json>& grasps_json) {
  LoopGiven given;
  if (!request.from) return given;
  const fs::path& dir = *request.from;
  if (!fs::is_directory(dir)) throw InputError(dir, 0, "--from", "not a directory");
  const fs::path settled = dir / "settled.json";
  require_file(settled);
  given.settled = settled_from_json(read_json(settled), in.scene, settled);
  if (request.last == Stage::Model || request.last == Stage::Plan)
    given.frame = read_frame(dir, in.scene, request.last == Stage::Model);
  if (request.last == Stage::Plan) {
    require_file(dir / "model.json");
    given.model = model_from_json(read_json(dir / "model.json"), dir / "model.json");
  }
  if (request.last == Stage::Execute) {
    const fs::path file = dir / "grasps.json";
    require_file(file);
    grasps_json = read_json(file);
    given.grasps.emplace();
    if (const std::optional<StoredGrasp> best = best_grasp_from_json(*grasps_json, file)) {
      gripper_named(in.grippers, best->grasp.gripper, file);
      given.grasps->push_back({best->grasp, best->id, "best"});
    }
  }
  return given;
}

/// `plan --cloud`: the point cloud (.ply/.pcd, world frame) the loop models and plans.
LoopGiven read_cloud(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".ply" && ext != ".pcd") throw InputError(file, 0, "--cloud", "expected a .ply or .pcd file");
  LoopGiven given;
  given.cloud = ext == ".ply" ? read_ply(file) : read_pcd(file);
  return given;
}

/// Removes temporary files that a killed earlier run left in `dir`.
void remove_stale_temporaries(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos) fs::remove(entry.path());
  }
}

/// "position [x, y, z] m, approach [ax, ay, az]" to the mm, with no "-0.000".
std::string format_pose(const Eigen::Isometry3d& X) {
  std::ostringstream s;
  // Rounded to the printed digits; adding +0.0 turns -0.0 into 0.0.
  const auto mm = [](const Eigen::Vector3d& v) { return Eigen::Vector3d((v * 1000.0).array().round() / 1000.0 + 0.0); };
  const Eigen::Vector3d p = mm(X.translation());
  const Eigen::Vector3d approach = mm(X.linear().col(2));
  s << std::fixed << std::setprecision(3) << "position [" << p.x() << ", " << p.y() << ", " << p.z()
    << "] m, approach [" << approach.x() << ", " << approach.y() << ", " << approach.z() << "]";
  return s.str();
}

/// Writes each stage's files into the output directory as the loop reports
/// the stage done, and builds summary.json (docs/outputs.md).
class RunWriter : public LoopObserver {
 public:
  RunWriter(const RunRequest& request, const LoopInputs& in, std::optional<json> grasps_json, std::ostream& out,
            std::ostream& log)
      : request_(request), in_(in), grasps_json_(std::move(grasps_json)), out_(out), log_(log) {
    summary_.scene = in.scene.name;
    summary_.scene_file = fs::absolute(request.scene).string();
    summary_.seed = in.scene.seed;
    if (request.cloud) summary_.cloud_file = fs::absolute(*request.cloud).string();
  }

  void stage_done(Stage stage, bool computed, const LoopResult& r) override {
    switch (stage) {
      case Stage::Settle: settled(r); break;
      case Stage::Render: rendered(computed, r); break;
      case Stage::Stereo: sensed(r); break;
      case Stage::Model: modelled(computed, r); break;
      case Stage::Plan: planned(r); break;
      case Stage::Execute: break;
    }
  }

  /// After the loop: the chosen grasp, the trial and summary.json.
  void finish(const LoopResult& r) {
    if (request_.last >= Stage::Plan && !reported_) report_best(r);
    if (request_.last == Stage::Execute) write_trial(r);
    for (int s = 0; s <= static_cast<int>(Stage::Execute); ++s)
      if (r.timing_ms.ms[s] >= 0) summary_.timing_ms[stage_name(static_cast<Stage>(s))] = r.timing_ms.ms[s];
    write_json(dir() / "summary.json", to_json(summary_));
  }

 private:
  const fs::path& dir() const { return request_.out; }

  void settled(const LoopResult& r) {
    write_json(dir() / "settled.json", settled_to_json(*r.settled, in_.scene));
    write_camera(dir() / "camera.yaml", in_.scene.rig);
  }

  void rendered(bool computed, const LoopResult& r) {
    const StereoFrame& f = *r.frame;
    if (!f.left.empty()) write_image(dir() / "left.png", f.left);
    if (!f.right.empty()) write_image(dir() / "right.png", f.right);
    if (!f.depth.empty()) write_pfm(dir() / "depth_gt.pfm", f.depth);
    if (!f.mask.empty()) write_image(dir() / "mask_gt.png", f.mask);
    log_ << "render: " << in_.scene.rig.width << "x" << in_.scene.rig.height << (computed ? "" : " (reused)") << "\n";
  }

  void sensed(const LoopResult& r) {
    if (r.disparity.empty()) return;  // a given cloud
    write_pfm(dir() / "disparity.pfm", r.disparity);
    write_ply(dir() / "cloud.ply", *r.cloud);
  }

  void modelled(bool computed, const LoopResult& r) {
    const SurfaceModel& model = *r.model;
    if (r.sensing) write_sensing(*r.sensing);
    write_json(dir() / "model.json", model_to_json(model));
    std::size_t extrusions = 0;
    std::vector<int> surfaces;
    for (const ModelObject& o : model.objects) {
      extrusions += o.extrusions.size();
      surfaces.push_back(surface_count(o));
    }
    // An external cloud's summary gives its points instead of the extrusions.
    if (request_.cloud)
      summary_.model = ModelSummaryRecord{r.cloud->points_W.size(), model.objects.size(), std::nullopt, surfaces};
    else
      summary_.model = ModelSummaryRecord{std::nullopt, model.objects.size(), extrusions, surfaces};
    if (!computed) return;
    if (request_.cloud) {
      log_ << "model: " << r.cloud->points_W.size() << " points, " << model.objects.size() << " objects\n";
      return;
    }
    write_image(dir() / "segmentation.png", segmentation_mask(model, *r.cloud, r.frame->left.size()));
    log_ << "sense: " << r.cloud->points_W.size() << " points, " << model.objects.size() << " objects\n";
  }

  void write_sensing(const SensingEvaluation& sensing) {
    write_json(dir() / "depth_error.json", sensing.depth_error);
    summary_.depth_error = sensing.depth_error;
    const json& s = sensing.segmentation;
    write_json(dir() / "segmentation.json", s);
    summary_.segmentation = json{{"mean_iou", s["mean_iou"]},
                                 {"mean_model_iou", s["mean_model_iou"]},
                                 {"ground_truth_objects", s["ground_truth_objects"]},
                                 {"model_objects", s["model_objects"]},
                                 {"merged_model_objects", s["merged_model_objects"]}};
  }

  void planned(const LoopResult& r) {
    const PlanResult& result = *r.plan;
    grasps_json_ = to_json(grasps_record(result, in_.grippers));
    if (r.frame && !r.frame->left.empty())
      write_image(dir() / "overlay.png", draw_overlay(r.frame->left, in_.scene.rig, *r.model, result, in_.grippers, 5));
    std::size_t accepted = 0;
    for (const Candidate& c : result.candidates) accepted += c.eliminated ? 0 : 1;
    summary_.plan = PlanSummaryRecord{result.candidates.size(), accepted};
    log_ << "plan: " << result.candidates.size() << " candidates, " << accepted << " accepted\n";
    report_best(r);
  }

  /// grasps.json (planned now, or the earlier run's), and the chosen grasp printed.
  void report_best(const LoopResult& r) {
    reported_ = true;
    write_json(dir() / "grasps.json", *grasps_json_);
    const std::optional<int> best = r.plan ? r.plan->best : best_id();
    summary_.planned = true;
    summary_.best = best;
    if (!best) {
      out_ << "no grasp: no candidate passed the criteria\n";
      return;
    }
    const Grasp& grasp = r.plan ? r.plan->candidates[static_cast<std::size_t>(*best)].grasp
                                : request_grasp(r);
    out_ << "chosen grasp " << *best << " (" << grasp.gripper << "): " << format_pose(grasp.X_WG) << ", opening "
         << grasp.opening << " m\n";
  }

  std::optional<int> best_id() const {
    const json& b = grasps_json_->at("best");
    return b.is_null() ? std::nullopt : std::optional<int>(b.get<int>());
  }

  const Grasp& request_grasp(const LoopResult& r) const { return r.trials.front().request.grasp; }

  void write_trial(const LoopResult& r) {
    LiftOutcome outcome;
    if (r.trials.empty())
      outcome.failure = LiftFailure::NoGrasp;
    else
      outcome = r.trials.front().outcome;
    RunTrialRecord trial{lift_record(outcome, true),
                         r.trials.empty() ? std::nullopt : r.trials.front().request.candidate, std::nullopt};
    if (!r.trials.empty() && r.trials.front().verdict) trial.verdict = verdict_record(*r.trials.front().verdict, true);
    write_json(dir() / "trial.json", to_json(trial));
    summary_.execution = ExecutionSummaryRecord{outcome.success, trial.lift.failure};
    if (r.trials.empty()) {
      out_ << "not executed: no grasp\n";
      return;
    }
    out_ << (outcome.success ? "lifted" : "not lifted");
    if (outcome.failure) out_ << ": " << name(*outcome.failure);
    out_ << std::fixed << std::setprecision(2) << " (rose " << outcome.lift_height * 1000 << " mm, slip "
         << outcome.slip_mm << " mm, tilt " << outcome.tilt_deg << " deg)\n";
    if (const auto& v = r.trials.front().verdict) {
      out_ << "robust verdict: p_success " << v->p_success << " [" << v->lo << ", " << v->hi << "] over "
           << v->trials << " perturbed trials\n";
    }
  }

  const RunRequest& request_;
  const LoopInputs& in_;
  std::optional<json> grasps_json_;
  std::ostream& out_;
  std::ostream& log_;
  RunSummaryRecord summary_;
  bool reported_ = false;  ///< the chosen grasp is printed and grasps.json written
};

}  // namespace

void run_pipeline(const RunRequest& request, std::ostream& out, std::ostream& log) {
  LoopInputs in = load_loop_inputs(request.scene, request.grippers, request.weights, request.protocol);
  if (request.exhaustive) in.plan_params.exhaustive = true;
  if (request.ranker) in.ranker = SuccessModel::load(*request.ranker);
  if (request.grasps) {
    execute_grasp_file(request, in, out, log);
    return;
  }
  std::optional<json> grasps_json;
  LoopGiven given = request.cloud ? read_cloud(*request.cloud) : read_reused(request, in, grasps_json);

  fs::create_directories(request.out);
  remove_stale_temporaries(request.out);
  LoopRequest loop_request;
  loop_request.last = request.last;
  loop_request.evaluate_sensing = true;
  RunWriter writer(request, in, std::move(grasps_json), out, log);
  Loop loop;
  const LoopResult result = loop.run(in, loop_request, std::move(given), &writer);
  writer.finish(result);
}

}  // namespace graspcell
