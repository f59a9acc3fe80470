#include "plan/plan.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "plan/criteria.hpp"
#include "core/clock.hpp"
#include "core/worker_pool.hpp"

namespace graspcell {
namespace {

/// Candidates refined together between two updates of the bests when
/// pruning. A constant (not the thread count), so which candidates are pruned
/// never depends on the threads; the bests do not depend on it at all.
constexpr size_t kPruneBatch = 16;

/// Candidates evaluated together between two cancellation points of an exhaustive plan.
constexpr size_t kExhaustiveBatch = 64;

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

/// Throws on parameters plan() cannot work with.
void validate(const CriteriaWeights& weights, const PlanParams& params, const ApproachPath& path) {
  if (params.pad_rays_across < 1 || params.pad_rays_along < 1)
    throw std::invalid_argument("plan: pad ray counts must be >= 1, got " + std::to_string(params.pad_rays_across) +
                                " x " + std::to_string(params.pad_rays_along));
  if (params.threads < 0 || !(params.tip_clearance >= 0.0))
    throw std::invalid_argument("plan: need threads >= 0 and tip_clearance >= 0, got " +
                                std::to_string(params.threads) + ", " + std::to_string(params.tip_clearance));
  if (!(path.pregrasp_offset >= 0.0 && path.lift_height >= 0.0))
    throw std::invalid_argument("plan: need pregrasp_offset >= 0 and lift_height >= 0, got " +
                                std::to_string(path.pregrasp_offset) + ", " + std::to_string(path.lift_height));
  weighted_score(CriteriaScores{}, weights.weights);  // throws on a zero weight sum
}

/// The refinement of one plan's candidates: the inputs, the candidates
/// (written in place) and the work counters. Each candidate is refined on
/// its own and written to its own slot, so the result does not depend on the
/// thread count or the schedule.
class Refinement {
 public:
  Refinement(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
             const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights, const PlanParams& params,
             const ApproachPath& path, const CancelToken* cancel, std::vector<Candidate>& candidates,
             PlanTiming& timing)
      : model_(model),
        grippers_(grippers),
        obstacles_(obstacles),
        weights_(weights),
        params_(params),
        path_(path),
        cancel_(cancel),
        candidates_(candidates),
        timing_(timing),
        bounds_(plan_detail::model_bounds(model)),
        coarse_(candidates.size()),
        pool_(thread_count(params)) {}

  /// Fully evaluates every candidate not already eliminated.
  void run_exhaustive() {
    const std::vector<int> live = live_candidates();
    for (size_t first = 0; first < live.size(); first += kExhaustiveBatch) {
      check_cancelled(cancel_, "in the plan stage");
      const size_t count = std::min(kExhaustiveBatch, live.size() - first);
      pool_.run(count, [&](size_t i) { evaluate(live[first + i]); });
    }
    timing_.candidates_evaluated = timing_.candidates_coarse = static_cast<int>(live.size());
  }

  /// Bounds every live candidate cheaply, then refines them best bound first
  /// in fixed batches: a candidate is refined one stage (coarse, then full)
  /// only if its bound could rank above the best so far of its gripper;
  /// otherwise neither that best nor the overall best can be it, and it is
  /// eliminated as Pruned.
  void run_pruned() {
    const std::vector<int> live = live_candidates();
    bound_cheaply(live);
    std::set<std::pair<double, int>, BoundOrder> queue;
    for (int id : live)
      if (!candidate(id).eliminated) queue.emplace(candidate(id).score, id);
    std::vector<std::optional<int>> best_gripper(grippers_.size());
    std::vector<int> batch;
    while (!queue.empty()) {
      check_cancelled(cancel_, "in the plan stage");
      next_batch(queue, best_gripper, batch);
      refine_batch(batch, queue, best_gripper);
    }
  }

 private:
  static size_t thread_count(const PlanParams& params) {
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    return params.threads > 0 ? static_cast<size_t>(params.threads) : std::min(hw, 2u);
  }

  Candidate& candidate(int id) { return candidates_[static_cast<size_t>(id)]; }

  /// Ids of the candidates not eliminated at generation.
  std::vector<int> live_candidates() const {
    std::vector<int> live;
    for (const auto& c : candidates_)
      if (!c.eliminated) live.push_back(c.id);
    return live;
  }

  /// Full evaluation of candidate `id` (from its coarse stage, if any): every
  /// criterion, the score, and the first elimination that applies.
  /// wrench_quality (a 6-D hull, costly) only for a candidate that survives
  /// collision, no_contact and clearance, and only when the weights weigh it;
  /// otherwise it stays NaN (complete_wrench_quality() fills it in later).
  void evaluate(int id) {
    Candidate& c = candidate(id);
    const GripperSpec& gripper = grippers_[c.gripper];
    const ModelObject& object = model_.objects[c.object];
    const plan_detail::Evaluation e = plan_detail::evaluate_criteria(
        model_, bounds_, object, obstacles_, gripper, c.grasp.X_WG, c.grasp.opening, params_,
        weights_.contact_tolerance, coarse_[id].get(), path_);
    coarse_[id].reset();
    c.bound = false;
    c.values = e.values;
    c.eliminated.reset();
    if (c.values.collision) {
      c.eliminated = plan_detail::collision_elimination(e.collision);
    } else if (!e.contact) {
      c.eliminated = Elimination::NoContact;
    } else if (c.values.clearance < weights_.clearance_min) {
      c.eliminated = Elimination::Clearance;
    } else if (weights_.weights.wrench_quality > 0.0) {
      c.values.wrench_quality =
          plan_detail::wrench_quality(object, e.faces, gripper.friction, weights_.contact_tolerance);
    }
    c.scores = normalise(c.values, weights_, gripper.interface);
    c.score = weighted_score(c.scores, weights_.weights);
    if (!c.eliminated && c.score <= weights_.min_score) c.eliminated = Elimination::BelowMinScore;
  }

  /// Cheap stage: the pose-only criteria and the extrusions in reach bound
  /// each candidate's score (recorded as its scores and score until it is
  /// refined); a gripper below the platform is a collision without further work.
  void bound_cheaply(const std::vector<int>& live) {
    cheap_.resize(candidates_.size());
    pool_.run(live.size(), [&](size_t i) {
      Candidate& c = candidate(live[i]);
      const ModelObject& object = model_.objects[c.object];
      const GripperSpec& gripper = grippers_[c.gripper];
      c.bound = true;
      c.values = plan_detail::pose_criteria(object, c.grasp.X_WG);
      const int reach = plan_detail::reachable_extrusions(object, gripper, c.grasp.X_WG, c.grasp.opening);
      CriteriaValues& optimistic = cheap_[static_cast<size_t>(c.id)];
      optimistic = plan_detail::cheap_optimistic(c.values, reach, weights_);
      c.scores = normalise(optimistic, weights_, gripper.interface);
      c.score = weighted_score(c.scores, weights_.weights);
      if (plan_detail::below_platform(gripper, c.grasp.X_WG, c.grasp.opening)) {
        c.values.collision = true;
        c.eliminated = Elimination::Collision;
      }
    });
  }

  /// The coarse stage of candidate `id`: exact collision, coarse rays, a
  /// tighter bound; exact eliminations where the coarse rays already decide
  /// them, else the stage is kept for the full evaluation.
  void refine(int id) {
    Candidate& c = candidate(id);
    const GripperSpec& gripper = grippers_[c.gripper];
    auto stage = std::make_unique<plan_detail::CoarseStage>(plan_detail::coarse_stage(
        model_, bounds_, model_.objects[c.object], obstacles_, gripper, c.grasp.X_WG, c.grasp.opening, params_,
        weights_.contact_tolerance, cheap_[static_cast<size_t>(id)], path_));
    c.scores = normalise(stage->optimistic, weights_, gripper.interface);
    c.score = weighted_score(c.scores, weights_.weights);
    if (stage->collision != plan_detail::CollisionPhase::None) {
      c.values.collision = true;
      c.eliminated = plan_detail::collision_elimination(stage->collision);
    } else if (stage->contact && stage->clearance_upper < weights_.clearance_min) {
      c.eliminated = Elimination::Clearance;  // contact is certain and the clearance can only be smaller
    } else {
      coarse_[id] = std::move(stage);
    }
  }

  /// Takes up to kPruneBatch candidates off the queue, best bound first,
  /// into `batch`; those that cannot rank above their gripper's best are
  /// eliminated as Pruned instead.
  void next_batch(std::set<std::pair<double, int>, BoundOrder>& queue,
                  const std::vector<std::optional<int>>& best_gripper, std::vector<int>& batch) {
    batch.clear();
    while (batch.size() < kPruneBatch && !queue.empty()) {
      const int id = queue.begin()->second;
      queue.erase(queue.begin());
      Candidate& c = candidate(id);
      if (c.score > weights_.min_score && ranks_above(candidates_, id, c.score, best_gripper[c.gripper])) {
        batch.push_back(id);
      } else {
        c.eliminated = Elimination::Pruned;
        coarse_[id].reset();
        ++timing_.candidates_pruned;
      }
    }
  }

  /// Refines each candidate of `batch` one stage in parallel, then updates
  /// the gripper bests with the fully evaluated ones and queues the coarse
  /// ones again with their tighter bounds.
  void refine_batch(const std::vector<int>& batch, std::set<std::pair<double, int>, BoundOrder>& queue,
                    std::vector<std::optional<int>>& best_gripper) {
    was_coarse_.assign(batch.size(), 0);
    for (size_t i = 0; i < batch.size(); ++i) was_coarse_[i] = coarse_[batch[i]] != nullptr;
    pool_.run(batch.size(), [&](size_t i) {
      if (was_coarse_[i]) {
        evaluate(batch[i]);
      } else {
        refine(batch[i]);
      }
    });
    for (size_t i = 0; i < batch.size(); ++i) {
      const int id = batch[i];
      const Candidate& c = candidate(id);
      if (was_coarse_[i]) {
        ++timing_.candidates_evaluated;
        if (!c.eliminated && ranks_above(candidates_, id, c.score, best_gripper[c.gripper]))
          best_gripper[c.gripper] = id;
      } else {
        ++timing_.candidates_coarse;
        if (!c.eliminated) queue.emplace(c.score, id);
      }
    }
  }

  const SurfaceModel& model_;
  const std::vector<GripperSpec>& grippers_;
  const std::vector<ObstacleSpec>& obstacles_;
  const CriteriaWeights& weights_;
  const PlanParams& params_;
  const ApproachPath& path_;
  const CancelToken* cancel_;
  std::vector<Candidate>& candidates_;
  PlanTiming& timing_;
  const plan_detail::ModelBounds bounds_;
  /// Coarse stages of candidates waiting for their full evaluation (pruning only).
  std::vector<std::unique_ptr<plan_detail::CoarseStage>> coarse_;
  std::vector<CriteriaValues> cheap_;  ///< per candidate: optimistic raw values of the cheap stage
  std::vector<char> was_coarse_;       ///< per batch entry: its coarse stage was done before the batch
  WorkerPool pool_;
};

/// The best accepted candidate overall, per gripper and per object; an
/// object's best is certified if none of its pruned candidates' bounds ranks
/// above it (always so for the overall best's object); a bound at or below
/// min_score cannot be accepted at all.
void choose_bests(const SurfaceModel& model, size_t gripper_count, const CriteriaWeights& weights,
                  PlanResult& result) {
  const std::vector<Candidate>& candidates = result.candidates;
  result.best_per_gripper.assign(gripper_count, std::nullopt);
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
  for (const auto& c : candidates) {
    if (c.eliminated != Elimination::Pruned || c.score <= weights.min_score) continue;
    const int object = model.objects[static_cast<size_t>(c.object)].id;
    if (ranks_above(candidates, c.id, c.score, result.best_per_object[object]))
      result.best_per_object_exact[object] = false;
  }
}

}  // namespace

PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights) {
  return plan(model, grippers, obstacles, weights, PlanParams{});
}

PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights,
                const PlanParams& params) {
  return plan(model, grippers, obstacles, weights, params, approach_path(LiftProtocol{}));
}

PlanResult plan(const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                const std::vector<ObstacleSpec>& obstacles, const CriteriaWeights& weights,
                const PlanParams& params, const ApproachPath& path, const CancelToken* cancel) {
  const auto start = std::chrono::steady_clock::now();
  validate(weights, params, path);
  PlanResult result;
  result.candidates = plan_detail::generate_candidates(model, grippers, params);
  {
    Refinement refinement(model, grippers, obstacles, weights, params, path, cancel, result.candidates,
                          result.timing);
    if (params.exhaustive) {
      refinement.run_exhaustive();
    } else {
      refinement.run_pruned();
    }
  }
  choose_bests(model, grippers.size(), weights, result);
  result.timing.ms = ms_since(start);
  return result;
}

void complete_wrench_quality(PlanResult& result, const SurfaceModel& model, const std::vector<GripperSpec>& grippers,
                             const CriteriaWeights& weights, const PlanParams& params, const std::vector<int>& ids,
                             const CancelToken* cancel) {
  for (const int id : ids) {
    check_cancelled(cancel, "in the plan stage");
    Candidate& c = result.candidates.at(static_cast<std::size_t>(id));
    const bool scored = !c.eliminated || *c.eliminated == Elimination::BelowMinScore;
    if (c.bound || !scored || !std::isnan(c.values.wrench_quality)) continue;
    const GripperSpec& gripper = grippers.at(static_cast<std::size_t>(c.gripper));
    const ModelObject& object = model.objects.at(static_cast<std::size_t>(c.object));
    const auto faces = plan_detail::probe_pads(object, gripper, c.grasp.X_WG, c.grasp.opening, params);
    c.values.wrench_quality = plan_detail::wrench_quality(object, faces, gripper.friction, weights.contact_tolerance);
    c.scores = normalise(c.values, weights, gripper.interface);
    c.score = weighted_score(c.scores, weights.weights);
  }
}

}  // namespace graspcell
