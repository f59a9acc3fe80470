#pragma once
/// Stage-internal: the fixed row or column stripes the stereo stage's
/// per-pixel loops run in, and its input check.
#include <algorithm>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "scene/scene.hpp"

namespace graspcell::stereo_detail {

/// Rows (or columns) of the stripes the per-pixel loops are split into.
constexpr int kStripe = 16;

/// Runs body(begin, end) over [0, n) cut into fixed stripes of kStripe, on
/// OpenCV's threads. The cut does not depend on cv::getNumThreads(), so
/// neither does any result.
template <typename Body>
void for_stripes(int n, const Body& body) {
  const int stripes = (n + kStripe - 1) / kStripe;
  cv::parallel_for_(cv::Range(0, stripes), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) body(i * kStripe, std::min(n, (i + 1) * kStripe));
  });
}

/// Throws std::invalid_argument unless `left` and `right` are non-empty
/// images of one size and type (CV_8UC1 or CV_8UC3) and `params` are SGBM
/// settings compute_disparity accepts.
void check_inputs(const cv::Mat& left, const cv::Mat& right, const SensorParams& params);

}  // namespace graspcell::stereo_detail
