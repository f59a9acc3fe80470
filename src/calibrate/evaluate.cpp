// Choice sets, top-1, Spearman's rho and folds (docs/calibration.md).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <tuple>

#include "calibrate/calibrate.hpp"
#include "core/seeds.hpp"
#include "plan/plan.hpp"

namespace graspcell {

Dataset make_dataset(const std::vector<TrialRow>& rows, const std::function<bool(const TrialRow&)>& keep) {
  std::map<std::string, std::vector<int>> by_scene;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TrialRow& r = rows[i];
    if (keep && !keep(r)) continue;
    seen.insert(r.scene);
    if (r.lift && !r.eliminated) by_scene[r.scene].push_back(static_cast<int>(i));
  }
  Dataset d;
  for (auto& [scene, members] : by_scene) {
    std::sort(members.begin(), members.end(), [&](int a, int b) {
      const TrialRow& x = rows[static_cast<std::size_t>(a)];
      const TrialRow& y = rows[static_cast<std::size_t>(b)];
      return std::tie(x.candidate, x.gripper) < std::tie(y.candidate, y.gripper);
    });
    d.groups.push_back({static_cast<int>(d.scenes.size()), members});
    d.scenes.push_back(scene);
  }
  d.scenes_without_choice = static_cast<int>(seen.size() - by_scene.size());
  return d;
}

std::vector<double> score_rows(const std::vector<TrialRow>& rows, const CriterionWeights& weights) {
  std::vector<double> s(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    s[i] = weighted_score(to_scores(rows[i].criteria), weights);
  }
  return s;
}

int choose(const Group& group, const std::vector<double>& row_scores) {
  int best = group.rows.front();
  for (int r : group.rows) {
    if (row_scores[static_cast<std::size_t>(r)] > row_scores[static_cast<std::size_t>(best)]) best = r;
  }
  return best;
}

double expected_success(const TrialRow& row) {
  if (row.verdict) return row.verdict->p_success;
  return row.lift->success ? 1.0 : 0.0;
}

double lift_measure(const TrialRow& row) { return row.verdict ? row.verdict->p_success : row.lift->score; }

std::vector<double> top1_per_group(const std::vector<Group>& groups, const std::vector<TrialRow>& rows,
                                   const std::vector<double>& row_scores) {
  std::vector<double> out;
  out.reserve(groups.size());
  for (const Group& g : groups) out.push_back(expected_success(rows[static_cast<std::size_t>(choose(g, row_scores))]));
  return out;
}

std::vector<double> random_per_group(const std::vector<Group>& groups, const std::vector<TrialRow>& rows) {
  std::vector<double> out;
  for (const Group& g : groups) {
    double expected = 0.0;
    for (int r : g.rows) expected += expected_success(rows[static_cast<std::size_t>(r)]);
    out.push_back(expected / static_cast<double>(g.rows.size()));
  }
  return out;
}

std::vector<double> oracle_per_group(const std::vector<Group>& groups, const std::vector<TrialRow>& rows) {
  std::vector<double> out;
  for (const Group& g : groups) {
    double best = 0.0;
    for (int r : g.rows) best = std::max(best, expected_success(rows[static_cast<std::size_t>(r)]));
    out.push_back(best);
  }
  return out;
}

namespace {

/// Average (1-based) ranks, ties sharing the mean of their positions.
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double mean = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = mean;
    i = j + 1;
  }
  return r;
}

}  // namespace

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n) return NAN;
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double mean = 0.5 * static_cast<double>(n + 1);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  if (sxx <= 0.0 || syy <= 0.0) return NAN;
  return sxy / std::sqrt(sxx * syy);
}

namespace {

/// FNV-1a of the id, mixed with the seed.
std::uint64_t scene_hash(const std::string& id, std::uint64_t seed) {
  return splitmix64(fnv1a64(id) ^ splitmix64(seed));
}

}  // namespace

std::vector<int> assign_folds(const std::vector<std::string>& scenes, int folds, std::uint64_t seed) {
  std::vector<std::size_t> order(scenes.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::uint64_t> h(scenes.size());
  for (std::size_t i = 0; i < scenes.size(); ++i) h[i] = scene_hash(scenes[i], seed);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return std::tie(h[a], scenes[a]) < std::tie(h[b], scenes[b]); });
  std::vector<int> fold(scenes.size());
  for (std::size_t k = 0; k < order.size(); ++k) fold[order[k]] = static_cast<int>(k % static_cast<std::size_t>(folds));
  return fold;
}

}  // namespace graspcell
