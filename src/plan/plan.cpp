#include "plan/plan.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "plan/criteria.hpp"
#include "core/worker_pool.hpp"

namespace graspcell {
namespace {

/// Candidates refined together between two updates of the bests when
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

/// Queue order: higher bound first, ties to the lower id.
struct BoundOrder {
  bool operator()(const std::pair<double, int>& a, const std::pair<double, int>& b) const {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  }
};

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
  const plan_detail::ModelBounds bounds = plan_detail::model_bounds(model);
  // Coarse stages of candidates waiting for their full evaluation (pruning only).
  std::vector<std::unique_ptr<plan_detail::CoarseStage>> coarse(candidates.size());

  // Each candidate is refined on its own and written to its own slot, so the
  // result does not depend on the thread count or the schedule.
  auto evaluate = [&](int id) {
    Candidate& c = candidates[static_cast<size_t>(id)];
    const GripperSpec& gripper = grippers[c.gripper];
    const plan_detail::Evaluation e =
        plan_detail::evaluate_criteria(model, bounds, model.objects[c.object], obstacles, gripper, c.grasp.X_WG,
                                       c.grasp.opening, params, weights.contact_tolerance, coarse[id].get());
    coarse[id].reset();
    c.bound = false;
    c.values = e.values;
    c.scores = normalise(c.values, weights, gripper.interface);
    c.score = weighted_score(c.scores, weights.weights);
    c.eliminated.reset();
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
  WorkerPool pool(threads);

  std::vector<int> live;
  for (const auto& c : candidates)
    if (!c.eliminated) live.push_back(c.id);

  if (params.exhaustive) {
    pool.run(live.size(), [&](size_t i) { evaluate(live[i]); });
    result.timing.candidates_evaluated = result.timing.candidates_coarse = static_cast<int>(live.size());
  } else {
    // Cheap stage: the pose-only criteria and the extrusions in reach bound
    // each candidate's score (recorded as its scores and score until it is
    // refined); a gripper below the platform is a collision without further work.
    std::vector<CriteriaValues> cheap(candidates.size());
    pool.run(live.size(), [&](size_t i) {
      Candidate& c = candidates[static_cast<size_t>(live[i])];
      const ModelObject& object = model.objects[c.object];
      const GripperSpec& gripper = grippers[c.gripper];
      c.bound = true;
      c.values = plan_detail::pose_criteria(object, c.grasp.X_WG);
      const int reach = plan_detail::reachable_extrusions(object, gripper, c.grasp.X_WG, c.grasp.opening);
      CriteriaValues& optimistic = cheap[static_cast<size_t>(c.id)];
      optimistic = plan_detail::cheap_optimistic(c.values, reach, weights);
      c.scores = normalise(optimistic, weights, gripper.interface);
      c.score = weighted_score(c.scores, weights.weights);
      if (plan_detail::below_platform(gripper, c.grasp.X_WG, c.grasp.opening)) {
        c.values.collision = true;
        c.eliminated = "collision";
      }
    });
    // The coarse stage: exact collision, coarse rays, a tighter bound; exact
    // eliminations where the coarse rays already decide them.
    auto refine = [&](int id) {
      Candidate& c = candidates[static_cast<size_t>(id)];
      const GripperSpec& gripper = grippers[c.gripper];
      auto stage = std::make_unique<plan_detail::CoarseStage>(plan_detail::coarse_stage(
          model, bounds, model.objects[c.object], obstacles, gripper, c.grasp.X_WG, c.grasp.opening, params,
          weights.contact_tolerance, cheap[static_cast<size_t>(id)]));
      c.scores = normalise(stage->optimistic, weights, gripper.interface);
      c.score = weighted_score(c.scores, weights.weights);
      if (stage->collision) {
        c.values.collision = true;
        c.eliminated = "collision";
      } else if (stage->contact && stage->clearance_upper < weights.clearance_min) {
        c.eliminated = "clearance";  // contact is certain and the clearance can only be smaller
      } else {
        coarse[id] = std::move(stage);
      }
    };
    std::set<std::pair<double, int>, BoundOrder> queue;
    for (int id : live)
      if (!candidates[static_cast<size_t>(id)].eliminated) queue.emplace(candidates[static_cast<size_t>(id)].score, id);
    // Best bound first, in fixed batches: a candidate is refined one stage
    // (coarse, then full) only if its bound could rank above the best so far
    // of its gripper; otherwise neither that best nor the overall best can be it.
    std::vector<std::optional<int>> best_gripper(grippers.size());
    std::vector<int> batch;
    std::vector<char> was_coarse;
    while (!queue.empty()) {
      batch.clear();
      while (batch.size() < kPruneBatch && !queue.empty()) {
        const int id = queue.begin()->second;
        queue.erase(queue.begin());
        Candidate& c = candidates[static_cast<size_t>(id)];
        if (c.score > weights.min_score && ranks_above(candidates, id, c.score, best_gripper[c.gripper])) {
          batch.push_back(id);
        } else {
          c.eliminated = "pruned";
          coarse[id].reset();
          ++result.timing.candidates_pruned;
        }
      }
      was_coarse.assign(batch.size(), 0);
      for (size_t i = 0; i < batch.size(); ++i) was_coarse[i] = coarse[batch[i]] != nullptr;
      pool.run(batch.size(), [&](size_t i) {
        if (was_coarse[i]) {
          evaluate(batch[i]);
        } else {
          refine(batch[i]);
        }
      });
      for (size_t i = 0; i < batch.size(); ++i) {
        const int id = batch[i];
        const Candidate& c = candidates[static_cast<size_t>(id)];
        if (was_coarse[i]) {
          ++result.timing.candidates_evaluated;
          if (!c.eliminated && ranks_above(candidates, id, c.score, best_gripper[c.gripper]))
            best_gripper[c.gripper] = id;
        } else {
          ++result.timing.candidates_coarse;
          if (!c.eliminated) queue.emplace(c.score, id);
        }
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
  // ranks above it (always so for the overall best's object); a bound at or
  // below min_score cannot be accepted at all.
  for (const auto& c : candidates) {
    if (c.eliminated != std::optional<std::string>("pruned") || c.score <= weights.min_score) continue;
    const int object = model.objects[static_cast<size_t>(c.object)].id;
    if (ranks_above(candidates, c.id, c.score, result.best_per_object[object]))
      result.best_per_object_exact[object] = false;
  }
  result.timing.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace graspcell
