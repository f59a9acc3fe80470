// Reading results.jsonl rows (docs/calibration.md, Input).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <tuple>

#include "calibrate/calibrate.hpp"
#include "core/errors.hpp"
#include "io/io.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

const std::array<const char*, kCriterionCount> kCriterionNames = {
    "clearance",    "centroid_distance",   "height",         "angle_stddev",
    "clearance_deviation", "surface_contact", "friction_alignment", "gravity_torque"};

CriterionVector to_vector(const CriterionWeights& w) {
  return {w.clearance, w.centroid_distance, w.height, w.angle_stddev,
          w.clearance_deviation, w.surface_contact, w.friction_alignment, w.gravity_torque};
}

CriterionWeights to_weights(const CriterionVector& v) {
  CriterionWeights w;
  w.clearance = v[0];
  w.centroid_distance = v[1];
  w.height = v[2];
  w.angle_stddev = v[3];
  w.clearance_deviation = v[4];
  w.surface_contact = v[5];
  w.friction_alignment = v[6];
  w.gravity_torque = v[7];
  return w;
}

namespace {

/// Field access on one row with FILE:LINE: KEY messages.
class Fields {
 public:
  Fields(const json& row, const fs::path& file, int line) : row_(row), file_(file), line_(line) {}

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw InputError(file_, line_, key, message);
  }
  const json* find(const json& object, const std::string& key) const {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }
  const json& get(const json& object, const std::string& key, const std::string& path) const {
    const json* v = find(object, key);
    if (v == nullptr) fail(path, "missing field");
    return *v;
  }
  std::string string(const json& object, const std::string& key, const std::string& path) const {
    const json& v = get(object, key, path);
    if (!v.is_string()) fail(path, "expected a string, got " + v.dump());
    return v.get<std::string>();
  }
  /// A string or an integer id, as text.
  std::string id(const json& object, const std::string& key, const std::string& path) const {
    const json& v = get(object, key, path);
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number_integer()) return std::to_string(v.get<long long>());
    fail(path, "expected a string or an integer, got " + v.dump());
  }
  bool boolean(const json& object, const std::string& key, const std::string& path, std::optional<bool> dflt) const {
    const json* v = find(object, key);
    if (v == nullptr && dflt) return *dflt;
    if (v == nullptr) fail(path, "missing field");
    if (!v->is_boolean()) fail(path, "expected true or false, got " + v->dump());
    return v->get<bool>();
  }
  /// A number; null (a non-finite value) reads as `null_value`.
  double number(const json& object, const std::string& key, const std::string& path, std::optional<double> dflt,
                double null_value = 0.0) const {
    const json* v = find(object, key);
    if (v == nullptr && dflt) return *dflt;
    if (v == nullptr) fail(path, "missing field");
    if (v->is_null()) return null_value;
    if (!v->is_number()) fail(path, "expected a number, got " + v->dump());
    return v->get<double>();
  }
  const json& row() const { return row_; }

 private:
  const json& row_;
  const fs::path& file_;
  int line_;
};

TrialRow parse_trial(const Fields& f, const std::string& origin) {
  const json& r = f.row();
  TrialRow t;
  t.origin = origin;
  t.key = f.string(r, "key", "key");
  t.scene = f.id(r, "scene", "scene");
  t.gripper = f.string(r, "gripper", "gripper");
  const json& cand = f.get(r, "candidate", "candidate");
  if (!cand.is_number_integer()) f.fail("candidate", "expected an integer id, got " + cand.dump());
  t.candidate = cand.get<int>();
  if (const json* k = f.find(r, "candidate_kind"); k != nullptr && k->is_string()) t.candidate_kind = k->get<std::string>();
  if (const json* s = f.find(r, "selection"); s != nullptr && s->is_string()) t.selection = s->get<std::string>();
  t.object = f.find(r, "object") != nullptr && !r["object"].is_null() ? f.id(r, "object", "object") : "";
  // null when the experiment could not match the grasp to a scene object.
  const json& kind = f.get(r, "object_kind", "object_kind");
  if (!kind.is_null() && !kind.is_string()) f.fail("object_kind", "expected a string or null, got " + kind.dump());
  t.object_kind = kind.is_string() ? kind.get<std::string>() : "unknown";
  t.pile = f.boolean(r, "pile", "pile", false);
  t.bagged = f.boolean(r, "bagged", "bagged", false);
  const json& elim = f.get(r, "eliminated", "eliminated");
  if (elim.is_string()) {
    t.eliminated = elimination_from_name(elim.get<std::string>());
    if (!t.eliminated) f.fail("eliminated", "unknown elimination reason " + elim.dump() + " (docs/criteria.md)");
  } else if (!elim.is_null()) {
    f.fail("eliminated", "expected null or a reason, got " + elim.dump());
  }
  const json& crit = f.get(r, "criteria", "criteria");
  if (!crit.is_object()) f.fail("criteria", "expected an object of normalised scores, got " + crit.dump());
  for (int i = 0; i < kCriterionCount; ++i) {
    const std::string name = kCriterionNames[static_cast<std::size_t>(i)];
    const double v = f.number(crit, name, "criteria." + name, std::nullopt);
    if (!(v >= 0.0 && v <= 1.0)) f.fail("criteria." + name, "normalised score " + std::to_string(v) + " is not in [0, 1]");
    t.criteria[static_cast<std::size_t>(i)] = v;
  }
  t.score = f.number(r, "score", "score", std::nullopt);
  if (const json* rank = f.find(r, "rank"); rank != nullptr && !rank->is_null()) {
    if (!rank->is_number_integer()) f.fail("rank", "expected null or an integer, got " + rank->dump());
    t.rank = rank->get<int>();
  }
  if (const json* lift = f.find(r, "lift"); lift != nullptr && !lift->is_null()) {
    if (!lift->is_object()) f.fail("lift", "expected null or an object, got " + lift->dump());
    LiftRecord l;
    l.success = f.boolean(*lift, "success", "lift.success", std::nullopt);
    if (const json* fail = f.find(*lift, "failure"); fail != nullptr && fail->is_string()) {
      l.failure = lift_failure_from_name(fail->get<std::string>());
      if (!l.failure) f.fail("lift.failure", "unknown lift failure " + fail->dump() + " (docs/physics.md)");
    }
    l.score = f.number(*lift, "score", "lift.score", std::nullopt);
    if (!(l.score >= 0.0 && l.score <= 1.0)) f.fail("lift.score", "lift score " + std::to_string(l.score) + " is not in [0, 1]");
    l.slip_mm = f.number(*lift, "slip_mm", "lift.slip_mm", 0.0, NAN);
    l.tilt_deg = f.number(*lift, "tilt_deg", "lift.tilt_deg", 0.0, NAN);
    l.disturbance_mm = f.number(*lift, "disturbance_mm", "lift.disturbance_mm", 0.0, NAN);
    l.min_contacts = static_cast<int>(f.number(*lift, "min_contacts", "lift.min_contacts", 0.0));
    t.lift = l;
  }
  return t;
}

}  // namespace

void append_results(std::istream& in, const fs::path& name, ResultRows& rows, std::ostream& warn) {
  std::set<std::string> keys;
  for (const TrialRow& t : rows.trials) keys.insert(t.key);
  for (const JsonLine& item : read_json_lines(in, name, warn)) {
    const json& row = item.value;
    const int line = item.line;
    const Fields f(row, name, line);
    const std::string type = f.string(row, "type", "type");
    if (type == "trial") {
      TrialRow t = parse_trial(f, name.string() + ":" + std::to_string(line));
      if (!keys.insert(t.key).second) {
        ++rows.duplicates;
        continue;
      }
      rows.trials.push_back(std::move(t));
    } else if (type == "scene") {
      SceneRecord s;
      s.scene = f.id(row, "scene", "scene");
      if (rows.scenes.count(s.scene) != 0) continue;
      if (const json* o = f.find(row, "overlay"); o != nullptr && o->is_string()) {
        const fs::path p = o->get<std::string>();
        s.overlay = p.is_absolute() ? p : name.parent_path() / p;
      }
      rows.scenes.emplace(s.scene, std::move(s));
    }
  }
}

void finish_results(ResultRows& rows) {
  std::sort(rows.trials.begin(), rows.trials.end(), [](const TrialRow& a, const TrialRow& b) {
    return std::tie(a.scene, a.candidate, a.gripper, a.key) < std::tie(b.scene, b.candidate, b.gripper, b.key);
  });
}

ResultRows read_results(const std::vector<fs::path>& files, std::ostream& warn) {
  ResultRows rows;
  for (const fs::path& file : files) {
    if (!fs::is_regular_file(file)) throw InputError(file, 0, "", "cannot open file");
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(file, 0, "", "cannot open file");
    append_results(in, file, rows, warn);
  }
  finish_results(rows);
  return rows;
}

}  // namespace graspcell
