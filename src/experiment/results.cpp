// results.jsonl: reading (tolerating a write cut by a kill), completeness,
// order, and `graspcell merge` (docs/outputs.md, "results.jsonl").
#include <algorithm>
#include <map>
#include <set>

#include "core/errors.hpp"
#include "experiment/experiment.hpp"
#include "io/io.hpp"

namespace graspcell {
namespace fs = std::filesystem;
using nlohmann::json;

std::vector<StoredRow> read_result_rows(const fs::path& file, std::ostream& warn, bool* truncated) {
  if (truncated) *truncated = false;
  std::vector<StoredRow> rows;
  std::error_code ec;
  if (!fs::exists(file, ec)) return rows;
  // A last write cut short (kill -9, power loss) is dropped: that scene is redone.
  for (JsonLine& item : read_json_lines(file, warn, truncated)) {
    const json& row = item.value;
    if (!row.contains("key") || !row["key"].is_string() || !row.contains("scene") || !row["scene"].is_string() ||
        !row.contains("type"))
      throw InputError(file, item.line, "", "not a results row (a JSON object with key, scene and type)");
    rows.push_back({std::move(item.value), item.line});
  }
  return rows;
}

std::vector<StoredRow> complete_scenes(std::vector<StoredRow> rows, int* dropped) {
  std::set<std::string> done;
  for (const StoredRow& r : rows)
    if (r.row["type"] == "scene") done.insert(r.row["scene"].get<std::string>());
  const auto before = rows.size();
  rows.erase(std::remove_if(rows.begin(), rows.end(),
                            [&](const StoredRow& r) { return !done.count(r.row["scene"].get<std::string>()); }),
             rows.end());
  if (dropped) *dropped = static_cast<int>(before - rows.size());
  return rows;
}

void sort_rows(std::vector<json>& rows) {
  auto key = [](const json& r) {
    const bool scene_row = r.value("type", "") == "scene";
    const std::string gripper = scene_row ? "" : r.value("gripper", "");
    const long candidate = scene_row ? -1 : r.value("candidate", -1L);
    return std::make_tuple(r["scene"].get<std::string>(), !scene_row, gripper, candidate, r["key"].get<std::string>());
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const json& a, const json& b) { return key(a) < key(b); });
}

json without_timing(json row) {
  row.erase("timing_ms");
  if (row.contains("lift") && row["lift"].is_object()) row["lift"].erase("wall_ms");
  return row;
}

void merge_results(const std::vector<fs::path>& inputs, const fs::path& out, std::ostream& log) {
  if (inputs.empty()) throw InputError("", 0, "DIR", "no input directories");
  std::map<std::string, std::pair<json, std::string>> by_key;  // key -> (row, "FILE:LINE")
  std::optional<json> spec;
  fs::path spec_file;
  std::set<std::string> scenes;
  int dropped_total = 0;
  for (const fs::path& dir : inputs) {
    const fs::path file = dir / "results.jsonl";
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw InputError(file, 0, "", "no results.jsonl in this directory");
    const fs::path meta = dir / "experiment.json";
    if (fs::is_regular_file(meta, ec)) {
      const json m = read_json(meta);
      if (!spec) {
        spec = m.value("spec", json());
        spec_file = meta;
      } else if (m.value("spec", json()) != *spec) {
        throw InputError(meta, 0, "spec", "another experiment than " + spec_file.string() + "'s");
      }
    }
    bool truncated = false;
    int dropped = 0;
    std::vector<StoredRow> rows = complete_scenes(read_result_rows(file, log, &truncated), &dropped);
    dropped_total += dropped + (truncated ? 1 : 0);
    if (dropped || truncated)
      log << "merge: " << file.string() << ": " << dropped + (truncated ? 1 : 0)
          << " rows of unfinished scenes left out (finish that run with --resume)\n";
    for (StoredRow& r : rows) {
      const std::string key = r.row["key"].get<std::string>();
      const std::string where = file.string() + ":" + std::to_string(r.line);
      scenes.insert(r.row["scene"].get<std::string>());
      const auto it = by_key.find(key);
      if (it == by_key.end()) {
        by_key.emplace(key, std::make_pair(std::move(r.row), where));
      } else if (without_timing(it->second.first) != without_timing(r.row)) {
        throw InputError(file, r.line, key, "conflicts with the row of the same key at " + it->second.second);
      }
    }
  }
  std::vector<json> rows;
  rows.reserve(by_key.size());
  for (auto& [key, value] : by_key) rows.push_back(std::move(value.first));
  sort_rows(rows);
  std::string text;
  for (const json& r : rows) text += r.dump() + "\n";
  fs::create_directories(out);
  write_text(out / "results.jsonl", text);
  json meta = {{"spec", spec ? *spec : json()}, {"shard", nullptr}, {"merged_from", json::array()}};
  for (const fs::path& dir : inputs) meta["merged_from"].push_back(fs::absolute(dir).string());
  write_json(out / "experiment.json", meta);
  log << "merge: " << rows.size() << " rows of " << scenes.size() << " scenes from " << inputs.size()
      << " directories -> " << (out / "results.jsonl").string() << "\n";
}

}  // namespace graspcell
