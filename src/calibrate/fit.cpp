// The weight search (docs/calibration.md, Method): a listwise logistic start,
// refined by a pattern search on the simplex for the exact top-1, both of the
// rows' expected success (p_success, or a single trial's 1 or 0).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "calibrate/calibrate.hpp"
#include "calibrate/fit_objective.hpp"
#include "plan/plan.hpp"

namespace graspcell {
namespace fitting {
namespace {

double weighted(const CriterionVector& c, const CriterionWeights& w) { return weighted_score(to_scores(c), w); }

/// exp(v · x_i - max_j v · x_j) of each row into `e`: the softmax's unnormalised weights.
void softmax_weights(const ChoiceProblem& p, const CriterionVector& v, std::vector<double>& e) {
  e.assign(p.x.size(), 0.0);
  double m = -INFINITY;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    for (std::size_t k = 0; k < v.size(); ++k) e[i] += v[k] * p.x[i][k];
    m = std::max(m, e[i]);
  }
  for (double& x : e) x = std::exp(x - m);
}

}  // namespace

Top1 top1(const ChoiceProblem& p, const CriterionWeights& weights, double temperature, std::vector<double>& s) {
  s.resize(p.x.size());
  std::size_t best = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    s[i] = weighted(p.x[i], weights);
    if (s[i] > s[best]) best = i;
  }
  double num = 0, den = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double e = std::exp((s[i] - s[best]) / temperature);
    den += e;
    num += p.success[i] * e;
  }
  return {p.success[best], num / den};
}

double listwise_log_likelihood(const ChoiceProblem& p, const CriterionVector& v) {
  // Shifting every v · x_i by the same amount leaves the ratio unchanged.
  std::vector<double> e;
  softmax_weights(p, v, e);
  double all = 0, succ = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    all += e[i];
    succ += p.success[i] * e[i];
  }
  return std::log(succ / all);
}

void add_listwise_gradient(const ChoiceProblem& p, const CriterionVector& v, CriterionVector& grad,
                           std::vector<double>& e) {
  softmax_weights(p, v, e);
  double all = 0, succ = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    all += e[i];
    succ += p.success[i] * e[i];
  }
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double coef = p.success[i] * e[i] / succ - e[i] / all;
    for (std::size_t k = 0; k < grad.size(); ++k) grad[k] += coef * p.x[i][k];
  }
}

}  // namespace fitting

namespace {
using fitting::ChoiceProblem;

/// Training objective: exact top-1 (summed expected success of the chosen
/// rows) first, smoothed top-1 to break ties.
struct Objective {
  double exact = -1.0;
  double smooth = 0.0;
  bool better_than(const Objective& o) const {
    // Sums of p_success values that differ only by rounding are a tie; sums
    // of 1s and 0s are whole numbers and compare exactly.
    constexpr double tie = 1e-9;
    return exact > o.exact + tie || (exact >= o.exact - tie && smooth > o.smooth + 1e-12);
  }
};

Objective evaluate(const std::vector<ChoiceProblem>& problems, const CriterionVector& w, double temperature) {
  const CriterionWeights weights = to_weights(w);
  Objective obj{0.0, 0.0};
  std::vector<double> scratch;
  for (const ChoiceProblem& p : problems) {
    const fitting::Top1 t = fitting::top1(p, weights, temperature, scratch);
    obj.exact += t.exact;
    obj.smooth += t.smooth;
  }
  return obj;
}

CriterionVector normalised(CriterionVector w) {
  const double sum = std::accumulate(w.begin(), w.end(), 0.0);
  for (double& v : w) v /= sum;
  return w;
}

/// Listwise logistic ranking: maximise the mean log-probability that a
/// softmax(v . x) choice succeeds (its log expected success), v >= 0, by
/// projected gradient ascent.
CriterionVector listwise_start(const std::vector<ChoiceProblem>& problems, const FitOptions& o) {
  CriterionVector v{};
  long mixed = 0;
  for (const ChoiceProblem& p : problems) mixed += p.mixed ? 1 : 0;
  std::vector<double> scratch;
  for (int it = 0; it < o.ranking_iterations; ++it) {
    CriterionVector grad{};
    for (const ChoiceProblem& p : problems) {
      if (p.mixed) fitting::add_listwise_gradient(p, v, grad, scratch);
    }
    for (std::size_t k = 0; k < static_cast<std::size_t>(kCriterionCount); ++k) {
      if (!o.free[k]) continue;
      const double g = grad[k] / static_cast<double>(mixed) - o.ranking_l2 * v[k];
      v[k] = std::max(0.0, v[k] + o.ranking_step * g);
    }
  }
  return v;
}

/// Best-improvement pattern search on the simplex: move mass `step` onto or
/// off one criterion, renormalise; halve the step when no move improves.
CriterionVector pattern_search(const std::vector<ChoiceProblem>& problems, CriterionVector w, const FitOptions& o) {
  w = normalised(w);
  Objective current = evaluate(problems, w, o.temperature);
  for (double step = o.initial_step; step >= o.final_step * (1 - 1e-9); step *= 0.5) {
    for (int round = 0; round < 1000; ++round) {
      CriterionVector best_w = w;
      Objective best = current;
      for (std::size_t k = 0; k < static_cast<std::size_t>(kCriterionCount); ++k) {
        for (const double sign : {1.0, -1.0}) {
          if (sign > 0.0 && !o.free[k]) continue;
          CriterionVector t = w;
          t[k] = std::max(0.0, t[k] + sign * step);
          if (t == w || !(std::accumulate(t.begin(), t.end(), 0.0) > 0.0)) continue;
          t = normalised(t);
          const Objective obj = evaluate(problems, t, o.temperature);
          if (obj.better_than(best)) {
            best = obj;
            best_w = t;
          }
        }
      }
      if (!best.better_than(current)) break;
      current = best;
      w = best_w;
    }
  }
  return w;
}

CriterionVector quantised(const CriterionVector& w, double quantum) {
  const double m = *std::max_element(w.begin(), w.end());
  CriterionVector q{};
  // Dividing by the steps per unit, not multiplying by the step, gives the
  // double nearest the decimal (236 / 1000 is 0.236; 236 * 0.001 is
  // 0.23600000000000002), so a weights file shows the rounded value.
  const double steps_per_unit = 1.0 / quantum;
  for (std::size_t k = 0; k < q.size(); ++k) q[k] = std::round(w[k] / m / quantum) / steps_per_unit;
  return q;
}

}  // namespace

namespace {

std::vector<ChoiceProblem> make_problems(const std::vector<TrialRow>& rows, const std::vector<Group>& groups,
                                         bool* any_mixed) {
  std::vector<ChoiceProblem> problems;
  *any_mixed = false;
  for (const Group& g : groups) {
    ChoiceProblem p;
    for (int r : g.rows) {
      const TrialRow& row = rows[static_cast<std::size_t>(r)];
      p.x.push_back(row.criteria);
      p.success.push_back(expected_success(row));
    }
    if (p.x.empty()) continue;
    const auto [lo, hi] = std::minmax_element(p.success.begin(), p.success.end());
    p.mixed = *hi > *lo;
    *any_mixed = *any_mixed || p.mixed;
    problems.push_back(std::move(p));
  }
  return problems;
}

/// Fits one method on `problems` (which have a mixed group).
CriterionVector fit_method(const std::vector<ChoiceProblem>& problems, const CriterionWeights& hand, FitMethod method,
                           const FitOptions& options) {
  if (method == FitMethod::Hand) return to_vector(hand);
  const CriterionVector listwise = listwise_start(problems, options);
  const bool have_listwise = std::accumulate(listwise.begin(), listwise.end(), 0.0) > 0.0;
  if (method == FitMethod::Listwise) return have_listwise ? quantised(listwise, options.quantum) : to_vector(hand);
  CriterionVector uniform, free_hand = to_vector(hand);
  for (std::size_t k = 0; k < uniform.size(); ++k) {
    uniform[k] = options.free[k] ? 1.0 : 0.0;
    if (!options.free[k]) free_hand[k] = 0.0;
  }
  std::vector<CriterionVector> starts = {uniform};
  if (have_listwise) starts.insert(starts.begin(), listwise);
  if (std::accumulate(free_hand.begin(), free_hand.end(), 0.0) > 0.0) starts.insert(starts.begin(), free_hand);
  CriterionVector best_w = quantised(pattern_search(problems, starts.front(), options), options.quantum);
  Objective best = evaluate(problems, best_w, options.temperature);
  for (std::size_t i = 1; i < starts.size(); ++i) {
    const CriterionVector w = quantised(pattern_search(problems, starts[i], options), options.quantum);
    const Objective obj = evaluate(problems, w, options.temperature);
    if (obj.better_than(best)) {
      best = obj;
      best_w = w;
    }
  }
  return best_w;
}

}  // namespace

const char* fit_method_name(FitMethod method) {
  switch (method) {
    case FitMethod::Hand: return "hand";
    case FitMethod::Listwise: return "listwise";
    case FitMethod::Search: return "search";
  }
  return "?";
}

FitResult fit(const std::vector<TrialRow>& rows, const std::vector<Group>& groups, const CriterionWeights& hand,
              const FitOptions& options) {
  FitResult result;
  result.weights = hand;
  bool any_mixed = false;
  const std::vector<ChoiceProblem> problems = make_problems(rows, groups, &any_mixed);
  if (!any_mixed) return result;
  const FitMethod methods[] = {FitMethod::Hand, FitMethod::Listwise, FitMethod::Search};
  // Inner cross-validation: groups dealt round-robin (they are in scene-id order).
  const std::size_t folds = std::min<std::size_t>(static_cast<std::size_t>(std::max(options.inner_folds, 2)), problems.size());
  double best_hits = -1.0;
  FitMethod chosen = FitMethod::Hand;
  for (std::size_t m = 0; m < 3; ++m) {
    double hits = 0.0;  // held-out expected successes
    for (std::size_t k = 0; k < folds; ++k) {
      std::vector<ChoiceProblem> train, test;
      for (std::size_t i = 0; i < problems.size(); ++i) (i % folds == k ? test : train).push_back(problems[i]);
      bool mixed = false;
      for (const ChoiceProblem& p : train) mixed = mixed || p.mixed;
      const CriterionVector w = mixed ? fit_method(train, hand, methods[m], options) : to_vector(hand);
      hits += evaluate(test, w, options.temperature).exact;
    }
    result.inner_top1[m] = hits / static_cast<double>(problems.size());
    if (hits > best_hits + 1e-9) {  // ties (up to rounding of p_success sums) keep the simpler method
      best_hits = hits;
      chosen = methods[m];
    }
  }
  result.method = chosen;
  result.weights = to_weights(fit_method(problems, hand, chosen, options));
  return result;
}

CriterionWeights fit_weights(const std::vector<TrialRow>& rows, const std::vector<Group>& groups,
                             const CriterionWeights& hand, const FitOptions& options) {
  return fit(rows, groups, hand, options).weights;
}

}  // namespace graspcell
