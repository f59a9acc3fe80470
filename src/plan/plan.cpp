#include "plan/plan.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

#include "plan/criteria.hpp"

namespace graspcell {

PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights) {
  return plan(model, grippers, obstacles, weights, PlanParams{});
}

PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights,
                const PlanParams& params) {
  if (params.pad_rays_across < 1 || params.pad_rays_along < 1)
    throw std::invalid_argument("plan: pad ray counts must be >= 1, got " + std::to_string(params.pad_rays_across) +
                                " x " + std::to_string(params.pad_rays_along));
  if (params.threads < 0 || !(params.tip_clearance >= 0.0))
    throw std::invalid_argument("plan: need threads >= 0 and tip_clearance >= 0, got " +
                                std::to_string(params.threads) + ", " + std::to_string(params.tip_clearance));
  weighted_score(CriteriaScores{}, weights.weights);  // throws on a zero weight sum

  PlanResult result;
  result.candidates = plan_detail::generate_candidates(model, grippers, params);
  std::vector<Candidate>& candidates = result.candidates;

  // Each candidate is evaluated on its own and written to its own slot, so
  // the result does not depend on the thread count or the schedule.
  auto evaluate = [&](Candidate& c) {
    if (c.eliminated) return;
    const GripperSpec& gripper = grippers[c.gripper];
    const plan_detail::Evaluation e = plan_detail::evaluate_criteria(
        model, model.objects[c.object], obstacles, gripper, c.grasp.X_WG, c.grasp.opening, params,
        weights.contact_tolerance);
    c.values = e.values;
    c.scores = normalise(c.values, weights);
    c.score = weighted_score(c.scores, weights.weights);
    if (c.values.collision) {
      c.eliminated = "collision";
    } else if (!e.contact) {
      c.eliminated = "no_contact";
    } else if (c.values.clearance < weights.clearance_min) {
      c.eliminated = "clearance";
    } else if (c.score <= weights.min_score) {
      c.eliminated = "below_min_score";
    }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const size_t threads = std::min<size_t>(params.threads > 0 ? static_cast<size_t>(params.threads) : std::min(hw, 2u),
                                          std::max<size_t>(1, candidates.size()));
  if (threads <= 1) {
    for (auto& c : candidates) evaluate(c);
  } else {
    std::vector<std::thread> pool;
    for (size_t t = 0; t < threads; ++t) {
      pool.emplace_back([&, t] {
        for (size_t i = t; i < candidates.size(); i += threads) evaluate(candidates[i]);
      });
    }
    for (auto& th : pool) th.join();
  }

  for (const auto& c : candidates) {
    if (c.eliminated) continue;
    if (!result.best || c.score > candidates[*result.best].score) result.best = c.id;
  }
  return result;
}

}  // namespace graspcell
