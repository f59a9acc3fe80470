#include "cli/pipeline.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "cli/execute_grasps.hpp"
#include "evaluate/sensing_report.hpp"
#include "io/io.hpp"
#include "model/model.hpp"
#include "physics/physics.hpp"
#include "plan/plan.hpp"
#include "records/grasps.hpp"
#include "records/json.hpp"
#include "records/run_files.hpp"
#include "render/render.hpp"
#include "scene/load.hpp"
#include "stereo/stereo.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Everything a run reads, loaded and validated before anything is written.
struct Inputs {
  Scene scene;
  std::vector<GripperSpec> grippers;
  CriteriaWeights weights;
  PlanParams plan_params;
  LiftProtocol protocol;
  SettleParams settle;
};

Inputs load_inputs(const RunRequest& request) {
  Inputs in;
  in.scene = load_scene(request.scene);
  std::vector<fs::path> gripper_files = request.grippers.empty() ? in.scene.grippers : request.grippers;
  if (gripper_files.empty()) gripper_files.push_back(fs::path(GRASPCELL_DATA_DIR) / "grippers/two_one_flat.yaml");
  for (const fs::path& file : gripper_files) {
    in.grippers.push_back(load_gripper(file));
    for (size_t i = 0; i + 1 < in.grippers.size(); ++i)
      if (in.grippers[i].name == in.grippers.back().name)
        throw InputError(file, 0, "name", "gripper name '" + in.grippers.back().name + "' is used twice");
  }
  in.weights = load_weights(request.weights);
  in.plan_params = load_plan_params(request.weights);
  if (request.exhaustive) in.plan_params.exhaustive = true;
  in.protocol = load_protocol(request.protocol);
  in.settle = load_settle(request.protocol);
  return in;
}

void require_file(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw InputError(file, 0, "--from", "the earlier run has no such file");
}

/// Milliseconds of wall time since `start`.
double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// Files of an earlier run reused by --from, read (and checked) up front.
struct Reused {
  std::optional<SettledScene> settled;
  cv::Mat left, right, depth_gt, mask_gt;
  std::optional<SurfaceModel> model;
  std::optional<json> grasps;
};

Reused read_reused(const RunRequest& request, const Scene& scene) {
  Reused reused;
  if (!request.from) return reused;
  const fs::path& dir = *request.from;
  if (!fs::is_directory(dir)) throw InputError(dir, 0, "--from", "not a directory");
  const fs::path settled = dir / "settled.json";
  require_file(settled);
  reused.settled = settled_from_json(read_json(settled), scene, settled);
  if (request.last == Stage::Sense || request.last == Stage::Plan) {
    require_file(dir / "left.png");
    reused.left = read_image(dir / "left.png");
    if (request.last == Stage::Sense) {
      require_file(dir / "right.png");
      reused.right = read_image(dir / "right.png");
      if (reused.left.size() != reused.right.size() || reused.left.type() != reused.right.type())
        throw InputError(dir / "right.png", 0, "", "left and right images differ in size or type");
      if (reused.left.cols != scene.rig.width || reused.left.rows != scene.rig.height)
        throw InputError(dir / "left.png", 0, "", "image size differs from the scene's camera");
      if (fs::is_regular_file(dir / "depth_gt.pfm") && fs::is_regular_file(dir / "mask_gt.png")) {
        reused.depth_gt = read_pfm(dir / "depth_gt.pfm");
        reused.mask_gt = read_image(dir / "mask_gt.png");
        if (reused.depth_gt.size() != reused.left.size() || reused.mask_gt.size() != reused.left.size() ||
            reused.mask_gt.type() != CV_16UC1)
          throw InputError(dir / "mask_gt.png", 0, "", "ground truth does not match the images");
      }
    }
  }
  if (request.last == Stage::Plan) {
    require_file(dir / "model.json");
    reused.model = model_from_json(read_json(dir / "model.json"), dir / "model.json");
  }
  if (request.last == Stage::Execute) {
    require_file(dir / "grasps.json");
    reused.grasps = read_json(dir / "grasps.json");
    best_grasp_from_json(*reused.grasps, dir / "grasps.json");
  }
  return reused;
}

/// The gripper a stored grasp names. Throws InputError if the run has none of that name.
const GripperSpec& gripper_named(const std::vector<GripperSpec>& grippers, const std::string& name,
                                 const fs::path& file) {
  const auto g = std::find_if(grippers.begin(), grippers.end(), [&](const GripperSpec& s) { return s.name == name; });
  if (g == grippers.end())
    throw InputError(file, 0, "gripper", "the grasp uses gripper '" + name + "', which this run does not load");
  return *g;
}

/// Removes temporary files that a killed earlier run left in `dir`.
void remove_stale_temporaries(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos) fs::remove(entry.path());
  }
}

std::string format_pose(const Eigen::Isometry3d& X) {
  std::ostringstream s;
  const Eigen::Vector3d p = X.translation();
  const Eigen::Vector3d approach = X.linear().col(2);
  s << std::fixed << std::setprecision(3) << "position [" << p.x() << ", " << p.y() << ", " << p.z()
    << "] m, approach [" << approach.x() << ", " << approach.y() << ", " << approach.z() << "]";
  return s.str();
}

void check_candidate_limit(const SurfaceModel& model, size_t grippers, const fs::path& scene) {
  long candidates = 0;
  for (const ModelObject& o : model.objects)
    for (const Extrusion& e : o.extrusions) candidates += 2 * static_cast<long>(e.polygon.size() * grippers);
  if (candidates > Limits::max_candidates)
    throw InputError(scene, 0, "model",
                     "the surface model gives " + std::to_string(candidates) + " grasp candidates, over the limit of " +
                         std::to_string(Limits::max_candidates) +
                         " (coarser model settings: layer_height, polygon_tolerance; or fewer grippers)");
}

/// Records the plan's best candidate in summary.json and prints it.
void report_best(const std::optional<StoredGrasp>& best, RunSummaryRecord& summary, std::ostream& out) {
  summary.planned = true;
  if (best) summary.best = best->id;
  if (!best) {
    out << "no grasp: no candidate passed the criteria\n";
  } else {
    out << "chosen grasp " << best->id << " (" << best->grasp.gripper << "): " << format_pose(best->grasp.X_WG)
        << ", opening " << best->grasp.opening << " m\n";
  }
}

/// `plan --cloud`: model and plan an external point cloud (world frame, z up,
/// the platform top at z = 0 within model.plane_search_band); the scene file
/// supplies the platform size, obstacles, model settings and grippers.
void plan_on_cloud(const RunRequest& request, const Inputs& in, std::ostream& out, std::ostream& log) {
  const fs::path& file = *request.cloud;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".ply" && ext != ".pcd") throw InputError(file, 0, "--cloud", "expected a .ply or .pcd file");
  const PointCloud cloud = ext == ".ply" ? read_ply(file) : read_pcd(file);
  const Scene& scene = in.scene;
  fs::create_directories(request.out);
  remove_stale_temporaries(request.out);
  std::map<std::string, double> timing;
  RunSummaryRecord summary;
  summary.scene = scene.name;
  summary.scene_file = fs::absolute(request.scene).string();
  summary.cloud_file = fs::absolute(file).string();
  summary.seed = scene.seed;
  auto stage_start = std::chrono::steady_clock::now();
  const SurfaceModel model = build_model(cloud, scene.platform, scene.obstacles, scene.model, scene.seed);
  timing["model"] = ms_since(stage_start);
  write_json(request.out / "model.json", model_to_json(model));
  std::vector<int> surfaces;
  for (const ModelObject& o : model.objects) surfaces.push_back(surface_count(o));
  summary.model = ModelSummaryRecord{cloud.points_W.size(), model.objects.size(), std::nullopt, surfaces};
  log << "model: " << cloud.points_W.size() << " points, " << model.objects.size() << " objects\n";
  check_candidate_limit(model, in.grippers.size(), request.scene);
  stage_start = std::chrono::steady_clock::now();
  const PlanResult result = plan(model, in.grippers, scene.obstacles, in.weights, in.plan_params);
  timing["plan"] = ms_since(stage_start);
  const json grasps = to_json(grasps_record(result, in.grippers));
  write_json(request.out / "grasps.json", grasps);
  const std::optional<StoredGrasp> best = best_grasp_from_json(grasps, request.out / "grasps.json");
  report_best(best, summary, out);
  summary.timing_ms = timing;
  write_json(request.out / "summary.json", to_json(summary));
}

}  // namespace

void run_pipeline(const RunRequest& request, std::ostream& out, std::ostream& log) {
  const Inputs in = load_inputs(request);
  if (request.grasps) {
    execute_grasp_file(request, in.scene, in.grippers, in.protocol, in.settle, out, log);
    return;
  }
  if (request.cloud) {
    plan_on_cloud(request, in, out, log);
    return;
  }
  const Reused reused = read_reused(request, in.scene);
  const Scene& scene = in.scene;
  if (reused.grasps) {
    const fs::path file = *request.from / "grasps.json";
    if (const auto best = best_grasp_from_json(*reused.grasps, file)) gripper_named(in.grippers, best->grasp.gripper, file);
  }

  fs::create_directories(request.out);
  remove_stale_temporaries(request.out);
  std::map<std::string, double> timing;
  RunSummaryRecord summary;
  summary.scene = scene.name;
  summary.scene_file = fs::absolute(request.scene).string();
  summary.seed = scene.seed;

  auto stage_start = std::chrono::steady_clock::now();
  SettledScene settled;
  if (reused.settled) {
    settled = *reused.settled;
  } else {
    settled = settle(scene, in.settle);
  }
  write_json(request.out / "settled.json", settled_to_json(settled, scene));
  timing["settle"] = ms_since(stage_start);

  // Render (or reuse the earlier run's images).
  stage_start = std::chrono::steady_clock::now();
  cv::Mat left = reused.left, right = reused.right, depth_gt = reused.depth_gt, mask_gt = reused.mask_gt;
  const bool render_now = !request.from || request.last == Stage::Render;
  if (render_now) {
    Renderer renderer(scene.rig.width, scene.rig.height);
    StereoFrame frame = renderer.render(scene, settled.X_WO);
    left = frame.left;
    right = frame.right;
    depth_gt = frame.depth;
    mask_gt = frame.mask;
  }
  if (!left.empty()) write_image(request.out / "left.png", left);
  if (!right.empty()) write_image(request.out / "right.png", right);
  if (!depth_gt.empty()) write_pfm(request.out / "depth_gt.pfm", depth_gt);
  if (!mask_gt.empty()) write_image(request.out / "mask_gt.png", mask_gt);
  write_camera(request.out / "camera.yaml", scene.rig);
  timing["render"] = ms_since(stage_start);
  log << "render: " << scene.rig.width << "x" << scene.rig.height << (render_now ? "" : " (reused)") << "\n";

  std::optional<SurfaceModel> model = reused.model;
  if (request.last >= Stage::Sense && !model) {
    stage_start = std::chrono::steady_clock::now();
    const cv::Mat disparity = compute_scene_disparity(left, right, scene);
    const PointCloud cloud = triangulate(disparity, left, scene.rig);
    timing["stereo"] = ms_since(stage_start);
    write_pfm(request.out / "disparity.pfm", disparity);
    write_ply(request.out / "cloud.ply", cloud);
    if (!depth_gt.empty()) {
      json report = depth_error_report(depth_from_disparity(disparity, scene.rig), depth_gt, mask_gt,
                                       scene.rig.fx * scene.rig.baseline);
      write_json(request.out / "depth_error.json", report);
      summary.depth_error = report;
    }
    stage_start = std::chrono::steady_clock::now();
    model = build_model(cloud, scene.platform, scene.obstacles, scene.model, scene.seed, left);
    timing["model"] = ms_since(stage_start);
    write_image(request.out / "segmentation.png", segmentation_mask(*model, cloud, left.size()));
    if (!mask_gt.empty()) {
      std::vector<std::string> names;
      for (const ObjectSpec& o : scene.objects) names.push_back(o.name);
      json segmentation = segmentation_report(*model, cloud, scene.rig, mask_gt, names);
      write_json(request.out / "segmentation.json", segmentation);
      summary.segmentation = json{{"mean_iou", segmentation["mean_iou"]},
                                  {"mean_model_iou", segmentation["mean_model_iou"]},
                                  {"ground_truth_objects", segmentation["ground_truth_objects"]},
                                  {"model_objects", segmentation["model_objects"]},
                                  {"merged_model_objects", segmentation["merged_model_objects"]}};
    }
    log << "sense: " << cloud.points_W.size() << " points, " << model->objects.size() << " objects\n";
  }
  if (model) {
    write_json(request.out / "model.json", model_to_json(*model));
    size_t extrusions = 0;
    std::vector<int> surfaces;
    for (const ModelObject& o : model->objects) {
      extrusions += o.extrusions.size();
      surfaces.push_back(surface_count(o));
    }
    summary.model = ModelSummaryRecord{std::nullopt, model->objects.size(), extrusions, surfaces};
  }

  std::optional<json> grasps = reused.grasps;
  if (request.last >= Stage::Plan && !grasps) {
    check_candidate_limit(*model, in.grippers.size(), request.scene);
    stage_start = std::chrono::steady_clock::now();
    const PlanResult result = plan(*model, in.grippers, scene.obstacles, in.weights, in.plan_params);
    timing["plan"] = ms_since(stage_start);
    grasps = to_json(grasps_record(result, in.grippers));
    if (!left.empty())
      write_image(request.out / "overlay.png", draw_overlay(left, scene.rig, *model, result, in.grippers, 5));
    size_t accepted = 0;
    for (const Candidate& c : result.candidates) accepted += c.eliminated ? 0 : 1;
    summary.plan = PlanSummaryRecord{result.candidates.size(), accepted};
    log << "plan: " << result.candidates.size() << " candidates, " << accepted << " accepted\n";
  }
  if (grasps) write_json(request.out / "grasps.json", *grasps);

  if (request.last >= Stage::Plan) {
    const std::optional<StoredGrasp> best = best_grasp_from_json(*grasps, request.out / "grasps.json");
    report_best(best, summary, out);
    if (request.last == Stage::Execute) {
      stage_start = std::chrono::steady_clock::now();
      LiftOutcome outcome;
      if (best) {
        const GripperSpec& gripper = gripper_named(in.grippers, best->grasp.gripper, request.out / "grasps.json");
        outcome = run_lift_trial(scene, settled, gripper, best->grasp, in.protocol);
      } else {
        outcome.failure = "no grasp";
      }
      timing["execute"] = ms_since(stage_start);
      const RunTrialRecord trial{lift_record(outcome, true), best ? std::optional<int>(best->id) : std::nullopt};
      write_json(request.out / "trial.json", to_json(trial));
      summary.execution = ExecutionSummaryRecord{outcome.success, trial.lift.failure};
      if (!best) {
        out << "not executed: no grasp\n";
      } else {
        out << (outcome.success ? "lifted" : "not lifted");
        if (outcome.failure) out << ": " << *outcome.failure;
        out << std::fixed << std::setprecision(2) << " (rose " << outcome.lift_height * 1000 << " mm, slip "
            << outcome.slip_mm << " mm, tilt " << outcome.tilt_deg << " deg)\n";
      }
    }
  }
  summary.timing_ms = timing;
  write_json(request.out / "summary.json", to_json(summary));
}

}  // namespace graspcell
