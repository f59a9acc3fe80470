/// Default OpenCV StereoSGBM (MODE_SGBM_3WAY) vs graspcell's refined matcher
/// (stereo/refine.hpp) on the Middlebury pairs (tests/support/middlebury.hpp) with ground truth.
///
/// Data: $GRASPCELL_REAL_DATA (default GRASPCELL_SOURCE_DIR/../shared/data);
/// every folder of its stereo/ subfolder (or of the folder itself) holding
/// left.png, right.png and disp_left.pfm is one pair. Both matchers get the
/// same grey images, min_disparity 0 and num_disparities = the smallest
/// multiple of 16 above the ground truth's largest disparity.
///
/// Counters per benchmark: bad1_all, bad2_all, bad2_matched, density (fractions;
/// a pixel with no disparity counts as bad in the *_all scores). A summary
/// table follows the benchmark output.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "context.hpp"
#include "core/params.hpp"
#include "io/io.hpp"
#include "stereo/refine.hpp"
#include "support/middlebury.hpp"

namespace {

namespace fs = std::filesystem;

using Pair = graspcell::MiddleburyPair;

/// Scores and mean wall time (ms) of one matcher on one pair.
struct Result {
  graspcell::DisparityScores scores;
  double ms = 0.0;
};

std::map<std::string, Result> g_default;
std::map<std::string, Result> g_refined;

fs::path data_dir() {
  const char* env = std::getenv("GRASPCELL_REAL_DATA");
  return env != nullptr && *env != '\0' ? fs::path(env)
                                        : fs::path(GRASPCELL_SOURCE_DIR) / ".." / "shared" / "data";
}

void report(benchmark::State& state, const graspcell::DisparityScores& s) {
  state.counters["bad1_all"] = s.bad1_all;
  state.counters["bad2_all"] = s.bad2_all;
  state.counters["bad2_matched"] = s.bad2_matched;
  state.counters["density"] = s.density;
}

template <typename Matcher>
void run(benchmark::State& state, const Pair& pair, Matcher matcher, Result& result) {
  cv::Mat disparity;
  double total_ms = 0.0;
  long long runs = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    disparity = matcher(pair);
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
    ++runs;
    benchmark::DoNotOptimize(disparity.data);
  }
  result.scores = graspcell::score_disparity(disparity, pair.ground_truth);
  result.ms = runs > 0 ? total_ms / static_cast<double>(runs) : 0.0;
  report(state, result.scores);
}

void print_summary(const std::vector<Pair>& pairs) {
  std::printf("\n%-22s %9s %9s %8s %9s %9s %7s %8s %8s %8s %8s\n", "pair", "def_bad2",
              "ref_bad2", "improv%", "def_b2m", "ref_b2m", "b2m_x", "def_dens", "ref_dens",
              "def_ms", "ref_ms");
  for (const Pair& pair : pairs) {
    const auto d = g_default.find(pair.name);
    const auto r = g_refined.find(pair.name);
    if (d == g_default.end() || r == g_refined.end()) continue;
    const graspcell::DisparityScores& a = d->second.scores;
    const graspcell::DisparityScores& b = r->second.scores;
    const double improvement = a.bad2_all > 0.0 ? 100.0 * (1.0 - b.bad2_all / a.bad2_all) : 0.0;
    const double ratio = a.bad2_matched > 0.0 ? b.bad2_matched / a.bad2_matched : 0.0;
    std::printf("%-22s %8.2f%% %8.2f%% %8.1f %8.2f%% %8.2f%% %7.2f %7.1f%% %7.1f%% %8.1f %8.1f\n",
                pair.name.c_str(), 100.0 * a.bad2_all, 100.0 * b.bad2_all, improvement,
                100.0 * a.bad2_matched, 100.0 * b.bad2_matched, ratio, 100.0 * a.density,
                100.0 * b.density, d->second.ms, r->second.ms);
  }
  std::printf("(def = OpenCV SGBM_3WAY defaults, ref = graspcell refined; bad2 over all pixels "
              "with known ground truth, b2m over matched pixels, b2m_x = ref/def)\n");
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path root = data_dir();
  const std::vector<Pair> pairs = graspcell::load_middlebury_pairs(root);
  if (pairs.empty()) {
    std::fprintf(stderr, "bench_middlebury: no stereo pairs under %s (set GRASPCELL_REAL_DATA)\n",
                 root.string().c_str());
    return 1;
  }
  for (const Pair& pair : pairs) {
    benchmark::RegisterBenchmark(("BM_DefaultSgbm/" + pair.name).c_str(),
                                 [&pair](benchmark::State& state) {
                                   run(state, pair,
                                       [](const Pair& p) {
                                         return graspcell::default_sgbm_disparity(
                                             p.left, p.right, 0, p.num_disparities);
                                       },
                                       g_default[pair.name]);
                                 })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_Refined/" + pair.name).c_str(),
                                 [&pair](benchmark::State& state) {
                                   graspcell::SensorParams sensor;
                                   sensor.min_disparity = 0;
                                   sensor.num_disparities = pair.num_disparities;
                                   run(state, pair,
                                       [&sensor](const Pair& p) {
                                         return graspcell::compute_refined_disparity(
                                             p.left, p.right, sensor);
                                       },
                                       g_refined[pair.name]);
                                 })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  graspcell::add_build_context();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary(pairs);
  return 0;
}
