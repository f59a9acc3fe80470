#pragma once
/// A success model (docs/calibration.md, "Fitted ranker"): the probability
/// that a candidate lifts, predicted from its normalised criterion scores and
/// its grasp kind by a model fitted on lift trials, the alternative to
/// ranking by the weighted sum of the scores: a logistic regression, or a
/// regression forest (OpenCV's ml module).
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "plan/plan.hpp"

namespace graspcell {

/// What a success model reads of a candidate: its eleven normalised scores
/// (CriteriaScores' field order, each in [0, 1]) and 1 for a side grasp, 0
/// for a top grasp.
inline constexpr int kSuccessFeatureCount = 12;
using SuccessFeatures = std::array<double, kSuccessFeatureCount>;

/// The features' names: the criteria's (as in a weights file) and "side".
extern const std::array<const char*, kSuccessFeatureCount> kSuccessFeatureNames;

/// A candidate's features.
SuccessFeatures success_features(const CriteriaScores& scores, GraspKind kind);

/// The model families graspcell fits.
enum class SuccessModelKind {
  Logistic,  ///< "logistic": logistic regression of the success rate (L2 penalty, fitted by Newton's method)
  Forest,    ///< "forest": a regression forest of the success rate (cv::ml::RTrees)
};
/// "logistic" or "forest".
const char* success_model_name(SuccessModelKind kind);

/// How a model is fitted. Deterministic: the forest's random feature
/// choice is seeded by `seed`.
struct SuccessModelParams {
  /// logistic: L2 penalty lambda on the feature coefficients (not the
  /// intercept): the fit minimises the summed log loss + lambda / 2 |w|^2, >= 0
  double logistic_l2 = 1.0;
  int forest_trees = 100;          ///< forest: trees, >= 1
  int forest_depth = 6;            ///< forest: depth at most, >= 1
  int forest_min_samples = 10;     ///< forest: rows per node at least to split it, >= 2
  int forest_active_features = 4;  ///< forest: features drawn at each split, in [1, kSuccessFeatureCount]
  std::uint64_t seed = 1;          ///< forest: seed of OpenCV's RNG while it trains
};

/// A fitted success model; copies share the (immutable) fitted model.
/// predict() may be called from several threads at once.
class SuccessModel {
 public:
  /// Fits a model of `kind` to `targets` (expected success in [0, 1], one per
  /// row of `features`). Throws std::invalid_argument if the sizes differ,
  /// there are fewer than two rows, or every target is the same.
  static SuccessModel fit(SuccessModelKind kind, const std::vector<SuccessFeatures>& features,
                          const std::vector<double>& targets, const SuccessModelParams& params);
  /// Reads a file save() wrote. Throws InputError(file, 0, key, ...) if it
  /// cannot be read, is not a graspcell success model, or names other features.
  static SuccessModel load(const std::filesystem::path& file);
  /// Writes the model (OpenCV FileStorage YAML, with its kind and feature
  /// names) to `file` through a temporary file and a rename.
  void save(const std::filesystem::path& file) const;

  /// Predicted probability of a lift, in [0, 1].
  double predict(const SuccessFeatures& features) const;
  SuccessModelKind kind() const;

 private:
  struct Impl;
  explicit SuccessModel(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

/// Ranks a plan by `model` instead of the weighted sum: every candidate that
/// was fully evaluated (not Candidate::bound) gets score = model.predict(its
/// features), and best, best_per_gripper and best_per_object become the
/// accepted candidates of highest predicted success (ties to the lower id).
/// Eliminations stay as planned. The plan must be exhaustive (no pruning:
/// pruning bounds the weighted sum, not the model) with wrench_quality
/// computed wherever it is used (complete_wrench_quality). Throws
/// std::invalid_argument if a candidate was pruned.
void rank_by_model(PlanResult& plan, const SuccessModel& model);

}  // namespace graspcell
