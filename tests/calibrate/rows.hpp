#pragma once
// Hand-built results rows for the calibration and report tests.
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/calibrate.hpp"
#include "core/stats.hpp"

namespace graspcell::testing {

/// One candidate row in the results.jsonl form (docs/calibration.md).
struct RowSpec {
  std::string scene = "s0";
  std::string gripper = "g";
  int candidate = 0;
  std::string object_kind = "box";
  CriterionVector criteria{};  ///< normalised scores
  bool executed = true;
  bool success = false;
  double lift_score = 0.0;
  std::string eliminated;  ///< "" = accepted
  int rank = 0;            ///< 1-based rank among the accepted; 0 = null
  int verdict_trials = 0;  ///< > 0: a robust verdict of verdict_successes in verdict_trials (failed ones dropped during lift)
  int verdict_successes = 0;
  int verdict_refined = 0;  ///< perturbed trials refined after an unstable run
};

/// A row's "verdict" object: p_success = successes / trials with its 95 % Wilson interval.
inline nlohmann::json verdict_json(int trials, int successes, int refined = 0) {
  const auto [lo, hi] = wilson_interval(successes, trials);
  nlohmann::json failures = nlohmann::json::object();
  if (successes < trials) failures["dropped during lift"] = trials - successes;
  return {{"p_success", static_cast<double>(successes) / trials},
          {"lo", lo},
          {"hi", hi},
          {"trials", trials},
          {"successes", successes},
          {"failures", failures},
          {"sim_s", 3.0 * trials},
          {"refined", refined}};
}

inline nlohmann::json row_json(const RowSpec& r, const CriterionWeights& experiment = {}) {
  nlohmann::json crit = nlohmann::json::object(), raw = nlohmann::json::object();
  for (std::size_t k = 0; k < kCriterionNames.size(); ++k) {
    crit[kCriterionNames[k]] = r.criteria[k];
    raw[kCriterionNames[k]] = r.criteria[k];
  }
  raw["collision"] = false;
  const CriterionVector w = to_vector(experiment);
  double num = 0, den = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    num += w[k] * r.criteria[k];
    den += w[k];
  }
  nlohmann::json lift = nullptr;
  if (r.executed) {
    lift = {{"success", r.success},
            {"failure", r.success ? nlohmann::json(nullptr) : nlohmann::json("dropped during lift")},
            {"slip_mm", r.success ? 0.5 : 30.0}, {"tilt_deg", 1.0}, {"min_contacts", 2}, {"disturbance_mm", 0.0},
            {"score", r.lift_score}, {"sim_s", 3.0}};
  }
  return {{"type", "trial"},
          {"key", r.scene + "/" + r.gripper + "/" + std::to_string(r.candidate)},
          {"scene", r.scene},
          {"seed", 1},
          {"scene_file", "scenes/" + r.scene + ".yaml"},
          {"pile", false},
          {"objects", 1},
          {"object", 0},
          {"object_kind", r.object_kind},
          {"bagged", false},
          {"gripper", r.gripper},
          {"candidate", r.candidate},
          {"candidate_kind", r.candidate % 2 == 0 ? "top" : "side"},
          {"selection", "sample"},
          {"eliminated", r.eliminated.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.eliminated)},
          {"criteria_raw", raw},
          {"criteria", crit},
          {"score", num / den},
          {"rank", r.rank > 0 ? nlohmann::json(r.rank) : nlohmann::json(nullptr)},
          {"lift", lift},
          {"verdict", r.verdict_trials > 0 ? verdict_json(r.verdict_trials, r.verdict_successes, r.verdict_refined)
                                           : nlohmann::json(nullptr)}};
}

inline void write_rows(const std::filesystem::path& file, const std::vector<RowSpec>& rows,
                       const std::vector<nlohmann::json>& extra = {}) {
  std::ofstream out(file);
  for (const RowSpec& r : rows) out << row_json(r).dump() << "\n";
  for (const nlohmann::json& j : extra) out << j.dump() << "\n";
}

/// `scenes` scenes of `per_scene` candidates with uniform random criteria in
/// which exactly the candidate with the greatest height lifts (lift score =
/// height); two grippers and two object kinds alternate.
inline std::vector<RowSpec> height_decides(int scenes, int per_scene, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<RowSpec> rows;
  for (int s = 0; s < scenes; ++s) {
    std::vector<RowSpec> scene;
    for (int c = 0; c < per_scene; ++c) {
      RowSpec r;
      r.scene = "scene_" + std::to_string(s);
      r.gripper = c % 2 == 0 ? "parallel" : "wide";
      r.object_kind = s % 2 == 0 ? "box" : "cylinder";
      r.candidate = c;
      for (double& v : r.criteria) v = u(rng);
      r.lift_score = r.criteria[2];
      scene.push_back(r);
    }
    std::size_t best = 0;
    for (std::size_t c = 0; c < scene.size(); ++c) {
      if (scene[c].criteria[2] > scene[best].criteria[2]) best = c;
    }
    scene[best].success = true;
    rows.insert(rows.end(), scene.begin(), scene.end());
  }
  return rows;
}

}  // namespace graspcell::testing
