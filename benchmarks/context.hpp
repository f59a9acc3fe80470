#pragma once
/// What every benchmark's context records beside Google Benchmark's own (host
/// name, CPUs, caches, load): the graspcell version and the git revision it
/// was built from (core/version.hpp), as `graspcell --version` says them.
#include <benchmark/benchmark.h>

#include "core/version.hpp"

namespace graspcell {

/// Adds "graspcell_version" and "graspcell_git_revision" to the context.
inline void add_build_context() {
  benchmark::AddCustomContext("graspcell_version", version());
  benchmark::AddCustomContext("graspcell_git_revision", git_revision());
}

/// BENCHMARK_MAIN()'s body with add_build_context(), for a main that sets
/// something up first; returns main's exit status.
inline int run_benchmarks(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  add_build_context();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace graspcell

/// BENCHMARK_MAIN() with add_build_context().
#define GRASPCELL_BENCHMARK_MAIN() \
  int main(int argc, char** argv) { return graspcell::run_benchmarks(argc, argv); }
