// grasps.json: its JSON form, written and read in one place.
#include "records/grasps.hpp"

#include <charconv>
#include <system_error>

#include "records/fields.hpp"
#include "records/json.hpp"
#include "core/errors.hpp"

namespace graspcell {
using nlohmann::json;
using records::Fields;
using records::or_null;

namespace {

CandidateRecord candidate_from_json(const json& c, const Fields& f, const RecordSource& source, const std::string& key) {
  if (!c.is_object()) f.fail(key, "expected a candidate object, got " + c.dump());
  const auto integer = [&](const char* name) {
    return static_cast<int>(f.integer(c, name, key + "." + name, std::nullopt));
  };
  CandidateRecord r;
  r.id = integer("id");
  r.gripper = f.string(c, "gripper", key + ".gripper");
  r.kind = f.string(c, "kind", key + ".kind");
  r.object = integer("object");
  r.extrusion = integer("extrusion");
  r.segment = integer("segment");
  r.X_WG = pose_from_json(f.get(c, "pose", key + ".pose"), source.file, key + ".pose");
  r.opening = f.number(c, "opening", key + ".opening", std::nullopt);
  r.criteria = criteria_record_from_json(f.get(c, "criteria", key + ".criteria"));
  r.normalised = scores_from_json(f.get(c, "normalised", key + ".normalised"), source, key + ".normalised");
  r.score = f.number(c, "score", key + ".score", std::nullopt);
  r.bound = f.boolean(c, "bound", key + ".bound", std::nullopt);
  f.get(c, "eliminated", key + ".eliminated");
  r.eliminated = f.elimination(c, "eliminated", key + ".eliminated");
  return r;
}

/// A ModelObject::id written as an object key.
int object_key(const std::string& text, const Fields& f, const std::string& path) {
  int id = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), id);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) f.fail(path, "expected an object id as key");
  return id;
}

/// An object of candidate ids or nulls keyed by object id (as text).
std::map<int, std::optional<int>> ids_by_object(const json& j, const Fields& f, const std::string& key) {
  if (!j.is_object()) f.fail(key, "expected an object, got " + j.dump());
  std::map<int, std::optional<int>> ids;
  for (const auto& item : j.items()) {
    const auto id = f.optional_integer(j, item.key(), key + "." + item.key());
    ids[object_key(item.key(), f, key + "." + item.key())] = id ? std::optional<int>(static_cast<int>(*id)) : std::nullopt;
  }
  return ids;
}

}  // namespace

GraspsRecord grasps_record(const PlanResult& result, const std::vector<GripperSpec>& grippers) {
  GraspsRecord g;
  for (const GripperSpec& s : grippers) g.grippers.push_back(s.name);
  for (const Candidate& c : result.candidates) {
    CandidateRecord r;
    r.id = c.id;
    r.gripper = grippers.at(static_cast<size_t>(c.gripper)).name;
    r.kind = kind_name(c.kind);
    r.object = c.object;
    r.extrusion = c.extrusion;
    r.segment = c.segment;
    r.X_WG = c.grasp.X_WG;
    r.opening = c.grasp.opening;
    r.criteria = criteria_record(c.values, c.bound);
    r.normalised = c.scores;
    r.score = c.score;
    r.bound = c.bound;
    r.eliminated = c.eliminated;
    g.candidates.push_back(std::move(r));
  }
  g.best = result.best;
  for (size_t i = 0; i < grippers.size() && i < result.best_per_gripper.size(); ++i)
    g.best_per_gripper[grippers[i].name] = result.best_per_gripper[i];
  g.best_per_object = result.best_per_object;
  g.best_per_object_exact = result.best_per_object_exact;
  g.timing = result.timing;
  return g;
}

json to_json(const CandidateRecord& c) {
  return {{"id", c.id},
          {"gripper", c.gripper},
          {"kind", c.kind},
          {"object", c.object},
          {"extrusion", c.extrusion},
          {"segment", c.segment},
          {"pose", pose_to_json(c.X_WG)},
          {"opening", c.opening},
          {"criteria", to_json(c.criteria)},
          {"normalised", to_json(c.normalised)},
          {"score", c.score},
          {"bound", c.bound},
          {"eliminated", records::name_or_null(c.eliminated)}};
}

json to_json(const GraspsRecord& g) {
  json candidates = json::array();
  for (const CandidateRecord& c : g.candidates) candidates.push_back(to_json(c));
  json per_gripper = json::object();
  for (const auto& [name, id] : g.best_per_gripper) per_gripper[name] = or_null(id);
  json per_object = json::object();
  for (const auto& [object, id] : g.best_per_object) per_object[std::to_string(object)] = or_null(id);
  json per_object_exact = json::object();
  for (const auto& [object, exact] : g.best_per_object_exact) per_object_exact[std::to_string(object)] = exact;
  return {{"frame", "world"},
          {"grippers", g.grippers},
          {"candidates", candidates},
          {"best", or_null(g.best)},
          {"best_per_gripper", per_gripper},
          {"best_per_object", per_object},
          {"best_per_object_exact", per_object_exact},
          {"timing",
           {{"candidates_evaluated", g.timing.candidates_evaluated},
            {"candidates_coarse", g.timing.candidates_coarse},
            {"candidates_pruned", g.timing.candidates_pruned},
            {"ms", g.timing.ms}}}};
}

GraspsRecord grasps_record_from_json(const json& j, const RecordSource& source) {
  const Fields f(source);
  GraspsRecord g;
  g.grippers = f.strings(j, "grippers", "grippers");
  const json& candidates = f.get(j, "candidates", "candidates");
  if (!candidates.is_array()) f.fail("candidates", "expected a list, got " + candidates.dump());
  for (size_t i = 0; i < candidates.size(); ++i)
    g.candidates.push_back(candidate_from_json(candidates[i], f, source, "candidates[" + std::to_string(i) + "]"));
  f.get(j, "best", "best");
  if (const auto best = f.optional_integer(j, "best", "best")) g.best = static_cast<int>(*best);
  const json& per_gripper = f.get(j, "best_per_gripper", "best_per_gripper");
  if (!per_gripper.is_object()) f.fail("best_per_gripper", "expected an object, got " + per_gripper.dump());
  for (const auto& item : per_gripper.items()) {
    const auto id = f.optional_integer(per_gripper, item.key(), "best_per_gripper." + item.key());
    g.best_per_gripper[item.key()] = id ? std::optional<int>(static_cast<int>(*id)) : std::nullopt;
  }
  g.best_per_object = ids_by_object(f.get(j, "best_per_object", "best_per_object"), f, "best_per_object");
  const json& exact = f.get(j, "best_per_object_exact", "best_per_object_exact");
  if (!exact.is_object()) f.fail("best_per_object_exact", "expected an object, got " + exact.dump());
  for (const auto& item : exact.items())
    g.best_per_object_exact[object_key(item.key(), f, "best_per_object_exact." + item.key())] =
        f.boolean(exact, item.key(), "best_per_object_exact." + item.key(), std::nullopt);
  const json& timing = f.get(j, "timing", "timing");
  const auto count = [&](const char* name) {
    return static_cast<int>(f.integer(timing, name, std::string("timing.") + name, std::nullopt));
  };
  g.timing.candidates_evaluated = count("candidates_evaluated");
  g.timing.candidates_coarse = count("candidates_coarse");
  g.timing.candidates_pruned = count("candidates_pruned");
  g.timing.ms = f.number(timing, "ms", "timing.ms", std::nullopt);
  return g;
}

}  // namespace graspcell
