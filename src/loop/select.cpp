// Which candidates of a plan the execute stage runs (docs/experiments.md, "Selection").
#include <algorithm>
#include <random>

#include "loop/loop.hpp"

namespace graspcell {

std::vector<std::pair<int, std::string>> select_candidates(const PlanResult& plan, const ExecuteSelection& selection,
                                                           std::uint64_t seed) {
  const std::vector<Candidate>& c = plan.candidates;
  auto better = [&](int a, int b) {
    const double sa = c[static_cast<std::size_t>(a)].score, sb = c[static_cast<std::size_t>(b)].score;
    return sa > sb || (sa == sb && a < b);
  };
  std::vector<int> accepted, eliminated;
  for (const Candidate& k : c) {
    if (!k.eliminated)
      accepted.push_back(k.id);
    else if (*k.eliminated != Elimination::DegenerateSegment && *k.eliminated != Elimination::Pruned)
      eliminated.push_back(k.id);
  }
  std::sort(accepted.begin(), accepted.end(), better);

  std::vector<std::pair<int, std::string>> chosen;
  const std::size_t top = std::min(accepted.size(), static_cast<std::size_t>(selection.top));
  for (std::size_t i = 0; i < top; ++i) chosen.emplace_back(accepted[i], "top");

  std::vector<int> rest(accepted.begin() + static_cast<std::ptrdiff_t>(top), accepted.end());
  if (selection.include_eliminated) rest.insert(rest.end(), eliminated.begin(), eliminated.end());
  std::sort(rest.begin(), rest.end(), better);
  const std::size_t n = rest.size();
  const std::size_t m = static_cast<std::size_t>(selection.sample);
  if (n <= m) {
    for (int id : rest) chosen.emplace_back(id, "sample");
    return chosen;
  }
  std::mt19937_64 rng(seed);
  for (std::size_t s = 0; s < m; ++s) {
    const std::size_t lo = s * n / m, hi = (s + 1) * n / m;  // hi > lo since n > m
    // rng() % width rather than a std distribution: the same draw on every standard library.
    chosen.emplace_back(rest[lo + static_cast<std::size_t>(rng() % (hi - lo))], "sample");
  }
  return chosen;
}

}  // namespace graspcell
