#pragma once
/// Two calls timed against each other in one loop (BM_PlanCloudPaired,
/// BM_PlanPaired): each iteration runs both once, in an order drawn per pair
/// from a fixed seed, so that a slow spell of the host falls on both alike.
#include <benchmark/benchmark.h>
#include <time.h>

#include <chrono>
#include <random>
#include <string>

namespace graspcell {

/// The process's CPU time (all its threads), ms.
inline double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

/// Wall and process CPU time spent in one kind of call, summed (ms).
struct Spent {
  double wall_ms = 0, cpu_ms = 0;
};

/// Runs `baseline` and `measured` once each per iteration of `state`, in a
/// seeded random order, and sets counters: `<baseline_name>_ms` and
/// `<measured_name>_ms` (mean wall time per call), `overhead_pct` = 100 x
/// (sum measured / sum baseline - 1) of wall time, `cpu_overhead_pct` the
/// same of the process's CPU time, which waits for no scheduler.
template <typename Baseline, typename Measured>
void run_paired(benchmark::State& state, const std::string& baseline_name, const Baseline& baseline,
                const std::string& measured_name, const Measured& measured) {
  const auto timed = [](const auto& call, Spent& spent) {
    const double cpu_start = process_cpu_ms();
    const auto start = std::chrono::steady_clock::now();
    call();
    spent.wall_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    spent.cpu_ms += process_cpu_ms() - cpu_start;
  };
  std::mt19937 order(7);
  Spent base, meas;
  for (auto _ : state) {
    if (order() % 2 == 0) {
      timed(baseline, base);
      timed(measured, meas);
    } else {
      timed(measured, meas);
      timed(baseline, base);
    }
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters[baseline_name + "_ms"] = base.wall_ms / n;
  state.counters[measured_name + "_ms"] = meas.wall_ms / n;
  state.counters["overhead_pct"] = 100.0 * (meas.wall_ms / base.wall_ms - 1.0);
  state.counters["cpu_overhead_pct"] = 100.0 * (meas.cpu_ms / base.cpu_ms - 1.0);
}

}  // namespace graspcell
