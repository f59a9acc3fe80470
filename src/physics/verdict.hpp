#pragma once
/// A grasp's robust verdict: the success rate of seeded, perturbed lift trials
/// with its Wilson interval, and the sequential stop that ends the ensemble
/// once the interval clears the threshold (docs/physics.md, "Robust verdict").
#include <cstdint>
#include <map>
#include <vector>

#include "core/params.hpp"
#include "physics/physics.hpp"

namespace graspcell {

/// Trial `index` of the ensemble seeded by `seed`, for a scene of `objects`
/// objects: position error N(0, position_sigma) along each axis of G,
/// rotation error a rotation vector with N(0, angle_sigma) components,
/// scales uniform in [1 - spread, 1 + spread]. Pure: the same (seed, index)
/// gives the same perturbation on any thread.
TrialPerturbation sample_perturbation(const VerdictParams& params, std::uint64_t seed, int index, std::size_t objects);

/// True once the ensemble can stop: at least min_trials run, and the Wilson
/// interval lies wholly above or below the threshold, or max_trials run.
/// Tested only after min_trials and then every `batch` trials.
bool verdict_settled(const VerdictParams& params, int successes, int trials);

/// Trials the ensemble runs next: min_trials first, then `batch` more (never
/// past max_trials); 0 once verdict_settled.
int next_batch(const VerdictParams& params, int successes, int trials);

/// A perturbed trial that ended as an unstable simulation: which, and why.
struct UnstableTrial {
  int trial = 0;            ///< index in the ensemble (its perturbation is sample_perturbation(.., trial, ..))
  Instability instability;  ///< phase, bodies and condition
};

/// The robust verdict of one grasp.
struct LiftVerdict {
  double p_success = 0.0;  ///< successes / trials
  double lo = 0.0, hi = 1.0;  ///< Wilson interval at VerdictParams::z
  int trials = 0;          ///< perturbed trials run
  int successes = 0;
  std::map<LiftFailure, int> failures;  ///< trials by failure reason
  std::vector<UnstableTrial> unstable;  ///< the unstable-simulation trials, in trial order
  int refined = 0;         ///< trials run again at finer steps after an unstable run (LiftOutcome::refinements > 0)
  double sim_s = 0.0;      ///< simulated time over the trials (s)
  double wall_ms = 0.0;    ///< wall time over the trials (ms)
};

/// The verdict of a finished ensemble's outcomes, in trial order.
LiftVerdict summarize_verdict(const VerdictParams& params, const std::vector<LiftOutcome>& outcomes);

}  // namespace graspcell
