/// Plan-stage benchmarks on the demo model (box + 24-gon cylinder, default
/// gripper): whole plan() in candidates per second, candidate generation, and
/// the cost of each criterion on one top grasp of the cylinder; on the
/// five-object model of the tests (layered, jittered boxes): the cost of one
/// candidate's full evaluation and plan() with and without pruning.
#include <benchmark/benchmark.h>

#include <chrono>

#include "../tests/plan/fixtures.hpp"

namespace graspcell {
namespace {

using namespace plan_detail;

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

void BM_Plan(benchmark::State& state) {
  const Demo& d = demo();
  PlanParams p;
  p.threads = static_cast<int>(state.range(0));
  size_t n = 0;
  for (auto _ : state) {
    const PlanResult r = plan(d.model, {d.gripper}, {}, CriteriaWeights{}, p);
    n = r.candidates.size();
    benchmark::DoNotOptimize(r.best);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
  state.counters["candidates"] = static_cast<double>(n);
}
BENCHMARK(BM_Plan)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMicrosecond)->UseRealTime();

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
        benchmark::DoNotOptimize(
            evaluate_criteria(f.model, o, {}, g, c.grasp.X_WG, c.grasp.opening, p, w.contact_tolerance));
      }
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * f.candidates.size()));
}
BENCHMARK(BM_CandidateCost)->Arg(0)->Arg(1)->ArgName("cheap_stage")->Unit(benchmark::kMicrosecond);

/// plan() on the five-object model, pruned and exhaustive, timed in the same
/// iteration so the ratio is measured under the same load.
void BM_PlanPruningRatio(benchmark::State& state) {
  const FiveObjects& f = five();
  PlanParams pruned, exhaustive;
  pruned.threads = exhaustive.threads = static_cast<int>(state.range(0));
  exhaustive.exhaustive = true;
  double pruned_s = 0.0, exhaustive_s = 0.0;
  PlanTiming pt, et;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult a = plan(f.model, f.grippers, {}, CriteriaWeights{}, pruned);
    const auto t1 = std::chrono::steady_clock::now();
    const PlanResult b = plan(f.model, f.grippers, {}, CriteriaWeights{}, exhaustive);
    const auto t2 = std::chrono::steady_clock::now();
    if (a.best != b.best) state.SkipWithError("pruned and exhaustive bests differ");
    pruned_s += std::chrono::duration<double>(t1 - t0).count();
    exhaustive_s += std::chrono::duration<double>(t2 - t1).count();
    pt = a.timing;
    et = b.timing;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["candidates"] = static_cast<double>(f.candidates.size());
  state.counters["evaluated_pruned"] = pt.candidates_evaluated;
  state.counters["evaluated_exhaustive"] = et.candidates_evaluated;
  state.counters["pruned_ms"] = 1e3 * pruned_s / n;
  state.counters["exhaustive_ms"] = 1e3 * exhaustive_s / n;
  state.counters["time_ratio"] = pruned_s / exhaustive_s;
}
BENCHMARK(BM_PlanPruningRatio)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_NormaliseAndScore(benchmark::State& state) {
  const Demo& d = demo();
  const CriteriaValues v = evaluate_criteria(d.model, d.model.objects[1], {}, d.gripper, d.X_WG,
                                             d.gripper.opening_max, d.params, 0.003)
                               .values;
  const CriteriaWeights w;
  for (auto _ : state) benchmark::DoNotOptimize(weighted_score(normalise(v, w), w.weights));
}
BENCHMARK(BM_NormaliseAndScore);

}  // namespace
}  // namespace graspcell

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::AddCustomContext("model", "demo: box 0.06x0.04x0.05 + cylinder r0.03 h0.08 as a 24-gon");
  benchmark::AddCustomContext("gripper", "default (scene/gripper.hpp), 5x7 rays per pad");
  benchmark::AddCustomContext("five_object_model", "tests/plan/fixtures.hpp five_object_model(), seed 5");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
