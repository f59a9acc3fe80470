#pragma once
/// The files a single-scene run writes besides the stages' outputs
/// (docs/outputs.md): summary.json and trial.json of `graspcell run` (and of
/// render, sense, plan, execute), and trials.jsonl and summary.json of
/// `graspcell execute --grasps`. One struct each; writers fill it and call
/// to_json, readers call *_from_json (InputError naming file, line and field).
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/geometry.hpp"
#include "records/results.hpp"

namespace graspcell {

/// trial.json: the lift trial of the plan's best grasp.
struct RunTrialRecord {
  LiftRecord lift;          ///< written flat, beside `grasp`
  std::optional<int> grasp; ///< the executed candidate id (null: no grasp, not executed)
  std::optional<VerdictRecord> verdict;  ///< the grasp's robust verdict (absent: single trial only)
};

nlohmann::json to_json(const RunTrialRecord& trial);
RunTrialRecord run_trial_record_from_json(const nlohmann::json& j, const RecordSource& source);

/// The surface model in summary.json.
struct ModelSummaryRecord {
  std::optional<std::size_t> points;      ///< points of an external cloud (`plan --cloud` only)
  std::size_t objects = 0;                ///< model objects
  std::optional<std::size_t> extrusions;  ///< all objects' extrusions (not with `--cloud`)
  std::vector<int> surfaces;              ///< per object, its surface count
};

/// The plan in summary.json.
struct PlanSummaryRecord {
  std::size_t candidates = 0;
  std::size_t accepted = 0;  ///< not eliminated
};

/// The lift trial in summary.json.
struct ExecutionSummaryRecord {
  bool success = false;
  std::optional<LiftFailure> failure;  ///< as trial.json's
};

/// summary.json of `graspcell run|render|sense|plan|execute` (and `plan
/// --cloud`): what each stage that ran gave, and its wall time.
struct RunSummaryRecord {
  std::string scene;                      ///< the scene's name
  std::string scene_file;                 ///< absolute
  std::uint64_t seed = 0;                 ///< the scene's seed
  std::optional<std::string> cloud_file;  ///< `plan --cloud`: the cloud, absolute
  std::optional<nlohmann::json> depth_error;   ///< depth_error.json (evaluate/sensing_report.hpp), with ground truth
  std::optional<nlohmann::json> segmentation;  ///< segmentation.json's five overall figures, with ground truth
  std::optional<ModelSummaryRecord> model;
  std::optional<PlanSummaryRecord> plan;  ///< when this run planned
  bool planned = false;                   ///< a plan exists (run or reused): `best` is written
  std::optional<int> best;                ///< the best candidate id (null: none)
  std::optional<ExecutionSummaryRecord> execution;
  std::map<std::string, double> timing_ms;  ///< stage -> wall ms
};

nlohmann::json to_json(const RunSummaryRecord& summary);
RunSummaryRecord run_summary_record_from_json(const nlohmann::json& j, const RecordSource& source);

/// One row of trials.jsonl (`execute --grasps`): a grasp of the grasps file
/// and its lift trial.
struct GraspTrialRecord {
  int index = 0;                  ///< 0-based position in the executed list
  std::string gripper;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< gripper frame G in world, written as "pose"
  double width = 0.0;             ///< m, opening before closing
  std::optional<int> candidate;   ///< candidate id (grasps.json input only; absent for a CSV)
  LiftRecord lift;                ///< written flat, beside the grasp's fields
  std::optional<VerdictRecord> verdict;  ///< the grasp's robust verdict (absent: single trial only)
};

nlohmann::json to_json(const GraspTrialRecord& row);
GraspTrialRecord grasp_trial_record_from_json(const nlohmann::json& j, const RecordSource& source);

/// summary.json of `graspcell execute --grasps`.
struct ExecuteSummaryRecord {
  std::string scene;             ///< the scene's name
  std::string scene_file;        ///< absolute
  std::string grasps_file;       ///< absolute
  bool settled_reused = false;   ///< written as "settled": "reused" (--from) or "settled"
  std::size_t trials = 0;
  int lifted = 0;
  std::optional<double> total_ms;  ///< wall time; absent with --no-timing
  std::optional<int> jobs;         ///< trial threads; absent with --no-timing
};

nlohmann::json to_json(const ExecuteSummaryRecord& summary);
ExecuteSummaryRecord execute_summary_record_from_json(const nlohmann::json& j, const RecordSource& source);

}  // namespace graspcell
