// Trial-by-trial agreement of two runs of one experiment: single trials and robust verdicts.
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "calibrate/calibrate.hpp"
#include "core/errors.hpp"

namespace graspcell {
namespace {

using json = nlohmann::json;

std::string outcome(const LiftRecord& lift) {
  return lift.success ? "success" : lift.failure ? name(*lift.failure) : "failure";
}

bool verdict_lifts(const VerdictRecord& v) { return v.p_success >= kVerdictThreshold; }

/// Counts one compared trial: its single trials, and its verdicts when both rows have one.
void count(AgreementCounts& c, const TrialRow& a, const TrialRow& b) {
  ++c.trials;
  c.same_success += a.lift->success == b.lift->success ? 1 : 0;
  c.lifted_a += a.lift->success ? 1 : 0;
  c.lifted_b += b.lift->success ? 1 : 0;
  if (!a.verdict || !b.verdict) return;
  const bool lifts_a = verdict_lifts(*a.verdict), lifts_b = verdict_lifts(*b.verdict);
  ++c.verdicts;
  c.same_verdict += lifts_a == lifts_b ? 1 : 0;
  c.verdict_lifted_a += lifts_a ? 1 : 0;
  c.verdict_lifted_b += lifts_b ? 1 : 0;
  c.abs_p_success_difference += std::abs(a.verdict->p_success - b.verdict->p_success);
}

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

double share(double part, int whole) { return whole > 0 ? part / whole : std::numeric_limits<double>::quiet_NaN(); }

json counts_json(const AgreementCounts& c) {
  return {{"trials", c.trials},
          {"same_success", c.same_success},
          {"same_success_share", number(share(c.same_success, c.trials))},
          {"lifted_a", c.lifted_a},
          {"lifted_b", c.lifted_b},
          {"verdicts", c.verdicts},
          {"same_verdict", c.same_verdict},
          {"same_verdict_share", number(share(c.same_verdict, c.verdicts))},
          {"verdict_lifted_a", c.verdict_lifted_a},
          {"verdict_lifted_b", c.verdict_lifted_b},
          {"mean_abs_p_success_difference", number(share(c.abs_p_success_difference, c.verdicts))}};
}

}  // namespace

Agreement compare_runs(const ResultRows& a, const ResultRows& b) {
  std::unordered_map<std::string, const TrialRow*> in_b;
  for (const TrialRow& row : b.trials) {
    if (row.lift) in_b.emplace(row.key, &row);
  }
  Agreement out;
  double score_difference = 0.0;
  int matched_in_b = 0;
  for (const TrialRow& row : a.trials) {
    if (!row.lift) continue;
    const auto it = in_b.find(row.key);
    if (it == in_b.end()) {
      ++out.only_a;
      continue;
    }
    ++matched_in_b;
    const TrialRow& other = *it->second;
    if (row.criteria != other.criteria) {
      ++out.mismatched;
      continue;
    }
    count(out.all, row, other);
    count(out.by_gripper[row.gripper], row, other);
    count(out.by_object_kind[row.object_kind], row, other);
    if (row.rank == 1) count(out.chosen, row, other);
    ++out.outcomes[outcome(*row.lift)][outcome(*other.lift)];
    score_difference += std::abs(row.lift->score - other.lift->score);
  }
  out.only_b = static_cast<int>(in_b.size()) - matched_in_b;
  if (out.all.trials == 0) {
    throw InputError("compare", 0, "trials",
                     "the two runs have no executed trial in common (same key and criteria)");
  }
  const double n = out.all.trials;
  out.same_success.n = out.all.trials;
  out.same_success.value = out.all.same_success / n;
  std::tie(out.same_success.lo, out.same_success.hi) = wilson_interval(out.all.same_success, n);
  out.mean_abs_score_difference = score_difference / n;
  out.same_verdict.n = out.all.verdicts;
  out.same_verdict.value = share(out.all.same_verdict, out.all.verdicts);
  std::tie(out.same_verdict.lo, out.same_verdict.hi) = wilson_interval(out.all.same_verdict, out.all.verdicts);
  out.mean_abs_p_success_difference = share(out.all.abs_p_success_difference, out.all.verdicts);
  return out;
}

json agreement_to_json(const Agreement& agreement) {
  json j = counts_json(agreement.all);
  j["same_success_interval"] = {{"lo", number(agreement.same_success.lo)}, {"hi", number(agreement.same_success.hi)}};
  j["same_verdict_interval"] = {{"lo", number(agreement.same_verdict.lo)}, {"hi", number(agreement.same_verdict.hi)}};
  j["verdict_threshold"] = kVerdictThreshold;
  j["lifted_only_in_a"] = (agreement.all.trials - agreement.all.same_success + agreement.all.lifted_a -
                           agreement.all.lifted_b) / 2;
  j["lifted_only_in_b"] = (agreement.all.trials - agreement.all.same_success + agreement.all.lifted_b -
                           agreement.all.lifted_a) / 2;
  j["mean_abs_score_difference"] = number(agreement.mean_abs_score_difference);
  j["only_in_a"] = agreement.only_a;
  j["only_in_b"] = agreement.only_b;
  j["mismatched"] = agreement.mismatched;
  j["outcomes"] = agreement.outcomes;
  json by_gripper = json::object(), by_kind = json::object();
  for (const auto& [name, c] : agreement.by_gripper) by_gripper[name] = counts_json(c);
  for (const auto& [name, c] : agreement.by_object_kind) by_kind[name] = counts_json(c);
  j["chosen"] = counts_json(agreement.chosen);
  j["by_gripper"] = by_gripper;
  j["by_object_kind"] = by_kind;
  return j;
}

}  // namespace graspcell
