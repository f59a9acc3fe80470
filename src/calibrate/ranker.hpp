#pragma once
/// The fitted ranker's cross-validation (docs/calibration.md, "Fitted
/// ranker"), for calibrate(): held-out predictions of each success model and
/// of the per-fold choice between them and the weighted sum.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/calibrate.hpp"

namespace graspcell {

/// Held-out scores per row (NaN for rows outside the groups).
struct HeldOutRanking {
  std::map<std::string, std::vector<double>> model_scores;  ///< "logistic", "forest": predictions
  std::vector<double> chosen_scores;  ///< the fold's choice: its predictions, or the fold's weighted sum
  std::vector<std::string> fold_choice;
  std::string choice;
  std::map<std::string, double> inner_top1;
  std::optional<SuccessModel> model;
};

/// `fold[i]` is the outer fold of data.groups[i]; fold_fits[k] and
/// fold_scores[k] (score_rows of its weights) were fitted without fold k,
/// final_fit on all groups; `hand` the hand weights.
HeldOutRanking rank_held_out(const std::vector<TrialRow>& rows, const Dataset& data, const std::vector<int>& fold,
                             const std::vector<FitResult>& fold_fits, const std::vector<std::vector<double>>& fold_scores,
                             const FitResult& final_fit, const CriterionWeights& hand,
                             const CalibrationOptions& options);

/// A model's predictions for every row (kept fixed: no fitting).
std::vector<double> predict_rows(const SuccessModel& model, const std::vector<TrialRow>& rows);

/// Brier score and reliability bins of `scores` (predictions) over the groups' rows.
ModelFigures prediction_quality(const std::vector<TrialRow>& rows, const std::vector<Group>& groups,
                                const std::vector<double>& scores);

}  // namespace graspcell
