// The fitted ranker's nested cross-validation (docs/calibration.md, "Fitted ranker").
#include "calibrate/ranker.hpp"

#include <algorithm>
#include <cmath>

namespace graspcell {

namespace {

constexpr SuccessModelKind kModelKinds[] = {SuccessModelKind::Logistic, SuccessModelKind::Forest};

SuccessFeatures row_features(const TrialRow& row) {
  return success_features(to_scores(row.criteria), row.candidate_kind == "side" ? GraspKind::Side : GraspKind::Top);
}

/// A model of `kind` fitted on the choosable rows of `groups`, or none where
/// they hold nothing to learn (fewer than two rows, or one outcome only).
std::optional<SuccessModel> fit_on(SuccessModelKind kind, const std::vector<TrialRow>& rows,
                                   const std::vector<Group>& groups, const SuccessModelParams& params) {
  std::vector<SuccessFeatures> features;
  std::vector<double> targets;
  for (const Group& g : groups)
    for (int r : g.rows) {
      features.push_back(row_features(rows[static_cast<std::size_t>(r)]));
      targets.push_back(expected_success(rows[static_cast<std::size_t>(r)]));
    }
  const bool learnable =
      features.size() >= 2 && std::any_of(targets.begin(), targets.end(), [&](double t) { return t != targets.front(); });
  if (!learnable) return std::nullopt;
  return SuccessModel::fit(kind, features, targets, params);
}

/// The model's predictions for the groups' rows; without a model, 0.5 for
/// every row (no preference: each scene's first row in tie order is chosen).
void predict_into(const std::optional<SuccessModel>& model, const std::vector<TrialRow>& rows,
                  const std::vector<Group>& groups, std::vector<double>& scores) {
  for (const Group& g : groups)
    for (int r : g.rows)
      scores[static_cast<std::size_t>(r)] = model ? model->predict(row_features(rows[static_cast<std::size_t>(r)])) : 0.5;
}

double mean_top1(const std::vector<Group>& groups, const std::vector<TrialRow>& rows, const std::vector<double>& scores) {
  const std::vector<double> top1 = top1_per_group(groups, rows, scores);
  double sum = 0.0;
  for (double x : top1) sum += x;
  return top1.empty() ? NAN : sum / static_cast<double>(top1.size());
}

/// Inner-cross-validated top-1 of a model of `kind` on `groups`, dealt into
/// folds round-robin as fit() deals them.
double inner_top1(SuccessModelKind kind, const std::vector<TrialRow>& rows, const std::vector<Group>& groups,
                  const CalibrationOptions& options) {
  const std::size_t folds =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(options.fit.inner_folds, 2)), groups.size());
  std::vector<double> scores(rows.size(), NAN);
  for (std::size_t k = 0; k < folds; ++k) {
    std::vector<Group> train, test;
    for (std::size_t i = 0; i < groups.size(); ++i) (i % folds == k ? test : train).push_back(groups[i]);
    predict_into(fit_on(kind, rows, train, options.model), rows, test, scores);
  }
  return mean_top1(groups, rows, scores);
}

/// The weighted sum's inner top-1: fit()'s, of the method it chose. fit()
/// skips its inner cross-validation when no group's rows differ; then every
/// choice is worth the same, the hand weights' top-1.
double weights_inner_top1(const FitResult& fit, const std::vector<TrialRow>& rows, const std::vector<Group>& groups,
                          const CriterionWeights& hand) {
  const double best = *std::max_element(fit.inner_top1.begin(), fit.inner_top1.end());
  return best > 0.0 ? best : mean_top1(groups, rows, score_rows(rows, hand));
}

struct Choice {
  std::string name = "weights";
  std::map<std::string, double> inner_top1;
};

/// The inner cross-validation's pick on `groups`; ties to the weighted sum, then logistic.
Choice choose_ranker(const std::vector<TrialRow>& rows, const std::vector<Group>& groups, const FitResult& fit,
                     const CriterionWeights& hand, const CalibrationOptions& options) {
  Choice c;
  double best = weights_inner_top1(fit, rows, groups, hand);
  c.inner_top1["weights"] = best;
  for (SuccessModelKind kind : kModelKinds) {
    const double top1 = inner_top1(kind, rows, groups, options);
    c.inner_top1[success_model_name(kind)] = top1;
    if (top1 > best + 1e-9) {
      best = top1;
      c.name = success_model_name(kind);
    }
  }
  return c;
}

SuccessModelKind kind_named(const std::string& name) {
  return name == "logistic" ? SuccessModelKind::Logistic : SuccessModelKind::Forest;
}

}  // namespace

HeldOutRanking rank_held_out(const std::vector<TrialRow>& rows, const Dataset& data, const std::vector<int>& fold,
                             const std::vector<FitResult>& fold_fits, const std::vector<std::vector<double>>& fold_scores,
                             const FitResult& final_fit, const CriterionWeights& hand,
                             const CalibrationOptions& options) {
  HeldOutRanking out;
  for (SuccessModelKind kind : kModelKinds) out.model_scores[success_model_name(kind)].assign(rows.size(), NAN);
  out.chosen_scores.assign(rows.size(), NAN);
  for (std::size_t k = 0; k < fold_fits.size(); ++k) {
    std::vector<Group> training, test;
    for (std::size_t i = 0; i < data.groups.size(); ++i)
      (fold[i] == static_cast<int>(k) ? test : training).push_back(data.groups[i]);
    for (SuccessModelKind kind : kModelKinds)
      predict_into(fit_on(kind, rows, training, options.model), rows, test, out.model_scores[success_model_name(kind)]);
    const Choice c = choose_ranker(rows, training, fold_fits[k], hand, options);
    out.fold_choice.push_back(c.name);
    const std::vector<double>& chosen = c.name == "weights" ? fold_scores[k] : out.model_scores[c.name];
    for (const Group& g : test)
      for (int r : g.rows) out.chosen_scores[static_cast<std::size_t>(r)] = chosen[static_cast<std::size_t>(r)];
  }
  const Choice c = choose_ranker(rows, data.groups, final_fit, hand, options);
  out.choice = c.name;
  out.inner_top1 = c.inner_top1;
  const std::string model = c.inner_top1.at("forest") > c.inner_top1.at("logistic") + 1e-9 ? "forest" : "logistic";
  out.model = fit_on(kind_named(model), rows, data.groups, options.model);
  return out;
}

std::vector<double> predict_rows(const SuccessModel& model, const std::vector<TrialRow>& rows) {
  std::vector<double> scores;
  scores.reserve(rows.size());
  for (const TrialRow& row : rows) scores.push_back(model.predict(row_features(row)));
  return scores;
}

ModelFigures prediction_quality(const std::vector<TrialRow>& rows, const std::vector<Group>& groups,
                                const std::vector<double>& scores) {
  ModelFigures f;
  constexpr int kBins = 10;
  std::vector<double> predicted(kBins, 0.0), observed(kBins, 0.0);
  std::vector<int> count(kBins, 0);
  double squared = 0.0;
  int n = 0;
  for (const Group& g : groups)
    for (int r : g.rows) {
      const double p = scores[static_cast<std::size_t>(r)], y = expected_success(rows[static_cast<std::size_t>(r)]);
      squared += (p - y) * (p - y);
      ++n;
      const int bin = std::clamp(static_cast<int>(p * kBins), 0, kBins - 1);
      predicted[static_cast<std::size_t>(bin)] += p;
      observed[static_cast<std::size_t>(bin)] += y;
      ++count[static_cast<std::size_t>(bin)];
    }
  f.brier = n == 0 ? NAN : squared / n;
  for (int b = 0; b < kBins; ++b) {
    ReliabilityBin bin;
    bin.lo = static_cast<double>(b) / kBins;
    bin.hi = static_cast<double>(b + 1) / kBins;
    bin.rows = count[static_cast<std::size_t>(b)];
    if (bin.rows > 0) {
      bin.predicted = predicted[static_cast<std::size_t>(b)] / bin.rows;
      bin.observed = observed[static_cast<std::size_t>(b)] / bin.rows;
    }
    f.reliability.push_back(bin);
  }
  return f;
}

}  // namespace graspcell
