// Stereo stage timings at the demo resolution (640x480, 64 disparities from
// 16) on a seeded synthetic textured pair with a constant 40 px disparity,
// and the whole sensing stage on the rendered demo frame beside the raw SGBM
// call on the same frame (BM_Sense / BM_Sgbm3WayDemoFrame is the issue's
// sensing-cost ratio).
#include <benchmark/benchmark.h>

#include "context.hpp"

#include <chrono>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "loop/loop.hpp"
#include "model/model.hpp"
#include "render/render.hpp"
#include "stereo/stereo.hpp"

#include "../tests/stereo/demo_scene.hpp"
#include "allocator.hpp"

namespace {

constexpr std::uint64_t kSeed = 7;

struct Pair {
  cv::Mat left, right;
  graspcell::SensorParams sensor;
  graspcell::CameraRig rig;
};

const Pair& pair() {
  static const Pair p = [] {
    Pair out;
    out.sensor.num_disparities = 64;
    out.sensor.min_disparity = 16;
    out.rig.X_WL.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    out.rig.X_WL.translation() = Eigen::Vector3d(0.0, 0.0, 0.75);
    const int d = 40;
    cv::Mat wide(480, 640 + d, CV_8UC3);
    cv::RNG rng(kSeed);
    rng.fill(wide, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(wide, wide, cv::Size(0, 0), 0.8);
    out.left = wide(cv::Rect(0, 0, 640, 480)).clone();
    out.right = wide(cv::Rect(d, 0, 640, 480)).clone();
    return out;
  }();
  return p;
}

void label(benchmark::State& state) {
  state.SetLabel("seed=" + std::to_string(kSeed) + " threads=" + std::to_string(cv::getNumThreads()));
}

/// Baseline: OpenCV's StereoSGBM (MODE_SGBM_3WAY) alone, CV_16S output.
void BM_Sgbm3Way(benchmark::State& state) {
  const Pair& p = pair();
  const int block = p.sensor.block_size, channels = 3;
  auto sgbm = cv::StereoSGBM::create(p.sensor.min_disparity, p.sensor.num_disparities, block,
                                     p.sensor.p1_per_channel * channels * block * block,
                                     p.sensor.p2_per_channel * channels * block * block,
                                     p.sensor.disp12_max_diff, p.sensor.pre_filter_cap,
                                     p.sensor.uniqueness, p.sensor.speckle_window,
                                     p.sensor.speckle_range, cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat disparity;
  for (auto _ : state) {
    sgbm->compute(p.left, p.right, disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
  label(state);
}
BENCHMARK(BM_Sgbm3Way)->Unit(benchmark::kMillisecond);

/// graspcell::compute_disparity: SGBM plus conversion to float px / +inf.
void BM_ComputeDisparity(benchmark::State& state) {
  const Pair& p = pair();
  for (auto _ : state) {
    cv::Mat disparity = graspcell::compute_disparity(p.left, p.right, p.sensor);
    benchmark::DoNotOptimize(disparity.data);
  }
  label(state);
}
BENCHMARK(BM_ComputeDisparity)->Unit(benchmark::kMillisecond);

/// Triangulation of the pair's disparity map into a coloured world cloud.
void BM_Triangulate(benchmark::State& state) {
  const Pair& p = pair();
  const cv::Mat disparity = graspcell::compute_disparity(p.left, p.right, p.sensor);
  size_t points = 0;
  for (auto _ : state) {
    graspcell::PointCloud cloud = graspcell::triangulate(disparity, p.left, p.rig);
    points = cloud.points_W.size();
    benchmark::DoNotOptimize(cloud.points_W.data());
  }
  state.counters["points"] = static_cast<double>(points);
  label(state);
}
BENCHMARK(BM_Triangulate)->Unit(benchmark::kMillisecond);

/// The demo scene (tests/stereo/demo_scene.hpp = scenes/demo.yaml) with one
/// renderer, created once (its set-up is not part of a frame).
struct DemoFrame {
  graspcell::Scene scene = graspcell::testing::demo_scene();
  std::vector<Eigen::Isometry3d> X_WO{scene.objects[0].X_WO, scene.objects[1].X_WO};
  graspcell::Renderer renderer{scene.rig.width, scene.rig.height};
  graspcell::StereoFrame frame = renderer.render(scene, X_WO);
  graspcell::Loop loop;  ///< BM_Sense's: its own OSMesa context
};

DemoFrame& demo() {
  static DemoFrame& d = [] () -> DemoFrame& {
    graspcell::bench::keep_freed_heap();
    static DemoFrame frame;
    return frame;
  }();
  return d;
}

/// Baseline of the sensing ratio: the raw StereoSGBM (MODE_SGBM_3WAY) call
/// with the demo scene's sensor settings on the rendered demo pair.
void BM_Sgbm3WayDemoFrame(benchmark::State& state) {
  DemoFrame& d = demo();
  const graspcell::SensorParams& p = d.scene.sensor;
  const int block = p.block_size, channels = 3;
  auto sgbm = cv::StereoSGBM::create(p.min_disparity, p.num_disparities, block,
                                     p.p1_per_channel * channels * block * block,
                                     p.p2_per_channel * channels * block * block, p.disp12_max_diff,
                                     p.pre_filter_cap, p.uniqueness, p.speckle_window, p.speckle_range,
                                     cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat disparity;
  for (auto _ : state) {
    sgbm->compute(d.frame.left, d.frame.right, disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
  label(state);
}
BENCHMARK(BM_Sgbm3WayDemoFrame)->Unit(benchmark::kMillisecond);

cv::Ptr<cv::StereoSGBM> raw_sgbm(const graspcell::SensorParams& p) {
  const int block = p.block_size, channels = 3;
  return cv::StereoSGBM::create(p.min_disparity, p.num_disparities, block,
                                p.p1_per_channel * channels * block * block,
                                p.p2_per_channel * channels * block * block, p.disp12_max_diff,
                                p.pre_filter_cap, p.uniqueness, p.speckle_window, p.speckle_range,
                                cv::StereoSGBM::MODE_SGBM_3WAY);
}

/// The whole sensing stage on the demo frame, run by the loop (loop/loop.hpp)
/// as an experiment senses: render the pair (no ground truth) +
/// compute_disparity in the workspace window (SGBM, sub-pixel re-fit, hole
/// filling) + triangulate + build_model. Counters: mean ms per stage (the
/// loop's own stage timings), and (untimed, between the iterations) the raw
/// SGBM call on the same frame: `sgbm_ms` and `ratio` = sense / raw SGBM,
/// measured side by side so that load changes on a shared machine hit both alike.
void sense(benchmark::State& state, const graspcell::Scene& scene, graspcell::Loop& loop,
           const std::vector<Eigen::Isometry3d>& X_WO) {
  auto sgbm = raw_sgbm(scene.sensor);
  cv::Mat raw;
  double sgbm_ms = 0.0;
  using clock = std::chrono::steady_clock;
  graspcell::LoopInputs inputs;
  inputs.scene = scene;
  graspcell::LoopRequest request;
  request.last = graspcell::Stage::Model;
  request.ground_truth = false;
  double render_ms = 0.0, stereo_ms = 0.0, model_ms = 0.0;
  size_t objects = 0;
  for (auto _ : state) {
    graspcell::LoopGiven given;
    given.settled.emplace();
    given.settled->X_WO = X_WO;
    const graspcell::LoopResult r = loop.run(inputs, request, std::move(given));
    render_ms += r.timing_ms[graspcell::Stage::Render];
    stereo_ms += r.timing_ms[graspcell::Stage::Stereo];
    model_ms += r.timing_ms[graspcell::Stage::Model];
    objects = r.model->objects.size();
    benchmark::DoNotOptimize(r.model->objects.data());
    state.PauseTiming();
    const auto s0 = clock::now();
    sgbm->compute(r.frame->left, r.frame->right, raw);
    sgbm_ms += std::chrono::duration<double, std::milli>(clock::now() - s0).count();
    state.ResumeTiming();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["sgbm_ms"] = sgbm_ms / n;
  state.counters["ratio"] = (render_ms + stereo_ms + model_ms) / sgbm_ms;
  state.counters["render_ms"] = render_ms / n;
  state.counters["stereo_ms"] = stereo_ms / n;
  state.counters["model_ms"] = model_ms / n;
  state.counters["objects"] = static_cast<double>(objects);
  label(state);
}
void BM_Sense(benchmark::State& state) { sense(state, demo().scene, demo().loop, demo().X_WO); }
BENCHMARK(BM_Sense)->Unit(benchmark::kMillisecond);

/// BM_Sense with the scene's projector on at its defaults (active stereo:
/// one more depth-only pass and the dots in the shader).
void BM_SenseActive(benchmark::State& state) {
  graspcell::Scene scene = demo().scene;
  scene.projector = graspcell::Projector{};
  sense(state, scene, demo().loop, demo().X_WO);
}
BENCHMARK(BM_SenseActive)->Unit(benchmark::kMillisecond);

/// BM_Sense on a generated scene (`graspcell generate --seed S --objects
/// 5`, objects at their generated poses) with the generator's rig (focal:0)
/// or `--focal-length` focal px; the raw SGBM call uses the scene's own
/// disparity range.
void BM_SenseGenerated(benchmark::State& state) {
  graspcell::bench::keep_freed_heap();
  const graspcell::Scene scene = graspcell::testing::generated_scene(static_cast<std::uint64_t>(state.range(1)), 5,
                                                                     static_cast<double>(state.range(0)));
  std::vector<Eigen::Isometry3d> X_WO;
  for (const graspcell::ObjectSpec& o : scene.objects) X_WO.push_back(o.X_WO);
  graspcell::Loop loop;
  sense(state, scene, loop, X_WO);
  state.counters["num_disparities"] = scene.sensor.num_disparities;
}
BENCHMARK(BM_SenseGenerated)
    ->ArgNames({"focal", "seed"})
    ->ArgsProduct({{0, 600}, {1, 2, 3}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

GRASPCELL_BENCHMARK_MAIN()
