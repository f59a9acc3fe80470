#pragma once
/// `graspcell experiment`: many scenes through the whole loop, the chosen
/// candidates of each executed as lift trials, one results.jsonl row per
/// trial (docs/experiments.md, docs/outputs.md "results.jsonl").
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/seeds.hpp"
#include "loop/loop.hpp"

namespace graspcell {

/// Seeded generated scenes of an experiment (`generated:`). Scene k of the
/// index range gets GenerateOptions with a seed derived from (experiment
/// seed, k), an object count drawn from [objects_min, objects_max] and
/// pile = (a draw < pile_fraction), all deterministic in (experiment seed, k).
struct GeneratedScenes {
  std::uint64_t first = 0;   ///< first generation index (`seeds: [first, last]`, or 0 with `count`)
  std::uint64_t count = 0;   ///< number of scenes: indices first .. first + count - 1
  int objects_min = 1;       ///< objects per scene, drawn uniformly from [objects_min, objects_max], >= 1
  int objects_max = 1;
  double pile_fraction = 0.0;    ///< [0, 1]: probability that a scene is a pile (else objects placed apart)
  double bagged_fraction = 0.0;  ///< [0, 1]: share of each scene's objects wrapped in a bag (GenerateOptions)
  std::vector<std::string> kinds;  ///< generator kinds drawn from (empty: all, generator_kinds())
  std::vector<std::filesystem::path> mesh_dirs;  ///< absolute; each scene draws one uniformly (empty: no meshes)
  double mesh_fraction = 1.0;    ///< [0, 1]: with mesh_dirs, share of a scene's objects that are meshes
  /// Only meshes of these names (folder name or file stem, mesh_names_in) are
  /// drawn from whichever mesh directory a scene uses (empty: every mesh).
  std::vector<std::string> mesh_names;
  bool projector = false;        ///< light every scene with the active-stereo projector (GenerateOptions)
  double focal_length = 925.0;   ///< px, every scene's rig (GenerateOptions::focal_length)
  double baseline = 0.06;        ///< m, every scene's stereo baseline (GenerateOptions::baseline)
  double scale_min = 1.0;        ///< `scale: [min, max]`: procedural objects' size factor (GenerateOptions::scale_min)
  double scale_max = 1.0;
  double thin_fraction = 0.0;    ///< [0, 1]: share of procedural objects drawn thin (GenerateOptions::thin_fraction)
};

/// A whole experiment file, validated; every path absolute.
struct ExperimentSpec {
  std::filesystem::path file;     ///< the experiment file
  std::string name;               ///< default: the file's stem
  std::uint64_t seed = 0;         ///< generated scenes' seeds and the samples derive from it
  std::vector<std::filesystem::path> scenes;  ///< scene files, in order (relative to the experiment file)
  std::vector<bool> scene_piles;  ///< per scene file: `pile` of its rows (`{file: F, pile: true}`; default false)
  std::optional<GeneratedScenes> generated;
  std::vector<std::filesystem::path> grippers;  ///< override every scene's grippers (empty: each scene's own)
  std::filesystem::path weights;   ///< criteria weights file (default scenes/config/weights.yaml)
  std::filesystem::path protocol;  ///< lift protocol file (default scenes/config/lift_protocol.yaml)
  std::optional<std::filesystem::path> ranker;  ///< success model that ranks instead of the weights (--ranker), if any
  ExecuteSelection execute;
  /// Render ground truth too and give each scene row `sensing`: the depth
  /// error and segmentation against it, as `graspcell sense` reports them.
  bool sensing_truth = false;
};

/// Limits of an experiment file (docs/experiments.md).
struct ExperimentLimits {
  static constexpr std::uint64_t max_scenes = 1000000;
  static constexpr int max_selection = 10000;  ///< top + sample
  /// Draws of a generated scene (scene_draw_seed) before its scene row gets
  /// the last draw's error: a draw is taken again when its objects do not fit
  /// apart or its settle loses one (docs/experiments.md, "Redrawn scenes").
  static constexpr int max_scene_draws = 10;
};

/// Command-line replacements for parts of an experiment file.
struct ExperimentOverrides {
  std::optional<std::filesystem::path> mesh_dir;  ///< replaces every generated.mesh_dirs entry
  std::optional<std::filesystem::path> protocol;  ///< replaces `protocol:` (its value is then not read)
  std::optional<std::filesystem::path> weights;   ///< replaces `weights:` (its value is then not read)
  std::optional<std::filesystem::path> ranker;    ///< a success model to rank by (ExperimentSpec::ranker)
};

/// Loads and validates an experiment file: every scene file is loaded, the
/// weights, protocol and grippers too, generator kinds and mesh directories
/// checked. `${VAR}` in a path expands to the environment variable (an unset
/// one is an error). Overridden parts are taken from `overrides` and the
/// file's own entries for them are not read. Throws InputError(FILE, LINE,
/// KEY, ...).
ExperimentSpec load_experiment(const std::filesystem::path& file, const ExperimentOverrides& overrides = {});

/// The spec as JSON (recorded in DIR/experiment.json; a resume must match it).
nlohmann::json spec_to_json(const ExperimentSpec& spec);

/// One scene of an experiment, in experiment order (scene files, then
/// generated indices).
struct SceneJob {
  int index = 0;            ///< position j in experiment order (shard: j % N == i)
  std::string id;           ///< scene id: a scene file's stem, or "gen-" + 6-digit generation index
  std::uint64_t seed = 0;   ///< generated: the scene seed (derive_seed(experiment seed, k) >> 11); files: 0 until loaded
  std::filesystem::path file;  ///< the scene file (generated: DIR/scenes/<id>.yaml, written by the run)
  bool generated = false;
  std::uint64_t generation_index = 0;
  int objects = 0;          ///< generated: drawn object count
  bool pile = false;        ///< generated: drawn pile flag; files: the experiment's `pile` for the file
  std::filesystem::path mesh_dir;  ///< generated: drawn mesh directory (empty: none)
};

/// The seed generate_scene_yaml gets for draw `draw` (0-based, below
/// ExperimentLimits::max_scene_draws) of a generated scene of seed
/// `scene_seed`: `scene_seed` itself for draw 0 (the scene as first drawn),
/// else derive_seed(derive_seed(scene_seed, 4), draw) >> 11 (stream 4 of the
/// scene seed; 1-3 draw its object count, pile flag and mesh folder).
std::uint64_t scene_draw_seed(std::uint64_t scene_seed, int draw);

/// The scene file text of draw `draw` of the generated scene `job` of
/// `spec`, as `graspcell experiment` writes DIR/scenes/<id>.yaml for that
/// draw: generate_scene_yaml with the seed scene_draw_seed(job.seed, draw),
/// the job's drawn object count, pile flag and mesh folder, and the spec's
/// generated settings and grippers. Throws LayoutDoesNotFit
/// (scenegen/generate.hpp) when that draw's objects do not fit apart.
std::string generated_scene_yaml(const ExperimentSpec& spec, const SceneJob& job, int draw);

/// True for the errors of a draw that an experiment draws again (at most
/// ExperimentLimits::max_scene_draws draws): LayoutDoesNotFit, and
/// LostObjectsError from its settle.
bool is_redrawn(const InputError& error);

/// Every scene of the experiment, ids unique. Scene files keep their own
/// seed (filled in when run). Generated files go to `out_dir`/scenes/.
std::vector<SceneJob> experiment_scenes(const ExperimentSpec& spec, const std::filesystem::path& out_dir);


/// What `graspcell experiment EXP --out DIR` was asked to do.
struct ExperimentRequest {
  std::filesystem::path experiment;
  std::filesystem::path out;
  int jobs = 1;               ///< scene worker threads, >= 1 (rows never depend on it)
  int shard_index = 0;        ///< --shard i/N: scenes j with j % N == i
  int shard_count = 1;
  bool resume = false;        ///< continue the run in `out`: finished scenes are kept, the rest run
  bool timing = true;         ///< false: no "wall_ms" / "timing_ms" fields (byte-comparable rows)
  std::optional<std::filesystem::path> mesh_dir;  ///< --mesh-dir: replaces the experiment's mesh_dirs
  std::optional<std::filesystem::path> protocol;  ///< --protocol: replaces the experiment's lift protocol file
  std::optional<std::filesystem::path> weights;   ///< --weights: replaces the experiment's weights file
  std::optional<std::filesystem::path> ranker;    ///< --ranker: rank by this success model instead of the weights
  std::optional<int> progress_tty;  ///< force the progress style (1 bar, 0 lines); default: isatty(stderr)
  /// Stop token: once it holds a non-zero value (the number of the signal
  /// that asked, e.g. SIGINT), scenes not yet started are left for --resume.
  /// Null: run to the end. The caller owns it (e.g. a signal handler sets it).
  const std::atomic<int>* stop_signal = nullptr;
};

/// Runs the experiment. Progress goes to `log`, the result line to `out`.
/// Returns the exit status: 0 done, 130 interrupted (request.stop_signal set:
/// finished scenes kept, resume to finish), 1 if a scene failed (its scene row holds
/// the error). Throws InputError on bad input, before anything is written.
int run_experiment(const ExperimentRequest& request, std::ostream& out, std::ostream& log);

/// `graspcell merge DIR... --out DIR`: the results.jsonl rows of every input
/// directory, rows of scenes without their scene row dropped, identical
/// duplicates (timing fields aside) dropped, conflicting ones an InputError;
/// written sorted (sort_rows) to `out`/results.jsonl with an experiment.json.
void merge_results(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& out,
                   std::ostream& log);

/// One results.jsonl row with its source line (1-based).
struct StoredRow {
  nlohmann::json row;
  int line = 0;
};

/// Reads a results.jsonl (read_json_lines, io/io.hpp). A last line without
/// its newline (a write cut by a kill) is dropped with a warning to `warn`
/// naming file and line; any other unparsable line is an InputError. Returns
/// no rows if the file does not exist. `truncated` is set if a line was dropped.
std::vector<StoredRow> read_result_rows(const std::filesystem::path& file, std::ostream& warn,
                                        bool* truncated = nullptr);

/// Keeps the rows of scenes whose scene row is present (a scene's rows are
/// written as one block ending with its scene row).
std::vector<StoredRow> complete_scenes(std::vector<StoredRow> rows, int* dropped = nullptr);

/// Sorts rows by scene id, then the scene row, then gripper, then candidate
/// id (numerically).
void sort_rows(std::vector<nlohmann::json>& rows);

/// A row without its timing fields ("timing_ms", "lift.wall_ms").
nlohmann::json without_timing(nlohmann::json row);

}  // namespace graspcell
