// Stereo stage timings at the demo resolution (640x480, 64 disparities from
// 16) on a seeded synthetic textured pair with a constant 40 px disparity.
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo/stereo.hpp"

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

}  // namespace

BENCHMARK_MAIN();
