#pragma once
/// Calibration of the criteria weights against lift trials (docs/calibration.md):
/// results.jsonl rows -> per-scene choice sets -> top-1 expected success of a
/// weighting (a row's robust verdict p_success, else its single trial's 1 or 0)
/// -> weights fitted by scene-wise cross-validation, with the hand weights, a
/// random candidate and the oracle as references and Spearman's rho of rank
/// score vs lift (p_success, else lift score) as the paper's "reality check" figure.
/// Pure functions on plain structs; only read_results touches files.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iostream>
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/params.hpp"
#include "core/stats.hpp"
#include "rank/success_model.hpp"
#include "records/results.hpp"

namespace graspcell {

/// The weighted criteria, in CriterionWeights order.
inline constexpr int kCriterionCount = 11;
/// Their names: the keys of a row's "criteria" and of `weights:` in a weights file.
extern const std::array<const char*, kCriterionCount> kCriterionNames;
/// One value per weighted criterion, in kCriterionNames order.
using CriterionVector = std::array<double, kCriterionCount>;

CriterionVector to_vector(const CriterionWeights& weights);
CriterionWeights to_weights(const CriterionVector& values);
/// Normalised scores from a row's criteria (kCriterionNames order).
CriteriaScores to_scores(const CriterionVector& criteria);
/// The index of criterion `name` in kCriterionNames, or -1.
int criterion_index(const std::string& name);

/// One candidate row ("type": "trial") of results.jsonl (docs/calibration.md):
/// what calibration reads of its TrialRecord (records/results.hpp).
struct TrialRow {
  std::string key;            ///< "<scene>/<gripper>/<candidate>", unique
  std::string scene;          ///< scene id
  std::string gripper;        ///< gripper name
  int candidate = 0;          ///< candidate id within the scene's plan
  std::string candidate_kind; ///< "top" or "side"
  std::string selection;      ///< why it was executed: "top" or "sample" ("" if absent)
  std::string object;         ///< object id (as text)
  std::string object_kind;    ///< box, cylinder, ..., mesh
  bool pile = false, bagged = false;
  std::optional<Elimination> eliminated;  ///< null or the planner's reason
  CriterionVector criteria{};  ///< normalised scores in [0, 1] (null read as 0)
  double score = 0.0;          ///< weighted score under the experiment's weights
  std::optional<int> rank;     ///< 1-based among the scene's accepted candidates
  std::optional<LiftRecord> lift;  ///< absent or null: not executed (records/results.hpp)
  std::optional<VerdictRecord> verdict;  ///< the robust verdict; absent or null: single trial only
  std::string origin;          ///< "FILE:LINE" of the row, for messages
};

/// A verdict lifts when its p_success is at least this (VerdictParams'
/// threshold, 0.5): the robust counterpart of one trial's `success`.
inline constexpr double kVerdictThreshold = VerdictParams{}.threshold;

/// An executed row's expected success in [0, 1], calibration's target: its
/// verdict's p_success, else 1 or 0 from its single trial's lift.success.
double expected_success(const TrialRow& row);

/// An executed row's lift figure that Spearman's rho ranks the scores
/// against, in [0, 1]: its verdict's p_success, else its single trial's lift score.
double lift_measure(const TrialRow& row);

/// A scene row ("type": "scene", a SceneRecord): what the report's gallery needs.
struct SceneRow {
  std::string scene;
  std::optional<std::filesystem::path> overlay;  ///< overlay image, resolved against the results file's folder
};

/// Rows of one or more results files, deduplicated by key (the first wins),
/// trials sorted by (scene, candidate, gripper).
struct ResultRows {
  std::vector<TrialRow> trials;
  std::map<std::string, SceneRow> scenes;
  int duplicates = 0;  ///< rows dropped because their key was already read
};

/// Reads results files (JSON Lines, read_json_lines in io/io.hpp: blank lines
/// skipped; a last line cut short by a kill dropped with a warning to `warn`;
/// rows of other types ignored). Throws InputError "FILE:LINE: KEY: message"
/// on an unreadable file, a malformed line, or a missing or mistyped field.
ResultRows read_results(const std::vector<std::filesystem::path>& files, std::ostream& warn = std::cerr);

/// As read_results, for one stream named `name` (relative overlay paths
/// resolve against name's folder), appending to `rows` (not yet sorted: call
/// finish_results).
void append_results(std::istream& in, const std::filesystem::path& name, ResultRows& rows,
                    std::ostream& warn = std::cerr);
/// Sorts the trials (see ResultRows).
void finish_results(ResultRows& rows);

/// A choice problem: one scene's candidates that can be chosen (executed and
/// not eliminated), possibly restricted to one gripper or object kind. `rows`
/// index ResultRows::trials in tie order (candidate id, then gripper).
struct Group {
  int scene = 0;  ///< index into Dataset::scenes
  std::vector<int> rows;
};

/// The choice problems of a row set.
struct Dataset {
  std::vector<std::string> scenes;  ///< ids of scenes with at least one choosable candidate, sorted
  std::vector<Group> groups;        ///< one per scene, same order
  int scenes_without_choice = 0;    ///< scenes whose candidates were all eliminated or not executed
};

/// Builds the per-scene groups of the rows accepted by `keep` (all rows when
/// empty); scenes left without a choosable row are counted, not grouped.
Dataset make_dataset(const std::vector<TrialRow>& rows, const std::function<bool(const TrialRow&)>& keep = {});

/// Scores every row with weighted_score (plan/plan.hpp) of its criteria.
std::vector<double> score_rows(const std::vector<TrialRow>& rows, const CriterionWeights& weights);

/// The chosen row of a group: the highest score, ties to the first in tie order.
int choose(const Group& group, const std::vector<double>& row_scores);

/// Per group: the expected_success of its chosen row (1 or 0 without verdicts).
std::vector<double> top1_per_group(const std::vector<Group>& groups, const std::vector<TrialRow>& rows,
                                   const std::vector<double>& row_scores);
/// Per group: the exact expected success of a uniformly random choosable row
/// (the mean expected_success of its rows).
std::vector<double> random_per_group(const std::vector<Group>& groups, const std::vector<TrialRow>& rows);
/// Per group: the best expected_success of its choosable rows (without
/// verdicts: 1 if any succeeded).
std::vector<double> oracle_per_group(const std::vector<Group>& groups, const std::vector<TrialRow>& rows);

/// Spearman's rank correlation (average ranks for ties) of x and y; NaN when
/// fewer than two pairs or either is constant.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

/// Deterministic fold of each scene id: scenes ordered by a 64-bit hash of
/// (seed, id), then dealt round-robin into `folds` folds.
std::vector<int> assign_folds(const std::vector<std::string>& scenes, int folds, std::uint64_t seed);

/// The weight search (docs/calibration.md, Method).
struct FitOptions {
  double temperature = 0.02;       ///< softmax temperature of the smoothed top-1, in score units ([0, 1])
  int ranking_iterations = 300;    ///< projected-gradient steps of the listwise logistic start
  double ranking_step = 1.0;       ///< its step size
  double ranking_l2 = 1e-2;        ///< its L2 penalty (bounds the scale when candidates separate)
  double initial_step = 0.5;       ///< first pattern-search step on the simplex
  double final_step = 1.0 / 256.0; ///< the search halves the step down to this
  double quantum = 0.001;          ///< fitted weights are divided by their largest and rounded to this
  int inner_folds = 5;             ///< inner cross-validation that picks the method (>= 2)
  /// Per criterion (kCriterionNames order): may the fit weight it? A
  /// criterion that may not has weight 0 in the listwise and search methods
  /// (the listwise fit keeps it 0, the search starts without it and never
  /// moves weight onto it); the hand method is the hand weights as given.
  std::array<bool, kCriterionCount> free = all_free();
  static std::array<bool, kCriterionCount> all_free() {
    std::array<bool, kCriterionCount> a{};
    a.fill(true);
    return a;
  }
};

/// The candidate methods, simplest first: the hand weights unchanged, the
/// listwise logistic fit alone, and that refined by the pattern search.
enum class FitMethod { Hand, Listwise, Search };
const char* fit_method_name(FitMethod method);

/// What fit() chose and why.
struct FitResult {
  CriterionWeights weights;
  FitMethod method = FitMethod::Hand;
  std::array<double, 3> inner_top1{};  ///< inner-cross-validated top-1 (mean expected success) of each method, FitMethod order
};

/// Picks the method with the best inner-cross-validated top-1 (of expected
/// success) on `groups` (ties to the simpler) and fits it on all of them. Hand
/// weights when no group's rows differ in expected success.
FitResult fit(const std::vector<TrialRow>& rows, const std::vector<Group>& groups, const CriterionWeights& hand,
              const FitOptions& options);

/// fit(...).weights.
CriterionWeights fit_weights(const std::vector<TrialRow>& rows, const std::vector<Group>& groups,
                             const CriterionWeights& hand, const FitOptions& options);

/// A figure with its 95 % interval; NaN (JSON null) when undefined.
struct Interval {
  double value = 0.0, lo = 0.0, hi = 0.0;
  int n = 0;  ///< groups (scenes) or rows it is computed over
};

/// The figures of one set of choice problems.
struct Figures {
  int scenes = 0;
  int rows = 0;  ///< choosable rows
  Interval top1_hand, top1_calibrated, top1_random, top1_oracle;
  Interval gain;  ///< top1_calibrated - top1_hand, paired
  Interval spearman_rho, spearman_rho_within_scene;                        ///< hand scores vs lift score
  Interval spearman_rho_calibrated, spearman_rho_calibrated_within_scene;  ///< held-out calibrated scores
};

/// Bootstrap over groups (percentile intervals).
struct CalibrationOptions {
  int folds = 5;
  std::uint64_t seed = 1;
  int bootstrap = 1000;  ///< resamples of the scenes for every interval
  FitOptions fit;
  bool success_models = true;  ///< also fit and cross-validate the success models (Calibration::ranker)
  SuccessModelParams model;    ///< how they are fitted
  /// A success model to score fixed (never refitted) on these rows, e.g. one
  /// fitted on the calibration experiment, scored on validation (Calibration::fixed_model).
  std::optional<SuccessModel> fixed_model;
};

/// One bin of a reliability diagram: rows whose predicted success lies in [lo, hi).
struct ReliabilityBin {
  double lo = 0.0, hi = 0.0;
  int rows = 0;
  double predicted = NAN;  ///< mean prediction of its rows
  double observed = NAN;   ///< mean expected_success of its rows
};

/// A success model's figures, every row predicted by the model fitted
/// without its scene's fold (held out), over the choosable rows.
struct ModelFigures {
  Interval top1;  ///< mean expected success of each scene's highest predicted row
  Interval gain;  ///< top1 - hand weights' top-1, paired by scene
  Interval spearman_rho_within_scene;  ///< predictions vs lift_measure, mean over scenes
  double brier = NAN;  ///< mean (prediction - expected_success)^2
  std::vector<ReliabilityBin> reliability;  ///< ten bins of width 0.1
};

/// The fitted ranker (docs/calibration.md, "Fitted ranker"): in each outer
/// fold, the inner cross-validation of the training scenes (the folds fit()
/// uses) picks the weighted sum (fit()'s best method) or a success model, by
/// top-1; that choice, fitted on the training scenes, ranks the held-out fold.
struct RankerCalibration {
  std::map<std::string, ModelFigures> models;  ///< "logistic", "forest": each model held out, without the choice
  Figures chosen;                  ///< the per-fold choice held out: top1_calibrated is its top-1, gain against hand
  std::vector<std::string> fold_choice;  ///< per outer fold: "weights", "logistic" or "forest"
  std::string choice;              ///< the same choice on all scenes
  std::map<std::string, double> inner_top1;  ///< on all scenes: each one's inner-cross-validated top-1
  /// The success model of the best inner top-1 of the two, fitted on every
  /// choosable row (what --ranker-out writes, whether or not it beat the
  /// weights); none when the rows hold one outcome only.
  std::optional<SuccessModel> model;
};

/// The outcome of calibrate().
struct Calibration {
  CriterionWeights hand, calibrated;          ///< calibrated: fitted on all scenes
  FitResult final_fit;                        ///< how `calibrated` was chosen
  std::vector<CriterionWeights> fold_weights; ///< fold k: fitted without fold k's scenes
  std::vector<FitResult> fold_fits;
  std::vector<int> fold_scenes;               ///< scenes per fold
  int trial_rows = 0, executed_rows = 0, scenes_without_choice = 0, duplicates = 0;
  int verdict_rows = 0;  ///< executed rows with a robust verdict (their target is p_success)
  Figures all;
  std::map<std::string, Figures> by_object_kind, by_gripper;
  std::optional<RankerCalibration> ranker;  ///< with options.success_models
  std::optional<ModelFigures> fixed_model;  ///< options.fixed_model's figures: its top-1, gain over the hand weights, Brier
  CalibrationOptions options;
};

/// Cross-validated calibration (docs/calibration.md). Throws InputError
/// (file "calibrate") if fewer than two scenes have a choosable candidate.
Calibration calibrate(const ResultRows& rows, const CriterionWeights& hand, const CalibrationOptions& options);

/// The success target calibration used: "p_success" when every executed row
/// has a verdict, "single trial" when none has, "mixed" otherwise (each row's
/// own: see expected_success).
std::string calibration_target(const Calibration& calibration);

/// calibration.json (docs/calibration.md, Outputs).
nlohmann::json calibration_to_json(const Calibration& calibration);

/// Trials of one class in compare_runs: executed in both runs, planned alike.
/// The single trials (`lift`) of all of them, and the robust verdicts of
/// those with a verdict in both runs.
struct AgreementCounts {
  int trials = 0;
  int same_success = 0;          ///< single trials: both lifted or both failed
  int lifted_a = 0, lifted_b = 0;
  int verdicts = 0;              ///< of `trials`, those with a verdict in both runs
  int same_verdict = 0;          ///< both verdicts lift (p_success >= kVerdictThreshold) or both do not
  int verdict_lifted_a = 0, verdict_lifted_b = 0;
  double abs_p_success_difference = 0.0;  ///< sum of |p_success A - p_success B| over `verdicts`
};

/// How two runs of the same experiment agree trial by trial, e.g. under two
/// lift protocols (docs/physics.md, "Protocol convergence"). Rows are matched
/// by key; a matched row counts if it was executed in both runs and planned
/// alike (equal criteria: a key whose criteria differ names another grasp,
/// e.g. after a different settle, and is counted in `mismatched` only).
struct Agreement {
  AgreementCounts all;
  /// Of all: each scene's chosen grasp (rank 1, the planner's best), the
  /// trial behind the experiment's top-1 success.
  AgreementCounts chosen;
  Interval same_success;        ///< share of all.trials, Wilson 95 % (n = trials)
  /// Share of all.verdicts whose robust verdicts agree, Wilson 95 % (n =
  /// verdicts); NaN when no compared trial has a verdict in both runs.
  Interval same_verdict;
  double mean_abs_p_success_difference = 0.0;  ///< mean |p_success A - B| over all.verdicts (NaN: none)
  int only_a = 0, only_b = 0;   ///< executed in one run, absent or not executed in the other
  int mismatched = 0;
  double mean_abs_score_difference = 0.0;  ///< mean |lift score A - B| over all.trials
  /// trials by outcome in A, then outcome in B: "success" or the failure.
  std::map<std::string, std::map<std::string, int>> outcomes;
  std::map<std::string, AgreementCounts> by_gripper, by_object_kind;
};

/// Trial-by-trial agreement of runs `a` and `b`. Throws InputError (key
/// "trials") if they have no trial in common.
Agreement compare_runs(const ResultRows& a, const ResultRows& b);

/// The JSON form of an Agreement (docs/experiments.md, "Comparing two runs").
nlohmann::json agreement_to_json(const Agreement& agreement);

}  // namespace graspcell
