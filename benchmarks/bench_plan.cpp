/// Plan-stage benchmarks. On the demo model (box + 24-gon cylinder, default
/// gripper): whole plan() in candidates per second, candidate generation, and
/// the cost of each criterion on one top grasp of the cylinder. On the
/// five-object model of the tests (layered, jittered boxes): one candidate's
/// full evaluation and plan() with and without pruning. On a real
/// five-object model (tests/plan/real_scenes.hpp, seed 1: rendered, SGBM,
/// modelled once, outside the timed loops) with the three shipped grippers:
/// candidates per second of each criterion function over all its
/// candidates, plan() pruned vs exhaustive on 1 and 2 threads, at the grasp
/// pose only vs along the lift trial's path, and the stereo
/// stage on the same frame (for the plan / stereo ratio). Finally the worker
/// pool against spawning threads per batch, as plan() did before.
#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

#include "../tests/plan/fixtures.hpp"
#include "../tests/plan/real_scenes.hpp"
#include "context.hpp"
#include "core/worker_pool.hpp"

namespace graspcell {
namespace {

using namespace plan_detail;

/// The shipped protocol's path, as the loop passes it to plan().
const ApproachPath kPath = approach_path(LiftProtocol{});

struct Demo {
  SurfaceModel model = test::demo_model();
  GripperSpec gripper = test::default_gripper();
  PlanParams params;
  /// Top grasp on the cylinder's segment 0 (not eliminated in the demo).
  Eigen::Isometry3d X_WG = *candidate_pose(model.objects[1], 0, 0, GraspKind::Top, gripper, params);
  std::vector<FaceProbe> faces = probe_pads(model.objects[1], gripper, X_WG, gripper.opening_max, params);
};

const Demo& demo() {
  static const Demo d;
  return d;
}

/// path 0: criterion 1 at the grasp pose only (a zero-length path, as
/// before the approach was checked); 1: along the shipped protocol's path.
void BM_Plan(benchmark::State& state) {
  const Demo& d = demo();
  PlanParams p;
  p.threads = static_cast<int>(state.range(0));
  const ApproachPath path = state.range(1) ? kPath : ApproachPath{};
  size_t n = 0;
  for (auto _ : state) {
    const PlanResult r = plan(d.model, {d.gripper}, {}, CriteriaWeights{}, p, path);
    n = r.candidates.size();
    benchmark::DoNotOptimize(r.best);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
  state.counters["candidates"] = static_cast<double>(n);
}
BENCHMARK(BM_Plan)
    ->Args({1, 0})->Args({1, 1})->Args({2, 0})->Args({2, 1})
    ->ArgNames({"threads", "path"})->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_GenerateCandidates(benchmark::State& state) {
  const Demo& d = demo();
  for (auto _ : state) benchmark::DoNotOptimize(generate_candidates(d.model, {d.gripper}, d.params));
}
BENCHMARK(BM_GenerateCandidates);

void BM_Collision(benchmark::State& state) {
  const Demo& d = demo();
  for (auto _ : state) benchmark::DoNotOptimize(collision(d.model, {}, d.gripper, d.X_WG, d.gripper.opening_max));
}
BENCHMARK(BM_Collision);

void BM_ProbePads(benchmark::State& state) {
  const Demo& d = demo();
  for (auto _ : state)
    benchmark::DoNotOptimize(probe_pads(d.model.objects[1], d.gripper, d.X_WG, d.gripper.opening_max, d.params));
  state.counters["rays"] = 3.0 * d.params.pad_rays_across * d.params.pad_rays_along;
}
BENCHMARK(BM_ProbePads);

void BM_Clearance(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(clearance(demo().faces));
}
BENCHMARK(BM_Clearance);

void BM_CentroidDistance(benchmark::State& state) {
  const Demo& d = demo();
  for (auto _ : state) benchmark::DoNotOptimize(centroid_distance(d.model.objects[1], d.X_WG));
}
BENCHMARK(BM_CentroidDistance);

void BM_GraspHeight(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(grasp_height(demo().X_WG));
}
BENCHMARK(BM_GraspHeight);

void BM_AngleStddev(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(angle_stddev(demo().faces));
}
BENCHMARK(BM_AngleStddev);

void BM_ClearanceDeviation(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(clearance_deviation(demo().faces));
}
BENCHMARK(BM_ClearanceDeviation);

void BM_SurfaceContact(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(surface_contact(demo().faces, 0.003));
}
BENCHMARK(BM_SurfaceContact);

void BM_FrictionAlignment(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(friction_alignment(demo().faces, 0.8, 0.003));
}
BENCHMARK(BM_FrictionAlignment);

void BM_GravityTorque(benchmark::State& state) {
  const Demo& d = demo();
  for (auto _ : state) benchmark::DoNotOptimize(gravity_torque(d.model.objects[1], d.X_WG));
}
BENCHMARK(BM_GravityTorque);

struct FiveObjects {
  SurfaceModel model = test::five_object_model();
  std::vector<GripperSpec> grippers{test::default_gripper()};
  std::vector<Candidate> candidates = generate_candidates(model, grippers, PlanParams{});
  ModelBounds bounds = model_bounds(model);
};

const FiveObjects& five() {
  static const FiveObjects f;
  return f;
}

/// Full evaluation of every candidate in turn (items = candidates), and the
/// cheap stage of pruning alone (pose criteria, reach, bound, platform test).
void BM_CandidateCost(benchmark::State& state) {
  const FiveObjects& f = five();
  const bool cheap = state.range(0) == 1;
  const CriteriaWeights w;
  const PlanParams p;
  for (auto _ : state) {
    for (const Candidate& c : f.candidates) {
      const ModelObject& o = f.model.objects[c.object];
      const GripperSpec& g = f.grippers[c.gripper];
      if (cheap) {
        const CriteriaValues v = pose_criteria(o, c.grasp.X_WG);
        const int reach = reachable_extrusions(o, g, c.grasp.X_WG, c.grasp.opening);
        benchmark::DoNotOptimize(score_upper_bound(v, reach, w, g.interface));
        benchmark::DoNotOptimize(below_platform(g, c.grasp.X_WG, c.grasp.opening));
      } else {
        benchmark::DoNotOptimize(evaluate_criteria(f.model, f.bounds, o, {}, g, c.grasp.X_WG, c.grasp.opening, p,
                                                   w.contact_tolerance, nullptr, kPath));
      }
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * f.candidates.size()));
}
BENCHMARK(BM_CandidateCost)->Arg(0)->Arg(1)->ArgName("cheap_stage")->Unit(benchmark::kMicrosecond);

/// What time_pruning measured: seconds per iteration of each plan() and the
/// work counts of the last ones.
struct PruningRun {
  double pruned_s = 0.0, exhaustive_s = 0.0;
  PlanTiming pruned, exhaustive;
  size_t candidates = 0;  ///< of the pruned plan
};

/// plan() pruned and exhaustive on `range(0)` threads, timed in the same
/// iteration so their ratio is measured under the same load; the bests must
/// agree. Sets the counters evaluated_pruned, evaluated_exhaustive,
/// pruned_ms, exhaustive_ms and time_ratio.
PruningRun time_pruning(benchmark::State& state, const SurfaceModel& model, const std::vector<GripperSpec>& grippers) {
  PlanParams pruned, exhaustive;
  pruned.threads = exhaustive.threads = static_cast<int>(state.range(0));
  exhaustive.exhaustive = true;
  PruningRun run;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult a = plan(model, grippers, {}, CriteriaWeights{}, pruned);
    const auto t1 = std::chrono::steady_clock::now();
    const PlanResult b = plan(model, grippers, {}, CriteriaWeights{}, exhaustive);
    const auto t2 = std::chrono::steady_clock::now();
    if (a.best != b.best || a.best_per_gripper != b.best_per_gripper)
      state.SkipWithError("pruned and exhaustive bests differ");
    run.pruned_s += std::chrono::duration<double>(t1 - t0).count();
    run.exhaustive_s += std::chrono::duration<double>(t2 - t1).count();
    run.pruned = a.timing;
    run.exhaustive = b.timing;
    run.candidates = a.candidates.size();
  }
  const double k = static_cast<double>(state.iterations());
  run.pruned_s /= k;
  run.exhaustive_s /= k;
  state.counters["evaluated_pruned"] = run.pruned.candidates_evaluated;
  state.counters["evaluated_exhaustive"] = run.exhaustive.candidates_evaluated;
  state.counters["pruned_ms"] = 1e3 * run.pruned_s;
  state.counters["exhaustive_ms"] = 1e3 * run.exhaustive_s;
  state.counters["time_ratio"] = run.pruned_s / run.exhaustive_s;
  return run;
}

/// plan() on the five-object model, pruned and exhaustive (time_pruning).
void BM_PlanPruningRatio(benchmark::State& state) {
  const FiveObjects& f = five();
  time_pruning(state, f.model, f.grippers);
  state.counters["candidates"] = static_cast<double>(f.candidates.size());
}
BENCHMARK(BM_PlanPruningRatio)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

/// The real five-object model, the stereo frame it was built from (rendered
/// once) and its candidates.
struct RealFive {
  test::SensedScene sensed;
  std::vector<GripperSpec> grippers = test::shipped_grippers();
  std::vector<Candidate> candidates;  ///< not eliminated as degenerate or by the platform test
  ModelBounds bounds;
  RealFive() {
    const Scene scene = test::load_scene_text(test::seeded_scene_yaml(1), "bench_plan");
    Loop loop;
    sensed = test::sense_scene(scene, loop);
    bounds = model_bounds(sensed.model);
    for (const Candidate& c : generate_candidates(sensed.model, grippers, PlanParams{}))
      if (!c.eliminated && !below_platform(grippers[c.gripper], c.grasp.X_WG, c.grasp.opening)) candidates.push_back(c);
  }
  const ModelObject& object(const Candidate& c) const { return sensed.model.objects[c.object]; }
  const GripperSpec& gripper(const Candidate& c) const { return grippers[c.gripper]; }
};

const RealFive& real_five() {
  static const RealFive f;
  return f;
}

/// Runs `f` on every candidate of the real model per iteration: items/s =
/// candidates per second of that function.
template <typename F>
void per_candidate(benchmark::State& state, F&& f) {
  const RealFive& r = real_five();
  for (auto _ : state)
    for (const Candidate& c : r.candidates) f(r, c);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * r.candidates.size()));
  state.counters["candidates"] = static_cast<double>(r.candidates.size());
}

/// Full pad probes of every candidate, kept for the ray-reading criteria.
const std::vector<std::vector<FaceProbe>>& real_probes() {
  static const std::vector<std::vector<FaceProbe>> probes = [] {
    const RealFive& r = real_five();
    std::vector<std::vector<FaceProbe>> p;
    for (const Candidate& c : r.candidates)
      p.push_back(probe_pads(r.object(c), r.gripper(c), c.grasp.X_WG, c.grasp.opening, PlanParams{}));
    return p;
  }();
  return probes;
}

template <typename F>
void per_probe(benchmark::State& state, F&& f) {
  const auto& probes = real_probes();
  for (auto _ : state)
    for (const auto& faces : probes) benchmark::DoNotOptimize(f(faces));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * probes.size()));
}

void BM_Real_PoseCriteria(benchmark::State& state) {
  per_candidate(state, [](const RealFive& r, const Candidate& c) {
    benchmark::DoNotOptimize(pose_criteria(r.object(c), c.grasp.X_WG));
  });
}
BENCHMARK(BM_Real_PoseCriteria);

void BM_Real_ReachableExtrusions(benchmark::State& state) {
  per_candidate(state, [](const RealFive& r, const Candidate& c) {
    benchmark::DoNotOptimize(reachable_extrusions(r.object(c), r.gripper(c), c.grasp.X_WG, c.grasp.opening));
  });
}
BENCHMARK(BM_Real_ReachableExtrusions);

void BM_Real_Collision(benchmark::State& state) {
  // Arg 1: with the model's bounds precomputed (as plan() does); 0: without.
  const bool indexed = state.range(0) == 1;
  per_candidate(state, [indexed](const RealFive& r, const Candidate& c) {
    benchmark::DoNotOptimize(indexed ? collision(r.sensed.model, r.bounds, {}, r.gripper(c), c.grasp.X_WG,
                                                 c.grasp.opening)
                                     : collision(r.sensed.model, {}, r.gripper(c), c.grasp.X_WG, c.grasp.opening));
  });
}
BENCHMARK(BM_Real_Collision)->Arg(0)->Arg(1)->ArgName("bounds");

void BM_Real_ProbePads(benchmark::State& state) {
  // Arg 1: the coarse 3 x 3 samples per pad; 0: the full 5 x 7.
  const PadSamples samples = state.range(0) == 1 ? PadSamples::Coarse : PadSamples::All;
  per_candidate(state, [samples](const RealFive& r, const Candidate& c) {
    benchmark::DoNotOptimize(probe_pads(r.object(c), r.gripper(c), c.grasp.X_WG, c.grasp.opening, PlanParams{}, samples));
  });
}
BENCHMARK(BM_Real_ProbePads)->Arg(0)->Arg(1)->ArgName("coarse");

void BM_Real_Clearance(benchmark::State& state) { per_probe(state, [](const auto& f) { return clearance(f); }); }
BENCHMARK(BM_Real_Clearance);

void BM_Real_AngleStddev(benchmark::State& state) { per_probe(state, [](const auto& f) { return angle_stddev(f); }); }
BENCHMARK(BM_Real_AngleStddev);

void BM_Real_ClearanceDeviation(benchmark::State& state) {
  per_probe(state, [](const auto& f) { return clearance_deviation(f); });
}
BENCHMARK(BM_Real_ClearanceDeviation);

void BM_Real_SurfaceContact(benchmark::State& state) {
  per_probe(state, [](const auto& f) { return surface_contact(f, 0.003); });
}
BENCHMARK(BM_Real_SurfaceContact);

void BM_Real_FrictionAlignment(benchmark::State& state) {
  per_probe(state, [](const auto& f) { return friction_alignment(f, 0.8, 0.003); });
}
BENCHMARK(BM_Real_FrictionAlignment);

void BM_Real_ContactArea(benchmark::State& state) {
  per_probe(state, [](const auto& f) { return contact_area(f, GripperSpec{}, PlanParams{}, 0.003); });
}
BENCHMARK(BM_Real_ContactArea);

void BM_Real_GraspDepth(benchmark::State& state) {
  per_probe(state, [](const auto& f) { return grasp_depth(f, GripperSpec{}, PlanParams{}); });
}
BENCHMARK(BM_Real_GraspDepth);

/// Epsilon of every candidate's full probe with `edges` friction-cone edges
/// (0 without contact, as the planner skips those: the items/s are per
/// candidate probed).
void BM_Real_WrenchQuality(benchmark::State& state) {
  const RealFive& r = real_five();
  const auto& probes = real_probes();
  const int edges = static_cast<int>(state.range(0));
  for (auto _ : state)
    for (size_t i = 0; i < probes.size(); ++i) {
      const Candidate& c = r.candidates[i];
      if (has_contact(probes[i]))
        benchmark::DoNotOptimize(wrench_quality(r.object(c), probes[i], r.gripper(c).friction, 0.003, edges));
    }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * probes.size()));
}
BENCHMARK(BM_Real_WrenchQuality)->Arg(8)->Arg(6)->Arg(4)->ArgName("edges")->Unit(benchmark::kMillisecond);

void BM_Real_CoarseStage(benchmark::State& state) {
  const CriteriaWeights w;
  per_candidate(state, [&w](const RealFive& r, const Candidate& c) {
    const CriteriaValues cheap = cheap_optimistic(pose_criteria(r.object(c), c.grasp.X_WG), 1000, w);
    benchmark::DoNotOptimize(coarse_stage(r.sensed.model, r.bounds, r.object(c), {}, r.gripper(c), c.grasp.X_WG,
                                          c.grasp.opening, PlanParams{}, w.contact_tolerance, cheap, kPath));
  });
}
BENCHMARK(BM_Real_CoarseStage);

void BM_Real_FullEvaluation(benchmark::State& state) {
  per_candidate(state, [](const RealFive& r, const Candidate& c) {
    benchmark::DoNotOptimize(evaluate_criteria(r.sensed.model, r.bounds, r.object(c), {}, r.gripper(c), c.grasp.X_WG,
                                               c.grasp.opening, PlanParams{}, 0.003, nullptr, kPath));
  });
}
BENCHMARK(BM_Real_FullEvaluation);

/// plan() on the real model, pruned and exhaustive (time_pruning); counters
/// also: candidates, coarse-pruned ones and the per-candidate cost (ms of
/// each / all candidates).
void BM_Real_Plan(benchmark::State& state) {
  const RealFive& r = real_five();
  const PruningRun run = time_pruning(state, r.sensed.model, r.grippers);
  const double n = static_cast<double>(run.candidates);
  state.counters["candidates"] = n;
  state.counters["coarse_pruned"] = run.pruned.candidates_coarse;
  state.counters["us_per_candidate_pruned"] = 1e6 * run.pruned_s / n;
  state.counters["us_per_candidate_exhaustive"] = 1e6 * run.exhaustive_s / n;
}
BENCHMARK(BM_Real_Plan)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

/// The pruned plan() on the real model with criterion 1 at the grasp pose
/// only (a zero-length path) and along the shipped protocol's path, timed in
/// the same iteration: counters pose_ms, path_ms and path_ratio.
void BM_Real_PlanPath(benchmark::State& state) {
  const RealFive& r = real_five();
  PlanParams p;
  p.threads = static_cast<int>(state.range(0));
  double pose_s = 0.0, path_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(plan(r.sensed.model, r.grippers, {}, CriteriaWeights{}, p, ApproachPath{}).best);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(plan(r.sensed.model, r.grippers, {}, CriteriaWeights{}, p, kPath).best);
    const auto t2 = std::chrono::steady_clock::now();
    pose_s += std::chrono::duration<double>(t1 - t0).count();
    path_s += std::chrono::duration<double>(t2 - t1).count();
  }
  const double k = static_cast<double>(state.iterations());
  state.counters["pose_ms"] = 1e3 * pose_s / k;
  state.counters["path_ms"] = 1e3 * path_s / k;
  state.counters["path_ratio"] = path_s / pose_s;
}
BENCHMARK(BM_Real_PlanPath)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

/// The pruned plan() on the real model with its unseen space (the loop's
/// default, model: unseen_space) and with none, timed in the same
/// iteration, and unseen_space() itself (for both cameras of the rig):
/// counters free_ms, unseen_ms, unseen_ratio and space_ms.
void BM_Real_PlanUnseen(benchmark::State& state) {
  const RealFive& r = real_five();
  SurfaceModel free_model = r.sensed.model;
  free_model.unseen = UnseenSpace{};
  const CameraRig& rig = r.sensed.scene.rig;
  const std::vector<Eigen::Vector3d> cameras = {rig.X_WL.translation(), rig.X_WR().translation()};
  PlanParams p;
  p.threads = static_cast<int>(state.range(0));
  double free_s = 0.0, unseen_s = 0.0, space_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(plan(free_model, r.grippers, {}, CriteriaWeights{}, p, kPath).best);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(plan(r.sensed.model, r.grippers, {}, CriteriaWeights{}, p, kPath).best);
    const auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(unseen_space(r.sensed.model, cameras, r.sensed.scene.model.cell_size).cols);
    const auto t3 = std::chrono::steady_clock::now();
    free_s += std::chrono::duration<double>(t1 - t0).count();
    unseen_s += std::chrono::duration<double>(t2 - t1).count();
    space_s += std::chrono::duration<double>(t3 - t2).count();
  }
  const double k = static_cast<double>(state.iterations());
  state.counters["free_ms"] = 1e3 * free_s / k;
  state.counters["unseen_ms"] = 1e3 * unseen_s / k;
  state.counters["unseen_ratio"] = unseen_s / free_s;
  state.counters["space_ms"] = 1e3 * space_s / k;
  state.counters["has_unseen"] = r.sensed.model.unseen.empty() ? 0.0 : 1.0;
}
BENCHMARK(BM_Real_PlanUnseen)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

/// The stereo stage on the same frame (compute_disparity + triangulate, as
/// summary.json's timing_ms.stereo), for the plan / stereo ratio.
void BM_Real_Stereo(benchmark::State& state) {
  const RealFive& r = real_five();
  for (auto _ : state)
    benchmark::DoNotOptimize(triangulate(compute_scene_disparity(r.sensed.frame.left, r.sensed.frame.right, r.sensed.scene),
                                         r.sensed.frame.left, r.sensed.scene.rig));
}
BENCHMARK(BM_Real_Stereo)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Overhead of one batch of 16 jobs of ~`range(0)` us each on 2 threads:
/// the worker pool (threads made once) against two threads spawned and
/// joined per batch (the former for_each_parallel).
void BM_BatchDispatch(benchmark::State& state) {
  const bool spawn = state.range(1) == 1;
  const auto work = std::chrono::microseconds(state.range(0));
  auto job = [&](size_t) {
    const auto until = std::chrono::steady_clock::now() + work;
    while (std::chrono::steady_clock::now() < until) {
    }
  };
  WorkerPool pool(2);
  for (auto _ : state) {
    if (spawn) {
      std::thread t([&] {
        for (size_t i = 1; i < 16; i += 2) job(i);
      });
      for (size_t i = 0; i < 16; i += 2) job(i);
      t.join();
    } else {
      pool.run(16, job);
    }
  }
}
BENCHMARK(BM_BatchDispatch)
    ->Args({0, 0})->Args({0, 1})->Args({30, 0})->Args({30, 1})
    ->ArgNames({"job_us", "spawn"})->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_NormaliseAndScore(benchmark::State& state) {
  const Demo& d = demo();
  const CriteriaValues v = evaluate_criteria(d.model, d.model.objects[1], {}, d.gripper, d.X_WG,
                                             d.gripper.opening_max, d.params, 0.003, kPath)
                               .values;
  const CriteriaWeights w;
  for (auto _ : state) benchmark::DoNotOptimize(weighted_score(normalise(v, w), w.weights));
}
BENCHMARK(BM_NormaliseAndScore);

}  // namespace
}  // namespace graspcell

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  graspcell::add_build_context();
  benchmark::AddCustomContext("model", "demo: box 0.06x0.04x0.05 + cylinder r0.03 h0.08 as a 24-gon");
  benchmark::AddCustomContext("gripper", "default (scene/gripper.hpp), 5x7 rays per pad");
  benchmark::AddCustomContext("five_object_model", "tests/plan/fixtures.hpp five_object_model(), seed 5");
  benchmark::AddCustomContext("real_five_object_model",
                              "tests/plan/real_scenes.hpp seeded_scene_yaml(1): render + SGBM + model; grippers/two_one_*.yaml");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
