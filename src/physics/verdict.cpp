#include "physics/verdict.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/seeds.hpp"
#include "core/stats.hpp"

namespace graspcell {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A standard normal draw by Box-Muller from two 53-bit uniforms of `rng`
/// (std::normal_distribution's algorithm is not fixed across libraries).
double standard_normal(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

/// A uniform draw in [1 - spread, 1 + spread].
double scale(std::mt19937_64& rng, double spread) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return 1.0 + spread * (2.0 * u - 1.0);
}

}  // namespace

TrialPerturbation sample_perturbation(const VerdictParams& params, std::uint64_t seed, int index,
                                      std::size_t objects) {
  std::mt19937_64 rng(derive_seed(seed, static_cast<std::uint64_t>(index)));
  TrialPerturbation p;
  Eigen::Vector3d dp, rv;
  for (int k = 0; k < 3; ++k) dp[k] = params.position_sigma * standard_normal(rng);
  for (int k = 0; k < 3; ++k) rv[k] = params.angle_sigma_deg * kPi / 180.0 * standard_normal(rng);
  p.X_GG.translation() = dp;
  if (rv.norm() > 0.0) p.X_GG.linear() = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
  p.mass_scale.resize(objects);
  p.friction_scale.resize(objects);
  for (std::size_t i = 0; i < objects; ++i) {
    p.mass_scale[i] = scale(rng, params.mass_spread);
    p.friction_scale[i] = scale(rng, params.friction_spread);
  }
  return p;
}

bool verdict_settled(const VerdictParams& params, int successes, int trials) {
  if (trials >= params.max_trials) return true;
  if (trials < params.min_trials) return false;
  const auto [lo, hi] = wilson_interval(successes, trials, params.z);
  return lo > params.threshold || hi < params.threshold;
}

int next_batch(const VerdictParams& params, int successes, int trials) {
  if (trials < params.min_trials) return std::min(params.min_trials, params.max_trials) - trials;
  if (verdict_settled(params, successes, trials)) return 0;
  return std::min(params.batch, params.max_trials - trials);
}

LiftVerdict summarize_verdict(const VerdictParams& params, const std::vector<LiftOutcome>& outcomes) {
  LiftVerdict v;
  v.trials = static_cast<int>(outcomes.size());
  for (std::size_t j = 0; j < outcomes.size(); ++j) {
    const LiftOutcome& o = outcomes[j];
    if (o.success) {
      ++v.successes;
    } else if (o.failure) {
      ++v.failures[*o.failure];
    }
    if (o.instability) v.unstable.push_back({static_cast<int>(j), *o.instability});
    if (o.refinements > 0) ++v.refined;
    v.sim_s += o.sim_s;
    v.wall_ms += o.wall_ms;
  }
  v.p_success = v.trials > 0 ? static_cast<double>(v.successes) / v.trials : 0.0;
  std::tie(v.lo, v.hi) = wilson_interval(v.successes, v.trials, params.z);
  return v;
}

}  // namespace graspcell
