// Reading results.jsonl rows (docs/calibration.md, Input).
#include <algorithm>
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
    "clearance_deviation", "surface_contact", "friction_alignment", "gravity_torque",
    "wrench_quality", "contact_area", "grasp_depth"};

CriterionVector to_vector(const CriterionWeights& w) {
  return {w.clearance, w.centroid_distance, w.height, w.angle_stddev,
          w.clearance_deviation, w.surface_contact, w.friction_alignment, w.gravity_torque,
          w.wrench_quality, w.contact_area, w.grasp_depth};
}

namespace {

/// CriterionWeights or CriteriaScores (the same field names) from a vector in kCriterionNames order.
template <typename PerCriterion>
PerCriterion from_vector(const CriterionVector& v) {
  PerCriterion x;
  x.clearance = v[0];
  x.centroid_distance = v[1];
  x.height = v[2];
  x.angle_stddev = v[3];
  x.clearance_deviation = v[4];
  x.surface_contact = v[5];
  x.friction_alignment = v[6];
  x.gravity_torque = v[7];
  x.wrench_quality = v[8];
  x.contact_area = v[9];
  x.grasp_depth = v[10];
  return x;
}

}  // namespace

CriterionWeights to_weights(const CriterionVector& v) { return from_vector<CriterionWeights>(v); }

CriteriaScores to_scores(const CriterionVector& c) { return from_vector<CriteriaScores>(c); }

int criterion_index(const std::string& name) {
  for (int k = 0; k < kCriterionCount; ++k)
    if (name == kCriterionNames[static_cast<std::size_t>(k)]) return k;
  return -1;
}

namespace {

TrialRow trial_row(const TrialRecord& r, const std::string& origin) {
  TrialRow t;
  t.key = r.key;
  t.scene = r.scene;
  t.gripper = r.gripper;
  t.candidate = r.candidate;
  t.candidate_kind = r.candidate_kind;
  t.selection = r.selection;
  t.object = r.object >= 0 ? std::to_string(r.object) : "";
  t.object_kind = r.object_kind.value_or("unknown");
  t.pile = r.pile;
  t.bagged = r.bagged;
  t.eliminated = r.eliminated;
  const CriteriaScores& s = r.criteria;
  t.criteria = {s.clearance,           s.centroid_distance, s.height,         s.angle_stddev,
                s.clearance_deviation, s.surface_contact,   s.friction_alignment, s.gravity_torque,
                s.wrench_quality,      s.contact_area,      s.grasp_depth};
  t.score = r.score;
  t.rank = r.rank;
  t.lift = r.lift;
  t.verdict = r.verdict;
  t.origin = origin;
  return t;
}

}  // namespace

void append_results(std::istream& in, const fs::path& name, ResultRows& rows, std::ostream& warn) {
  std::set<std::string> keys;
  for (const TrialRow& t : rows.trials) keys.insert(t.key);
  for (const JsonLine& item : read_json_lines(in, name, warn)) {
    const RecordSource source{name, item.line};
    const std::string type = row_type(item.value, source);
    if (type == "trial") {
      TrialRow t = trial_row(trial_record_from_json(item.value, source), name.string() + ":" + std::to_string(item.line));
      if (!keys.insert(t.key).second) {
        ++rows.duplicates;
        continue;
      }
      rows.trials.push_back(std::move(t));
    } else if (type == "scene") {
      const SceneRecord record = scene_record_from_json(item.value, source);
      SceneRow s;
      s.scene = record.scene;
      if (rows.scenes.count(s.scene) != 0) continue;
      if (record.overlay) {
        const fs::path p = *record.overlay;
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
