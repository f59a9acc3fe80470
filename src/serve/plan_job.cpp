#include "serve/plan_job.hpp"

#include <stdlib.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/data_dir.hpp"
#include "experiment/experiment.hpp"
#include "io/io.hpp"
#include "loop/given_grasps.hpp"
#include "parsing/load.hpp"
#include "records/grasps.hpp"
#include "records/json.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A private folder (mode 0700, mkdtemp) for one request's files, removed with it.
class RequestFolder {
 public:
  RequestFolder() {
    std::string pattern = (fs::temp_directory_path() / "graspcell-serve-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr)
      throw std::system_error(errno, std::generic_category(), "cannot make a temporary folder");
    dir_ = pattern;
  }
  ~RequestFolder() {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  RequestFolder(const RequestFolder&) = delete;
  RequestFolder& operator=(const RequestFolder&) = delete;

  /// Writes `content` to the file `name` in the folder.
  fs::path file(const std::string& name, const std::string& content) const {
    const fs::path path = dir_ / name;
    std::ofstream out(path, std::ios::binary);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
    return path;
  }

 private:
  fs::path dir_;
};

/// Calls load(file) on `part` saved as the file `name`; an InputError names part.name instead of that file.
template <typename Load>
auto load_part(const RequestFolder& folder, const std::string& name, const RequestFile& part, Load load) {
  const fs::path file = folder.file(name, part.content);
  try {
    return load(file);
  } catch (const InputError& e) {
    throw InputError(e.file() == file ? fs::path(part.name) : e.file(), e.line(), e.key(), e.message());
  }
}

/// A PNG part decoded to 8-bit BGR, as the loop's stereo and colour steps take it.
cv::Mat decode_image(const std::string& png, const std::string& field) {
  const cv::Mat raw(1, static_cast<int>(png.size()), CV_8U, const_cast<char*>(png.data()));
  const cv::Mat image = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError("", 0, field, "not a readable PNG image");
  if (image.depth() != CV_8U) throw InputError("", 0, field, "expected an 8-bit image");
  if (image.channels() == 3) return image;
  cv::Mat bgr;
  cv::cvtColor(image, bgr, image.channels() == 4 ? cv::COLOR_BGRA2BGR : cv::COLOR_GRAY2BGR);
  return bgr;
}

/// The answer of a job cancelled at its deadline (the client was sent a 504 already).
Answer cancelled_answer(const Cancelled& e) { return {504, error_body(std::string("past the deadline: ") + e.what())}; }

/// The loop given `grasps` to execute.
LoopGiven given_grasps(std::vector<TrialRequest> grasps) {
  LoopGiven given;
  given.grasps = std::move(grasps);
  return given;
}

/// The scene `ref.scene` of the shipped experiment `ref.experiment`, or InputError naming the field.
SceneJob experiment_scene_job(const ExperimentSpec& spec, const ExperimentScene& ref) {
  const std::vector<SceneJob> jobs = experiment_scenes(spec, fs::path());
  const bool index = !ref.scene.empty() && ref.scene.size() < 10 &&
                     ref.scene.find_first_not_of("0123456789") == std::string::npos;
  for (const SceneJob& job : jobs)
    if (job.id == ref.scene || (index && job.index == std::stoi(ref.scene))) return job;
  if (jobs.empty()) throw InputError("", 0, "scene", "experiment '" + ref.experiment + "' has no scenes");
  throw InputError("", 0, "scene",
                   "experiment '" + ref.experiment + "' has no scene '" + ref.scene + "' (ids: " + jobs.front().id +
                       " .. " + jobs.back().id + ", or indices 0 .. " + std::to_string(jobs.size() - 1) + ")");
}

/// Executes `grasps` in the scene `ref` names, resolved as `graspcell
/// experiment` resolves it: a scene file is loaded as it is; a generated
/// scene is drawn from its first draw seed, and drawn again from the next
/// (up to ExperimentLimits::max_scene_draws) when its objects do not fit
/// apart or its settle (with the parameters of `in`) loses one.
LoopResult run_experiment_scene(const ExperimentScene& ref, LoopInputs& in, std::vector<TrialRequest> grasps,
                                const LoopRequest& request, Loop& loop) {
  const fs::path file = data_dir() / "scenes/experiments" / ref.experiment;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError("", 0, "experiment", "the server has no experiment '" + ref.experiment + "' in scenes/experiments/");
  const ExperimentSpec spec = load_experiment(file);
  const SceneJob job = experiment_scene_job(spec, ref);
  if (!job.generated) {
    in.scene = load_scene(job.file);
    return loop.run(in, request, given_grasps(std::move(grasps)));
  }
  const RequestFolder folder;
  for (int draw = 0;; ++draw) {
    try {
      const RequestFile scene{generated_scene_yaml(spec, job, draw), ref.experiment + ":" + job.id};
      in.scene = load_part(folder, job.id + ".yaml", scene, [](const fs::path& f) { return load_scene(f); });
      return loop.run(in, request, given_grasps(grasps));
    } catch (const InputError& e) {
      if (!is_redrawn(e) || draw + 1 == ExperimentLimits::max_scene_draws) throw;
    }
  }
}

/// The grippers of `cell` that `names` asks for (all when empty), in the order asked.
std::vector<GripperSpec> chosen_grippers(const std::vector<GripperSpec>& loaded, const std::vector<std::string>& names) {
  if (names.empty()) return loaded;
  std::vector<GripperSpec> chosen;
  for (const std::string& name : names) {
    const auto g = std::find_if(loaded.begin(), loaded.end(), [&](const GripperSpec& s) { return s.name == name; });
    if (g == loaded.end()) {
      std::string known;
      for (const GripperSpec& s : loaded) known += (known.empty() ? "" : ", ") + s.name;
      throw InputError("", 0, "grippers", "gripper '" + name + "' is not loaded by this server (loaded: " + known + ")");
    }
    chosen.push_back(*g);
  }
  return chosen;
}

}  // namespace

PlanInputs plan_inputs(const PlanRequest& request, const LoopInputs& cell) {
  PlanInputs plan{cell, {}};
  LoopInputs& in = plan.inputs;
  in.grippers = chosen_grippers(cell.grippers, request.grippers);
  std::optional<RequestFolder> folder;  // for the loaders that read files only
  if (request.weights || request.cloud) folder.emplace();
  if (request.weights) {
    const RequestFile& w = *request.weights;
    in.weights = load_part(*folder, "weights.yaml", w, load_weights);
    in.plan_params = load_part(*folder, "weights.yaml", w, load_plan_params);
  }
  if (request.cloud) {
    plan.given.cloud = request.cloud_is_ply ? load_part(*folder, "cloud.ply", *request.cloud, read_ply)
                                            : load_part(*folder, "cloud.pcd", *request.cloud, read_pcd);
    return plan;
  }
  const StereoPairFiles& pair = *request.pair;
  in.scene.rig = parse_camera(pair.camera.content, pair.camera.name);
  if (in.scene.rig.width != pair.width || in.scene.rig.height != pair.height)
    throw InputError(pair.camera.name, 0, "image_width",
                     "camera size " + std::to_string(in.scene.rig.width) + "x" + std::to_string(in.scene.rig.height) +
                         " differs from the images' " + std::to_string(pair.width) + "x" +
                         std::to_string(pair.height));
  StereoFrame frame;
  frame.left = decode_image(pair.left_png, "left");
  frame.right = decode_image(pair.right_png, "right");
  plan.given.frame = std::move(frame);
  return plan;
}

json error_body(const std::string& error, const std::string& field, int line) {
  return {{"error", error},
          {"field", field.empty() ? json(nullptr) : json(field)},
          {"line", line > 0 ? json(line) : json(nullptr)}};
}

Answer input_error_answer(const InputError& e) {
  return {dynamic_cast<const RequestTooLarge*>(&e) ? 413 : 400, error_body(e.what(), e.key(), e.line())};
}

/// `work()`'s answer, or the answer to what it threw: 400/413 for bad
/// input, 504 when cancelled at the deadline, 500 for anything else.
template <typename Work>
Answer answer_of(Work&& work) {
  try {
    return work();
  } catch (const InputError& e) {
    return input_error_answer(e);
  } catch (const Cancelled& e) {
    return cancelled_answer(e);
  } catch (const std::exception& e) {
    return {500, error_body(std::string("internal failure: ") + e.what())};
  }
}

Answer run_plan(const PlanRequest& request, const LoopInputs& cell, Loop& loop,
                std::shared_ptr<const CancelToken> cancel) {
  return answer_of([&]() -> Answer {
    PlanInputs in = plan_inputs(request, cell);
    LoopRequest loop_request;
    loop_request.last = Stage::Plan;
    loop_request.cancel = std::move(cancel);
    const LoopResult result = loop.run(in.inputs, loop_request, std::move(in.given));
    return {200, plan_response(result, in.inputs.grippers, request.top_k, request.cloud.has_value())};
  });
}

json plan_response(const LoopResult& result, const std::vector<GripperSpec>& grippers, int top_k,
                   bool given_cloud) {
  const PlanResult& plan = *result.plan;
  // grasps.json's candidates, ranked as the execute stage ranks its top K.
  const GraspsRecord record = grasps_record(plan, grippers);
  json grasps = json::array();
  for (const auto& [id, why] : select_candidates(plan, ExecuteSelection{top_k, 0, false}, 0)) {
    json c = to_json(record.candidates.at(static_cast<std::size_t>(id)));
    c["rank"] = grasps.size() + 1;
    grasps.push_back(std::move(c));
  }
  std::size_t accepted = 0;
  for (const Candidate& c : plan.candidates) accepted += c.eliminated ? 0 : 1;
  const SurfaceModel& model = *result.model;
  json surfaces = json::array();
  std::size_t extrusions = 0;
  for (const ModelObject& o : model.objects) {
    surfaces.push_back(surface_count(o));
    extrusions += o.extrusions.size();
  }
  json summary = {{"objects", model.objects.size()}, {"extrusions", extrusions}, {"surfaces", surfaces}};
  if (given_cloud) summary["points"] = result.cloud->points_W.size();
  json timing = json::object();
  for (const Stage s : {Stage::Stereo, Stage::Model, Stage::Plan})
    if (result.timing_ms[s] >= 0 && !(given_cloud && s == Stage::Stereo)) timing[stage_name(s)] = result.timing_ms[s];
  return {{"frame", "world"},
          {"grippers", record.grippers},
          {"grasps", grasps},
          {"best", record.best ? json(*record.best) : json(nullptr)},
          {"candidates", plan.candidates.size()},
          {"accepted", accepted},
          {"model", summary},
          {"timing_ms", timing}};
}

Answer run_execute(const ExecuteRequest& request, const LoopInputs& cell, Loop& loop,
                   std::shared_ptr<const CancelToken> cancel) {
  return answer_of([&]() -> Answer {
    LoopInputs in = cell;
    std::vector<TrialRequest> grasps;
    {
      const RequestFolder folder;
      // Its relative paths (grippers, meshes) resolve as from the shipped scenes folder.
      const fs::path scenes = data_dir() / "scenes";
      if (!request.experiment)
        in.scene = load_part(folder, "scene.yaml", request.scene,
                             [&](const fs::path& file) { return load_scene(file, scenes); });
      grasps = load_part(folder, request.grasps_are_json ? "grasps.json" : "grasps.csv", request.grasps,
                         [&](const fs::path& file) { return read_given_grasps(file, in.grippers, request.top); });
    }
    LoopRequest loop_request;
    loop_request.last = Stage::Execute;
    loop_request.cancel = std::move(cancel);
    const LoopResult result = request.experiment
                                  ? run_experiment_scene(*request.experiment, in, std::move(grasps), loop_request, loop)
                                  : loop.run(in, loop_request, given_grasps(std::move(grasps)));
    json trials = json::array();
    int lifted = 0;
    for (std::size_t i = 0; i < result.trials.size(); ++i) {
      trials.push_back(to_json(trial_row(static_cast<int>(i), result.trials[i], false)));
      lifted += result.trials[i].outcome.success ? 1 : 0;
    }
    const json timing = {{"settle", result.timing_ms[Stage::Settle]}, {"execute", result.timing_ms[Stage::Execute]}};
    return {200, {{"trials", trials}, {"lifted", lifted}, {"timing_ms", timing}}};
  });
}

}  // namespace graspcell
