#pragma once
/// The rows of results.jsonl (docs/outputs.md, "results.jsonl"): one struct
/// per row type and its JSON form, written by `graspcell experiment` and read
/// by `graspcell calibrate`, `compare` and `report`. Writers fill the struct
/// and call to_json; readers call *_from_json, which throw InputError naming
/// the file, the line (the JSON Lines row number) and the field.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "physics/physics.hpp"
#include "physics/verdict.hpp"
#include "plan/plan.hpp"

namespace graspcell {

/// Where a record is read from, for messages: a file and a 1-based line (0
/// for a whole-file JSON document).
struct RecordSource {
  std::filesystem::path file;
  int line = 0;
};

/// A results.jsonl row's "type" ("trial", "scene"; readers ignore others).
/// Throws InputError if it is missing or not a string.
std::string row_type(const nlohmann::json& row, const RecordSource& source);

/// A lift trial's outcome as rows and trial files write it: every LiftOutcome
/// field; `wall_ms` only when the run records timing.
struct LiftRecord {
  bool success = false;
  std::optional<LiftFailure> failure;  ///< null on success, else the reason (LiftOutcome::failure)
  int object = -1;                     ///< scene object held (or nearest the grasp), -1 if none
  double lift_height = 0.0;            ///< m the object rose
  double slip_mm = 0.0;                ///< mm (NaN when read as null)
  double tilt_deg = 0.0;               ///< deg (NaN when read as null)
  int min_contacts = 0;                ///< fewest finger-object contacts during lift, hold and shake
  double disturbance_mm = 0.0;         ///< mm, largest displacement of another object (NaN when read as null)
  double score = 0.0;                  ///< lift stability, [0, 1]
  double sim_s = 0.0;                  ///< simulated time (s)
  std::optional<double> wall_ms;       ///< wall-clock time (ms); absent with --no-timing
  std::optional<Instability> instability;  ///< an unstable simulation's phase, bodies and condition
  int refinements = 0;                     ///< runs again at finer steps after an unstable one (LiftOutcome::refinements)
  std::optional<Instability> refined_from; ///< the first run's instability, when refinements > 0
};

/// The record of `outcome`; wall_ms kept only if `timing`.
LiftRecord lift_record(const LiftOutcome& outcome, bool timing);
nlohmann::json to_json(const LiftRecord& lift);
/// Reads a lift object: `success` and `score` (in [0, 1]) are required; the
/// other fields default as in LiftRecord{} when absent (`key` prefixes field names).
LiftRecord lift_record_from_json(const nlohmann::json& j, const RecordSource& source, const std::string& key);

/// A grasp's robust verdict as rows and trial files write it ("verdict"):
/// LiftVerdict's fields, failures by name; `wall_ms` only with timing.
struct VerdictRecord {
  double p_success = 0.0;         ///< success rate of the perturbed trials, [0, 1]
  double lo = 0.0, hi = 1.0;      ///< its Wilson interval
  int trials = 0;                 ///< perturbed trials run, >= 1
  int successes = 0;
  std::map<std::string, int> failures;  ///< failure name -> trials
  double sim_s = 0.0;             ///< simulated s over the trials
  std::optional<double> wall_ms;  ///< ms over the trials; absent with --no-timing
  std::vector<UnstableTrial> unstable;  ///< the unstable-simulation trials ("unstable"; absent when none)
  int refined = 0;                      ///< trials refined after an unstable run (LiftVerdict::refined)
};

VerdictRecord verdict_record(const LiftVerdict& verdict, bool timing);
nlohmann::json to_json(const VerdictRecord& verdict);
/// Reads a verdict object: p_success (in [0, 1], = successes / trials), trials
/// (1 to 1e6) and successes (in [0, trials]) are required; lo, hi default to
/// the 95 % Wilson interval and must hold p_success within [0, 1]; failure
/// names must be known, their counts in [0, trials] and summing to at most
/// the failed trials; each "unstable" entry names a trial in [0, trials)
/// (`key` prefixes field names).
VerdictRecord verdict_record_from_json(const nlohmann::json& j, const RecordSource& source, const std::string& key);

/// A candidate's raw criteria as written (units as CriteriaValues): null
/// (nullopt) where the value was not computed (Candidate::bound) or is infinite.
struct CriteriaRecord {
  std::optional<bool> collision;
  std::optional<double> clearance, centroid_distance, height, angle_stddev, clearance_deviation;
  std::optional<int> surface_contact;
  std::optional<double> friction_alignment, gravity_torque, wrench_quality, contact_area, grasp_depth;
};

/// The record of a candidate's values; with `bound` (pruning never evaluated
/// it fully) the criteria it lacks are null, and collision unless it eliminated it.
CriteriaRecord criteria_record(const CriteriaValues& values, bool bound);
nlohmann::json to_json(const CriteriaRecord& criteria);
/// Reads raw criteria as shown-only values: one of another type (hand-made
/// rows may hold anything here) reads as null.
CriteriaRecord criteria_record_from_json(const nlohmann::json& j);
/// Normalised criterion scores, each in [0, 1].
nlohmann::json to_json(const CriteriaScores& scores);
/// Reads the scores of object `key`, each in [0, 1]: the paper's seven and
/// the first two extra ones required, the last three (wrench_quality,
/// contact_area, grasp_depth, newer) absent read as 0; null read as 0.
CriteriaScores scores_from_json(const nlohmann::json& j, const RecordSource& source, const std::string& key);

/// One executed candidate of an experiment: a results.jsonl row with
/// "type": "trial" (docs/calibration.md, Input).
struct TrialRecord {
  std::string key;                     ///< "<scene>/<gripper>/<candidate>", unique
  std::string scene;                   ///< scene id
  std::uint64_t seed = 0;              ///< the scene's seed
  std::string scene_file;              ///< as named in the experiment (generated: relative to the output folder)
  bool pile = false;
  std::size_t objects = 0;             ///< objects in the scene
  int object = -1;                     ///< ModelObject::id the candidate grasps
  std::optional<std::string> gt_object;    ///< scene object nearest the grasp centre (null: none)
  std::optional<std::string> object_kind;  ///< its generator: box, cylinder, ..., mesh (null: none)
  bool bagged = false;                 ///< that object is in a bag
  std::string gripper;                 ///< gripper name
  int candidate = 0;                   ///< candidate id within the scene's plan
  std::string candidate_kind;          ///< "top" or "side"
  std::string selection;               ///< why it was executed: "top" or "sample"
  std::optional<Elimination> eliminated;  ///< null, or the planner's reason (Candidate::eliminated)
  CriteriaRecord criteria_raw;
  CriteriaScores criteria;             ///< normalised scores in [0, 1]
  double score = 0.0;                  ///< weighted score under the experiment's weights
  std::optional<int> rank;             ///< 1-based among the scene's accepted candidates
  double opening = 0.0;                ///< m, the grasp's opening before closing
  std::optional<LiftRecord> lift;      ///< null: not executed
  std::optional<VerdictRecord> verdict;  ///< the robust verdict; null: not executed, or single trials only
};

nlohmann::json to_json(const TrialRecord& trial);
/// Reads a trial row. Required: key, scene (a string or an integer id),
/// gripper, candidate, object_kind (null allowed), eliminated, criteria (the
/// eight scores, null read as 0), score; the other fields default as in
/// TrialRecord{} when absent, `lift` also when null. Fields that are only
/// shown (candidate_kind, selection, criteria_raw's values) of another type
/// are ignored, as docs/calibration.md says.
TrialRecord trial_record_from_json(const nlohmann::json& j, const RecordSource& source);

/// A scene's plan in its scene row.
struct ScenePlanRecord {
  std::size_t candidates = 0;  ///< every candidate planned
  std::size_t accepted = 0;    ///< those not eliminated
  std::optional<int> best;     ///< the planner's best candidate id (null: none)
};

/// A scene's executed trials in its scene row.
struct SceneExecutionRecord {
  int executed = 0;                ///< trials run
  int lifted = 0;                  ///< of those, successes
  std::optional<bool> best_lifted; ///< whether the best candidate lifted (null: not executed)
};

/// One scene of an experiment: its results.jsonl row with "type": "scene",
/// written after the scene's trial rows. A scene that failed has `error` and
/// only the fields of the steps it finished (docs/outputs.md).
struct SceneRecord {
  std::string key;                    ///< "<scene>/scene"
  std::string scene;                  ///< scene id
  int index = 0;                      ///< position in experiment order
  bool generated = false;
  std::string scene_file;             ///< as in TrialRecord
  bool pile = false;
  std::uint64_t seed = 0;             ///< the scene's seed (generated: the kept draw's, scene_draw_seed; files: as loaded)
  std::optional<std::string> error;   ///< null, or why the scene failed
  std::optional<std::uint64_t> generation_index;  ///< generated scenes
  std::optional<std::string> mesh_dir;            ///< generated scenes with meshes
  /// Generated scenes: the draws it took, >= 1 (a draw whose objects do not
  /// fit apart, or whose settle loses one, is drawn again); absent for files.
  std::optional<int> draws;
  std::optional<std::size_t> objects;             ///< from here on: once the scene loaded
  std::optional<std::vector<std::string>> object_kinds;  ///< per object, its generator
  std::optional<int> bagged_objects;
  std::optional<std::vector<std::string>> grippers;      ///< gripper names
  std::optional<bool> at_rest;                    ///< once settled
  std::optional<std::size_t> model_objects;       ///< once modelled
  /// With sensing_truth: depth error and segmentation figures
  /// (evaluate/sensing_report.hpp), as those reports give them.
  std::optional<nlohmann::json> sensing;
  std::optional<ScenePlanRecord> plan;            ///< once planned
  std::optional<SceneExecutionRecord> execution;  ///< once executed
  std::optional<std::map<std::string, double>> timing_ms;  ///< stage -> wall ms; absent with --no-timing
  /// An overlay image for the report's gallery, relative to the results
  /// file's folder (hand-made rows; the experiment writes none).
  std::optional<std::string> overlay;
};

nlohmann::json to_json(const SceneRecord& scene);
/// Reads a scene row. Only `scene` (a string or an integer id) is required:
/// the report reads hand-made rows; other fields default as in SceneRecord{}.
SceneRecord scene_record_from_json(const nlohmann::json& j, const RecordSource& source);

}  // namespace graspcell
