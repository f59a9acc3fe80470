// The single-scene run's own files: their JSON form, written and read in one place.
#include "records/run_files.hpp"

#include "records/fields.hpp"
#include "records/json.hpp"
#include "core/errors.hpp"

namespace graspcell {
using nlohmann::json;
using records::Fields;
using records::or_null;

namespace {

std::optional<json> optional_object(const json& j, const Fields& f, const char* key) {
  const json* v = f.find(j, key);
  if (v == nullptr) return std::nullopt;
  if (!v->is_object()) f.fail(key, "expected an object, got " + v->dump());
  return *v;
}

ModelSummaryRecord model_summary_from_json(const json& j, const Fields& f) {
  if (!j.is_object()) f.fail("model", "expected an object, got " + j.dump());
  ModelSummaryRecord m;
  if (const auto n = f.optional_integer(j, "points", "model.points")) m.points = static_cast<std::size_t>(*n);
  m.objects = static_cast<std::size_t>(f.integer(j, "objects", "model.objects", std::nullopt));
  if (const auto n = f.optional_integer(j, "extrusions", "model.extrusions")) m.extrusions = static_cast<std::size_t>(*n);
  const json& surfaces = f.get(j, "surfaces", "model.surfaces");
  if (!surfaces.is_array()) f.fail("model.surfaces", "expected a list of counts, got " + surfaces.dump());
  for (const json& s : surfaces) {
    if (!s.is_number_integer()) f.fail("model.surfaces", "expected a list of counts, got " + surfaces.dump());
    m.surfaces.push_back(s.get<int>());
  }
  return m;
}

}  // namespace

json to_json(const RunTrialRecord& t) {
  json j = to_json(t.lift);
  j["grasp"] = or_null(t.grasp);
  if (t.verdict) j["verdict"] = to_json(*t.verdict);
  return j;
}

RunTrialRecord run_trial_record_from_json(const json& j, const RecordSource& source) {
  const Fields f(source);
  RunTrialRecord t;
  t.lift = lift_record_from_json(j, source, "");
  f.get(j, "grasp", "grasp");
  if (const auto id = f.optional_integer(j, "grasp", "grasp")) t.grasp = static_cast<int>(*id);
  if (const json* v = f.find(j, "verdict"); v != nullptr && !v->is_null()) t.verdict = verdict_record_from_json(*v, source, "verdict");
  return t;
}

json to_json(const RunSummaryRecord& s) {
  json j = {{"scene", s.scene}, {"scene_file", s.scene_file}, {"seed", s.seed}};
  if (s.cloud_file) j["cloud_file"] = *s.cloud_file;
  if (s.depth_error) j["depth_error"] = *s.depth_error;
  if (s.segmentation) j["segmentation"] = *s.segmentation;
  if (s.model) {
    json m = {{"objects", s.model->objects}, {"surfaces", s.model->surfaces}};
    if (s.model->points) m["points"] = *s.model->points;
    if (s.model->extrusions) m["extrusions"] = *s.model->extrusions;
    j["model"] = m;
  }
  if (s.plan) j["plan"] = {{"candidates", s.plan->candidates}, {"accepted", s.plan->accepted}};
  if (s.planned) j["best"] = or_null(s.best);
  if (s.execution) {
    j["success"] = s.execution->success;
    j["failure"] = records::name_or_null(s.execution->failure);
  }
  j["timing_ms"] = s.timing_ms;
  return j;
}

RunSummaryRecord run_summary_record_from_json(const json& j, const RecordSource& source) {
  const Fields f(source);
  RunSummaryRecord s;
  s.scene = f.string(j, "scene", "scene");
  s.scene_file = f.string(j, "scene_file", "scene_file");
  s.seed = static_cast<std::uint64_t>(f.integer(j, "seed", "seed", std::nullopt));
  s.cloud_file = f.optional_string(j, "cloud_file", "cloud_file");
  s.depth_error = optional_object(j, f, "depth_error");
  s.segmentation = optional_object(j, f, "segmentation");
  if (const json* m = f.find(j, "model")) s.model = model_summary_from_json(*m, f);
  if (const json* p = f.find(j, "plan")) {
    s.plan = PlanSummaryRecord{static_cast<std::size_t>(f.integer(*p, "candidates", "plan.candidates", std::nullopt)),
                               static_cast<std::size_t>(f.integer(*p, "accepted", "plan.accepted", std::nullopt))};
  }
  s.planned = f.find(j, "best") != nullptr;
  if (const auto best = f.optional_integer(j, "best", "best")) s.best = static_cast<int>(*best);
  if (f.find(j, "success") != nullptr)
    s.execution = ExecutionSummaryRecord{f.boolean(j, "success", "success", std::nullopt),
                                         f.lift_failure(j, "failure", "failure")};
  s.timing_ms = f.numbers(f.get(j, "timing_ms", "timing_ms"), "timing_ms");
  return s;
}

json to_json(const GraspTrialRecord& r) {
  json j = to_json(r.lift);
  j["index"] = r.index;
  j["gripper"] = r.gripper;
  j["pose"] = pose_to_json(r.X_WG);
  j["width"] = r.width;
  if (r.candidate) j["candidate"] = *r.candidate;
  if (r.verdict) j["verdict"] = to_json(*r.verdict);
  return j;
}

GraspTrialRecord grasp_trial_record_from_json(const json& j, const RecordSource& source) {
  const Fields f(source);
  GraspTrialRecord r;
  r.lift = lift_record_from_json(j, source, "");
  r.index = static_cast<int>(f.integer(j, "index", "index", std::nullopt));
  r.gripper = f.string(j, "gripper", "gripper");
  try {
    r.X_WG = pose_from_json(f.get(j, "pose", "pose"), source.file, "pose");
  } catch (const InputError& e) {
    f.fail(e.key(), e.message());  // the same error, with the row's line
  }
  r.width = f.number(j, "width", "width", std::nullopt);
  if (const auto id = f.optional_integer(j, "candidate", "candidate")) r.candidate = static_cast<int>(*id);
  if (const json* v = f.find(j, "verdict"); v != nullptr && !v->is_null()) r.verdict = verdict_record_from_json(*v, source, "verdict");
  return r;
}

json to_json(const ExecuteSummaryRecord& s) {
  json j = {{"scene", s.scene},
            {"scene_file", s.scene_file},
            {"grasps_file", s.grasps_file},
            {"settled", s.settled_reused ? "reused" : "settled"},
            {"trials", s.trials},
            {"lifted", s.lifted}};
  if (s.total_ms) j["timing_ms"] = {{"total", *s.total_ms}};
  if (s.jobs) j["jobs"] = *s.jobs;
  return j;
}

ExecuteSummaryRecord execute_summary_record_from_json(const json& j, const RecordSource& source) {
  const Fields f(source);
  ExecuteSummaryRecord s;
  s.scene = f.string(j, "scene", "scene");
  s.scene_file = f.string(j, "scene_file", "scene_file");
  s.grasps_file = f.string(j, "grasps_file", "grasps_file");
  const std::string settled = f.string(j, "settled", "settled");
  if (settled != "reused" && settled != "settled") f.fail("settled", "expected \"reused\" or \"settled\", got " + settled);
  s.settled_reused = settled == "reused";
  s.trials = static_cast<std::size_t>(f.integer(j, "trials", "trials", std::nullopt));
  s.lifted = static_cast<int>(f.integer(j, "lifted", "lifted", std::nullopt));
  if (const json* t = f.find(j, "timing_ms")) s.total_ms = f.number(*t, "total", "timing_ms.total", std::nullopt);
  if (const auto n = f.optional_integer(j, "jobs", "jobs")) s.jobs = static_cast<int>(*n);
  return s;
}

}  // namespace graspcell
