// Cross-validated calibration, its figures and its files (docs/calibration.md).
#include "calibrate/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "calibrate/ranker.hpp"
#include "core/errors.hpp"

namespace graspcell {
using nlohmann::json;

namespace {

/// Percentile (linear interpolation between order statistics) of sorted values.
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return NAN;
  const double pos = p * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, sorted.size() - 1);
  return sorted[i] + (pos - static_cast<double>(i)) * (sorted[j] - sorted[i]);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  long n = 0;
  for (double x : v) {
    if (std::isnan(x)) continue;
    s += x;
    ++n;
  }
  return n == 0 ? NAN : s / static_cast<double>(n);
}

/// Collects bootstrap replicates of one figure and turns them into an interval.
struct Replicates {
  std::vector<double> values;
  Interval interval(double value, int n) const {
    std::vector<double> v;
    for (double x : values) {
      if (!std::isnan(x)) v.push_back(x);
    }
    std::sort(v.begin(), v.end());
    Interval i;
    i.value = value;
    i.n = n;
    i.lo = std::isnan(value) ? NAN : percentile(v, 0.025);
    i.hi = std::isnan(value) ? NAN : percentile(v, 0.975);
    return i;
  }
};

/// Pooled Spearman of score vs lift_measure over the rows of the groups `pick` (indices into groups).
double pooled_rho(const std::vector<Group>& groups, const std::vector<std::size_t>& pick,
                  const std::vector<TrialRow>& rows, const std::vector<double>& scores) {
  std::vector<double> x, y;
  for (std::size_t g : pick) {
    for (int r : groups[g].rows) {
      x.push_back(scores[static_cast<std::size_t>(r)]);
      y.push_back(lift_measure(rows[static_cast<std::size_t>(r)]));
    }
  }
  return spearman(x, y);
}

std::vector<double> rho_per_group(const std::vector<Group>& groups, const std::vector<TrialRow>& rows,
                                  const std::vector<double>& scores) {
  std::vector<double> out;
  for (std::size_t g = 0; g < groups.size(); ++g) out.push_back(pooled_rho(groups, {g}, rows, scores));
  return out;
}

Figures figures(const std::vector<Group>& groups, const std::vector<TrialRow>& rows, const std::vector<double>& hand,
                const std::vector<double>& calibrated, int bootstrap, std::uint64_t seed) {
  const std::vector<double> h = top1_per_group(groups, rows, hand), c = top1_per_group(groups, rows, calibrated);
  const std::vector<double> r = random_per_group(groups, rows), o = oracle_per_group(groups, rows);
  std::vector<double> d(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) d[i] = c[i] - h[i];
  const std::vector<double> wh = rho_per_group(groups, rows, hand), wc = rho_per_group(groups, rows, calibrated);
  const std::size_t n = groups.size();
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), 0);

  Replicates bh, bc, br, bo, bd, bph, bpc, bwh, bwc;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<std::size_t> sample(n);
  auto resampled_mean = [&](const std::vector<double>& v) {
    double s = 0;
    long k = 0;
    for (std::size_t i : sample) {
      if (std::isnan(v[i])) continue;
      s += v[i];
      ++k;
    }
    return k == 0 ? NAN : s / static_cast<double>(k);
  };
  for (int b = 0; b < bootstrap; ++b) {
    for (std::size_t& i : sample) i = pick(rng);
    bh.values.push_back(resampled_mean(h));
    bc.values.push_back(resampled_mean(c));
    br.values.push_back(resampled_mean(r));
    bo.values.push_back(resampled_mean(o));
    bd.values.push_back(resampled_mean(d));
    bph.values.push_back(pooled_rho(groups, sample, rows, hand));
    bpc.values.push_back(pooled_rho(groups, sample, rows, calibrated));
    bwh.values.push_back(resampled_mean(wh));
    bwc.values.push_back(resampled_mean(wc));
  }
  Figures f;
  f.scenes = static_cast<int>(n);
  for (const Group& g : groups) f.rows += static_cast<int>(g.rows.size());
  const int ni = static_cast<int>(n);
  const auto defined = [](const std::vector<double>& v) {
    return static_cast<int>(std::count_if(v.begin(), v.end(), [](double x) { return !std::isnan(x); }));
  };
  f.top1_hand = bh.interval(mean(h), ni);
  f.top1_calibrated = bc.interval(mean(c), ni);
  f.top1_random = br.interval(mean(r), ni);
  f.top1_oracle = bo.interval(mean(o), ni);
  f.gain = bd.interval(mean(d), ni);
  f.spearman_rho = bph.interval(pooled_rho(groups, all, rows, hand), f.rows);
  f.spearman_rho_calibrated = bpc.interval(pooled_rho(groups, all, rows, calibrated), f.rows);
  f.spearman_rho_within_scene = bwh.interval(mean(wh), defined(wh));
  f.spearman_rho_calibrated_within_scene = bwc.interval(mean(wc), defined(wc));
  return f;
}

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json interval_json(const Interval& i) {
  return {{"value", number(i.value)}, {"lo", number(i.lo)}, {"hi", number(i.hi)}, {"n", i.n}};
}

json weights_json(const CriterionWeights& w) {
  const CriterionVector v = to_vector(w);
  json out = json::object();
  for (std::size_t k = 0; k < v.size(); ++k) out[kCriterionNames[k]] = v[k];
  return out;
}

json figures_json(const Figures& f) {
  json j;
  j["scenes"] = f.scenes;
  j["rows"] = f.rows;
  j["top1_hand"] = interval_json(f.top1_hand);
  j["top1_calibrated"] = interval_json(f.top1_calibrated);
  j["top1_random"] = interval_json(f.top1_random);
  j["top1_oracle"] = interval_json(f.top1_oracle);
  j["gain"] = interval_json(f.gain);
  j["spearman_rho"] = interval_json(f.spearman_rho);
  j["spearman_rho_within_scene"] = interval_json(f.spearman_rho_within_scene);
  j["spearman_rho_calibrated"] = interval_json(f.spearman_rho_calibrated);
  j["spearman_rho_calibrated_within_scene"] = interval_json(f.spearman_rho_calibrated_within_scene);
  return j;
}

/// The fitted ranker's figures (RankerCalibration), on cal's folds and fits.
RankerCalibration calibrate_ranker(const std::vector<TrialRow>& rows, const Dataset& data, const std::vector<int>& fold,
                                   const std::vector<std::vector<double>>& fold_scores,
                                   const std::vector<double>& hand_scores, const Calibration& cal) {
  const CalibrationOptions& o = cal.options;
  HeldOutRanking held = rank_held_out(rows, data, fold, cal.fold_fits, fold_scores, cal.final_fit, cal.hand, o);
  RankerCalibration r;
  for (const auto& [name, scores] : held.model_scores) {
    const Figures f = figures(data.groups, rows, hand_scores, scores, o.bootstrap, o.seed);
    ModelFigures m = prediction_quality(rows, data.groups, scores);
    m.top1 = f.top1_calibrated;
    m.gain = f.gain;
    m.spearman_rho_within_scene = f.spearman_rho_calibrated_within_scene;
    r.models[name] = m;
  }
  r.chosen = figures(data.groups, rows, hand_scores, held.chosen_scores, o.bootstrap, o.seed);
  r.fold_choice = held.fold_choice;
  r.choice = held.choice;
  r.inner_top1 = held.inner_top1;
  r.model = held.model;
  return r;
}

json model_json(const ModelFigures& m) {
  json bins = json::array();
  for (const ReliabilityBin& b : m.reliability)
    bins.push_back({{"lo", b.lo}, {"hi", b.hi}, {"rows", b.rows}, {"predicted", number(b.predicted)},
                    {"observed", number(b.observed)}});
  return {{"top1", interval_json(m.top1)},
          {"gain", interval_json(m.gain)},
          {"spearman_rho_within_scene", interval_json(m.spearman_rho_within_scene)},
          {"brier", number(m.brier)},
          {"reliability", bins}};
}

json ranker_json(const RankerCalibration& r) {
  json j;
  j["method"] = "per outer fold, the inner cross-validation's pick of the weighted sum, a logistic regression or a "
                "regression forest of expected success (docs/calibration.md, Fitted ranker)";
  j["top1_chosen"] = interval_json(r.chosen.top1_calibrated);
  j["gain_chosen"] = interval_json(r.chosen.gain);
  j["spearman_rho_chosen_within_scene"] = interval_json(r.chosen.spearman_rho_calibrated_within_scene);
  j["fold_choice"] = r.fold_choice;
  j["choice"] = r.choice;
  j["inner_top1"] = r.inner_top1;
  j["model"] = r.model ? json(success_model_name(r.model->kind())) : json(nullptr);
  j["models"] = json::object();
  for (const auto& [name, m] : r.models) j["models"][name] = model_json(m);
  return j;
}

}  // namespace

Calibration calibrate(const ResultRows& input, const CriterionWeights& hand, const CalibrationOptions& options) {
  if (options.folds < 2) throw InputError("calibrate", 0, "--folds", "must be >= 2, got " + std::to_string(options.folds));
  if (options.bootstrap < 1)
    throw InputError("calibrate", 0, "--bootstrap", "must be >= 1, got " + std::to_string(options.bootstrap));
  const std::vector<TrialRow>& rows = input.trials;
  const Dataset data = make_dataset(rows);
  if (data.groups.size() < 2) {
    throw InputError("calibrate", 0, "",
                     "need at least two scenes with an executed, not eliminated candidate to cross-validate; got " +
                         std::to_string(data.groups.size()));
  }
  Calibration cal;
  cal.options = options;
  cal.hand = hand;
  cal.duplicates = input.duplicates;
  cal.scenes_without_choice = data.scenes_without_choice;
  cal.trial_rows = static_cast<int>(rows.size());
  cal.executed_rows = static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const TrialRow& r) { return r.lift.has_value(); }));
  cal.verdict_rows = static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [](const TrialRow& r) { return r.lift && r.verdict; }));

  const int folds = std::min<int>(options.folds, static_cast<int>(data.scenes.size()));
  cal.options.folds = folds;
  const std::vector<int> fold = assign_folds(data.scenes, folds, options.seed);
  std::map<std::string, int> fold_of;
  for (std::size_t i = 0; i < data.scenes.size(); ++i) fold_of[data.scenes[i]] = fold[i];
  cal.fold_scenes.assign(static_cast<std::size_t>(folds), 0);
  for (int f : fold) ++cal.fold_scenes[static_cast<std::size_t>(f)];
  for (int k = 0; k < folds; ++k) {
    std::vector<Group> training;
    for (std::size_t i = 0; i < data.groups.size(); ++i) {
      if (fold[i] != k) training.push_back(data.groups[i]);
    }
    cal.fold_fits.push_back(fit(rows, training, hand, options.fit));
    cal.fold_weights.push_back(cal.fold_fits.back().weights);
  }
  cal.final_fit = fit(rows, data.groups, hand, options.fit);
  cal.calibrated = cal.final_fit.weights;

  // Held out: each row scored by the weights fitted without its scene's fold.
  std::vector<std::vector<double>> fold_scores;
  for (const CriterionWeights& w : cal.fold_weights) fold_scores.push_back(score_rows(rows, w));
  std::vector<double> held_out(rows.size(), NAN);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto it = fold_of.find(rows[i].scene);
    if (it != fold_of.end()) held_out[i] = fold_scores[static_cast<std::size_t>(it->second)][i];
  }
  const std::vector<double> hand_scores = score_rows(rows, hand);

  cal.all = figures(data.groups, rows, hand_scores, held_out, options.bootstrap, options.seed);
  std::set<std::string> kinds, grippers;
  for (const TrialRow& r : rows) {
    kinds.insert(r.object_kind);
    grippers.insert(r.gripper);
  }
  for (const std::string& kind : kinds) {
    const Dataset d = make_dataset(rows, [&](const TrialRow& r) { return r.object_kind == kind; });
    if (!d.groups.empty())
      cal.by_object_kind[kind] = figures(d.groups, rows, hand_scores, held_out, options.bootstrap, options.seed);
  }
  for (const std::string& g : grippers) {
    const Dataset d = make_dataset(rows, [&](const TrialRow& r) { return r.gripper == g; });
    if (!d.groups.empty())
      cal.by_gripper[g] = figures(d.groups, rows, hand_scores, held_out, options.bootstrap, options.seed);
  }
  if (options.success_models) cal.ranker = calibrate_ranker(rows, data, fold, fold_scores, hand_scores, cal);
  if (options.fixed_model) {
    const std::vector<double> scores = predict_rows(*options.fixed_model, rows);
    const Figures f = figures(data.groups, rows, hand_scores, scores, options.bootstrap, options.seed);
    cal.fixed_model = prediction_quality(rows, data.groups, scores);
    cal.fixed_model->top1 = f.top1_calibrated;
    cal.fixed_model->gain = f.gain;
    cal.fixed_model->spearman_rho_within_scene = f.spearman_rho_calibrated_within_scene;
  }
  return cal;
}

std::string calibration_target(const Calibration& c) {
  if (c.verdict_rows == 0) return "single trial";
  return c.verdict_rows == c.executed_rows ? "p_success" : "mixed";
}

json calibration_to_json(const Calibration& c) {
  json j = figures_json(c.all);
  j["target"] = calibration_target(c);
  j["verdict_rows"] = c.verdict_rows;
  j["method"] =
      "hand, listwise logistic ranking, or that refined by a pattern search on the weight simplex for the "
      "exact top-1, whichever an inner cross-validation prefers (docs/calibration.md)";
  j["folds"] = c.options.folds;
  j["seed"] = c.options.seed;
  j["bootstrap"] = c.options.bootstrap;
  j["temperature"] = c.options.fit.temperature;
  j["free_criteria"] = json::array();
  for (int k = 0; k < kCriterionCount; ++k)
    if (c.options.fit.free[static_cast<std::size_t>(k)]) j["free_criteria"].push_back(kCriterionNames[static_cast<std::size_t>(k)]);
  j["trial_rows"] = c.trial_rows;
  j["executed_rows"] = c.executed_rows;
  j["scenes_without_choice"] = c.scenes_without_choice;
  j["duplicate_rows"] = c.duplicates;
  const Figures& f = c.all;
  const bool plus5 = f.top1_calibrated.value >= f.top1_hand.value + 0.05 - 1e-12;
  const bool oracle97 = f.top1_calibrated.value >= 0.97 * f.top1_oracle.value - 1e-12;
  j["goal"] = {{"hand_plus_5_points", plus5}, {"oracle_97_percent", oracle97}, {"met", plus5 || oracle97}};
  j["weights_hand"] = weights_json(c.hand);
  j["weights_calibrated"] = weights_json(c.calibrated);
  j["fold_weights"] = json::array();
  for (const CriterionWeights& w : c.fold_weights) j["fold_weights"].push_back(weights_json(w));
  j["fold_scenes"] = c.fold_scenes;
  const auto fit_json = [](const FitResult& f) {
    return json{{"method", fit_method_name(f.method)},
                {"inner_top1", {{"hand", f.inner_top1[0]}, {"listwise", f.inner_top1[1]}, {"search", f.inner_top1[2]}}}};
  };
  j["fit"] = fit_json(c.final_fit);
  j["fold_fits"] = json::array();
  for (const FitResult& f : c.fold_fits) j["fold_fits"].push_back(fit_json(f));
  j["by_object_kind"] = json::object();
  for (const auto& [k, v] : c.by_object_kind) j["by_object_kind"][k] = figures_json(v);
  j["by_gripper"] = json::object();
  for (const auto& [k, v] : c.by_gripper) j["by_gripper"][k] = figures_json(v);
  if (c.ranker) j["ranker"] = ranker_json(*c.ranker);
  if (c.fixed_model) {
    j["fixed_model"] = model_json(*c.fixed_model);
    j["fixed_model"]["kind"] = success_model_name(c.options.fixed_model->kind());
  }
  return j;
}

}  // namespace graspcell
