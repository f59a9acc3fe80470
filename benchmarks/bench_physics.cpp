// Lift-trial and settle timings of the physics stage. Real-time factor =
// simulated s / wall s per iteration (per trial for BM_LiftTrial, summed over
// threads for BM_TrialsOnThreads).
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include "physics/physics.hpp"
#include "scene/load.hpp"

namespace graspcell {
namespace {

/// The shipped demo scene (scenes/demo.yaml): box 0.06 x 0.04 x 0.05 m,
/// 0.2 kg, and cylinder r 0.03 m, h 0.08 m, 0.25 kg, on the 0.6 m platform.
Scene demo_scene() { return load_scene(std::filesystem::path(GRASPCELL_SOURCE_DIR) / "scenes/demo.yaml"); }

/// Centred top grasp on the demo box, tips 5 mm above the platform.
Grasp box_grasp(const SettledScene& st, const GripperSpec& g) {
  Grasp grasp;
  grasp.X_WG = Eigen::Isometry3d::Identity();
  grasp.X_WG.linear().col(0) = -Eigen::Vector3d::UnitX();
  grasp.X_WG.linear().col(1) = Eigen::Vector3d::UnitY();
  grasp.X_WG.linear().col(2) = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d c = st.X_WO[0].translation();
  grasp.X_WG.translation() = Eigen::Vector3d(c.x(), c.y(), g.finger_length / 2 + 0.005);
  grasp.opening = 0.06;
  return grasp;
}

/// Top grasp on the demo cylinder (origin 0.07 m up, opening 0.08 m).
Grasp cylinder_grasp(const SettledScene& st) {
  Grasp grasp;
  grasp.X_WG = Eigen::Isometry3d::Identity();
  grasp.X_WG.linear().col(0) = -Eigen::Vector3d::UnitX();
  grasp.X_WG.linear().col(1) = Eigen::Vector3d::UnitY();
  grasp.X_WG.linear().col(2) = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d c = st.X_WO[1].translation();
  grasp.X_WG.translation() = Eigen::Vector3d(c.x(), c.y(), 0.07);
  grasp.opening = 0.08;
  return grasp;
}

/// Args: step rate (1/s), solver iterations, shake (0/1), object (0 box, 1 cylinder).
void BM_LiftTrial(benchmark::State& state) {
  const Scene scene = demo_scene();
  const SettledScene st = settle(scene, SettleParams{});
  const GripperSpec g;
  LiftProtocol p;
  p.time_step = 1.0 / static_cast<double>(state.range(0));
  p.solver_iterations = static_cast<int>(state.range(1));
  p.shake_enabled = state.range(2) != 0;
  const Grasp grasp = state.range(3) == 0 ? box_grasp(st, g) : cylinder_grasp(st);
  double sim_s = 0.0;
  double wall_s = 0.0;
  bool success = true;
  for (auto _ : state) {
    const LiftOutcome out = run_lift_trial(scene, st, g, grasp, p);
    benchmark::DoNotOptimize(out.slip_mm);
    sim_s += out.sim_s;
    wall_s += out.wall_ms / 1000.0;
    success = success && out.success;
  }
  state.counters["real_time_factor"] = wall_s > 0.0 ? sim_s / wall_s : 0.0;
  state.counters["sim_s"] = sim_s / static_cast<double>(state.iterations());
  state.counters["success"] = success ? 1.0 : 0.0;
}
BENCHMARK(BM_LiftTrial)
    ->ArgNames({"rate", "iters", "shake", "cyl"})
    ->Args({240, 20, 1, 0})
    ->Args({240, 10, 1, 0})
    ->Args({240, 20, 0, 0})
    ->Args({240, 10, 0, 0})
    ->Args({1000, 20, 1, 0})
    ->Args({240, 20, 1, 1})
    ->Args({240, 10, 1, 1})
    ->Unit(benchmark::kMillisecond);

/// Eight box trials (default protocol) per iteration on `jobs` std::threads,
/// each trial its own world, as `graspcell execute --jobs` runs them.
/// trials_per_s of jobs 2 over jobs 1 is the parallel speed-up.
void BM_TrialsOnThreads(benchmark::State& state) {
  const Scene scene = demo_scene();
  const SettledScene st = settle(scene, SettleParams{});
  const GripperSpec g;
  const LiftProtocol p;
  const Grasp grasp = box_grasp(st, g);
  const int jobs = static_cast<int>(state.range(0));
  constexpr int kTrials = 8;
  double sim_s = 0.0;
  for (auto _ : state) {
    std::vector<double> sims(kTrials, 0.0);
    std::atomic<int> next{0};
    auto work = [&]() {
      for (int i = next++; i < kTrials; i = next++) sims[static_cast<std::size_t>(i)] = run_lift_trial(scene, st, g, grasp, p).sim_s;
    };
    std::vector<std::thread> threads;
    for (int t = 1; t < jobs; ++t) threads.emplace_back(work);
    work();
    for (std::thread& t : threads) t.join();
    for (double s : sims) sim_s += s;
  }
  state.counters["trials_per_s"] =
      benchmark::Counter(static_cast<double>(kTrials) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["real_time_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrialsOnThreads)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_SettleDemo(benchmark::State& state) {
  const Scene scene = demo_scene();
  double sim_s = 0.0;
  double wall_s = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const SettledScene st = settle(scene, SettleParams{});
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(st.X_WO.data());
    sim_s += st.settle_time;
  }
  state.counters["settle_time_s"] = sim_s / static_cast<double>(state.iterations());
  state.counters["real_time_factor"] = wall_s > 0.0 ? sim_s / wall_s : 0.0;
}
BENCHMARK(BM_SettleDemo)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace graspcell

BENCHMARK_MAIN();
