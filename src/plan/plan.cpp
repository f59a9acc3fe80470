#include "plan/plan.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "plan/criteria.hpp"

namespace graspcell {
namespace {

/// Candidates fully evaluated together between two updates of the bests when
/// pruning. A constant (not the thread count), so which candidates are pruned
/// never depends on the threads; the bests do not depend on it at all.
constexpr size_t kPruneBatch = 16;

/// True if candidate `id` with score `score` ranks above `best` (higher
/// score, ties to the lower id); anything ranks above no best.
bool ranks_above(const std::vector<Candidate>& candidates, int id, double score, const std::optional<int>& best) {
  if (!best) return true;
  const double s = candidates[static_cast<size_t>(*best)].score;
  return score > s || (score == s && id < *best);
}

/// Runs f on every candidate index in `ids`, on up to `threads` threads; each
/// call writes only its own candidate.
template <typename F>
void for_each_parallel(const std::vector<int>& ids, size_t threads, const F& f) {
  threads = std::min(threads, ids.size());
  if (threads <= 1) {
    for (int id : ids) f(id);
    return;
  }
  std::vector<std::thread> pool;
  for (size_t t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (size_t i = t; i < ids.size(); i += threads) f(ids[i]);
    });
  }
  for (auto& th : pool) th.join();
}

}  // namespace

PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights) {
  return plan(model, grippers, obstacles, weights, PlanParams{});
}

PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights,
                const PlanParams& params) {
  const auto start = std::chrono::steady_clock::now();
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
  auto evaluate = [&](int id) {
    Candidate& c = candidates[static_cast<size_t>(id)];
    const GripperSpec& gripper = grippers[c.gripper];
    const plan_detail::Evaluation e = plan_detail::evaluate_criteria(
        model, model.objects[c.object], obstacles, gripper, c.grasp.X_WG, c.grasp.opening, params,
        weights.contact_tolerance);
    c.values = e.values;
    c.scores = normalise(c.values, weights, gripper.interface);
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
  const size_t threads = params.threads > 0 ? static_cast<size_t>(params.threads) : std::min(hw, 2u);

  std::vector<int> live;
  for (const auto& c : candidates)
    if (!c.eliminated) live.push_back(c.id);

  if (params.exhaustive) {
    for_each_parallel(live, threads, evaluate);
    result.timing.candidates_evaluated = static_cast<int>(live.size());
  } else {
    // Cheap stage: the pose-only criteria give each candidate an upper bound
    // of its score (recorded as its scores and score until it is evaluated);
    // a gripper below the platform is a collision without further work.
    std::vector<int> order;
    for (int id : live) {
      Candidate& c = candidates[static_cast<size_t>(id)];
      const ModelObject& object = model.objects[c.object];
      const GripperSpec& gripper = grippers[c.gripper];
      c.values = plan_detail::pose_criteria(object, c.grasp.X_WG);
      const int reach = plan_detail::reachable_extrusions(object, gripper, c.grasp.X_WG, c.grasp.opening);
      c.score = plan_detail::score_upper_bound(c.values, reach, weights, gripper.interface);
      CriteriaValues optimistic = c.values;
      optimistic.clearance = weights.clearance_max;
      optimistic.surface_contact = reach;
      c.scores = normalise(optimistic, weights, gripper.interface);
      if (plan_detail::below_platform(gripper, c.grasp.X_WG, c.grasp.opening)) {
        c.values.collision = true;
        c.eliminated = "collision";
      } else {
        order.push_back(id);
      }
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return candidates[static_cast<size_t>(a)].score > candidates[static_cast<size_t>(b)].score;
    });
    // Bound order, fixed batches: a candidate is evaluated only if its bound
    // could rank above the best so far of its gripper; otherwise neither that
    // best nor the overall best can be it.
    std::vector<std::optional<int>> best_gripper(grippers.size());
    std::vector<int> batch;
    for (size_t k = 0; k < order.size(); k += kPruneBatch) {
      batch.clear();
      for (size_t i = k; i < std::min(order.size(), k + kPruneBatch); ++i) {
        Candidate& c = candidates[static_cast<size_t>(order[i])];
        if (ranks_above(candidates, c.id, c.score, best_gripper[c.gripper])) {
          batch.push_back(c.id);
        } else {
          c.eliminated = "pruned";
          ++result.timing.candidates_pruned;
        }
      }
      for_each_parallel(batch, threads, evaluate);
      result.timing.candidates_evaluated += static_cast<int>(batch.size());
      for (int id : batch) {
        const Candidate& c = candidates[static_cast<size_t>(id)];
        if (c.eliminated) continue;
        if (ranks_above(candidates, id, c.score, best_gripper[c.gripper])) best_gripper[c.gripper] = id;
      }
    }
  }

  result.best_per_gripper.assign(grippers.size(), std::nullopt);
  for (const auto& o : model.objects) {
    result.best_per_object[o.id] = std::nullopt;
    result.best_per_object_exact[o.id] = true;
  }
  for (const auto& c : candidates) {
    if (c.eliminated) continue;
    if (ranks_above(candidates, c.id, c.score, result.best)) result.best = c.id;
    auto& g = result.best_per_gripper[static_cast<size_t>(c.gripper)];
    if (ranks_above(candidates, c.id, c.score, g)) g = c.id;
    auto& o = result.best_per_object[model.objects[static_cast<size_t>(c.object)].id];
    if (ranks_above(candidates, c.id, c.score, o)) o = c.id;
  }
  // An object's best is certified if none of its pruned candidates' bounds
  // ranks above it (always so for the overall best's object).
  for (const auto& c : candidates) {
    if (c.eliminated != std::optional<std::string>("pruned")) continue;
    const int object = model.objects[static_cast<size_t>(c.object)].id;
    if (ranks_above(candidates, c.id, c.score, result.best_per_object[object]))
      result.best_per_object_exact[object] = false;
  }
  result.timing.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace graspcell
