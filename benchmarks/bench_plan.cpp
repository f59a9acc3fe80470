/// Plan-stage benchmarks on the demo model (box + 24-gon cylinder, default
/// gripper): whole plan() in candidates per second, candidate generation, and
/// the cost of each criterion on one top grasp of the cylinder.
#include <benchmark/benchmark.h>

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
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
