#include "stereo/fattening.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core/utility.hpp>

namespace graspcell::stereo_detail {
namespace {

constexpr float kMinStep = 1.0f;  // px: smaller differences between neighbours are slopes
constexpr float kMargin = 8.0f;   // grey levels, 3-px sum: ~3 sigma of the cost noise at 2 levels sensor noise
constexpr int kStripes = 16;      // fixed work split: the result is the same on any thread count

/// Linear interpolation of a row at real column x in [0, cols - 1].
float sample(const float* row, int cols, float x) {
  const int x0 = std::min(static_cast<int>(x), cols - 2);
  const float t = x - static_cast<float>(x0);
  return row[x0] + t * (row[x0 + 1] - row[x0]);
}

/// Birchfield-Tomasi dissimilarity (grey levels) of `l` against the right
/// row around real column x (half-pixel interval); +inf near or off its ends.
float dissimilarity(float l, const float* right, int cols, float x) {
  if (!(x >= 0.5f && x <= static_cast<float>(cols) - 1.5f)) return std::numeric_limits<float>::infinity();
  const float c = sample(right, cols, x);
  const float minus = 0.5f * (c + sample(right, cols, x - 0.5f)), plus = 0.5f * (c + sample(right, cols, x + 0.5f));
  const float lo = std::min({c, minus, plus}), hi = std::max({c, minus, plus});
  return std::max({0.0f, l - hi, lo - l});
}

/// The pair: `left` holds the left image's pixels from `origin` on (px),
/// `right` the whole right image.
struct Pair {
  const cv::Mat& left;
  const cv::Mat& right;
  cv::Point origin;
};

/// Cost (grey levels) of pixel p of `left` at disparity d over 3 px along
/// the edge: its column neighbours in a row scan, its row neighbours in a
/// column scan.
float edge_cost(const Pair& pair, cv::Point p, float d, bool row_scan) {
  float sum = 0.0f;
  for (int k = -1; k <= 1; ++k) {
    const int v = row_scan ? std::clamp(p.y + k, 0, pair.left.rows - 1) : p.y;
    const int u = row_scan ? p.x : std::clamp(p.x + k, 0, pair.left.cols - 1);
    sum += dissimilarity(pair.left.ptr<float>(v)[u], pair.right.ptr<float>(pair.origin.y + v), pair.right.cols,
                         static_cast<float>(pair.origin.x + u) - d);
  }
  return sum;
}

/// One row (row_scan) or column: `at(i)` is the disparity of its i-th pixel,
/// `pixel(i)` that pixel's image position.
template <typename At, typename Pixel>
void trim_line(const Pair& pair, int length, int max_trim, bool row_scan, At at, Pixel pixel) {
  for (int i = 1; i < length; ++i) {
    const float a = at(i - 1), b = at(i);
    if (!std::isfinite(a) || !std::isfinite(b) || std::abs(b - a) <= kMinStep) continue;
    const bool nearer_after = b > a;
    const float near = std::max(a, b), far = std::min(a, b);
    // In a row, left of a nearer surface lies a band the right camera cannot
    // see: there the farther value has nothing to match, so the test is
    // whether the farther pixel seen at the same right pixel matches better.
    const bool occluded_side = row_scan && nearer_after;
    for (int k = 0; k < max_trim; ++k) {
      const int j = nearer_after ? i + k : i - 1 - k;
      if (j < 0 || j >= length) break;
      float& d = at(j);
      if (!std::isfinite(d) || d < 0.5f * (near + far)) break;
      const float own = edge_cost(pair, pixel(j), d, row_scan);
      bool farther = edge_cost(pair, pixel(j), far, row_scan) + kMargin < own;
      if (!farther && occluded_side) {
        const int q = j - static_cast<int>(std::lround(d - far));
        farther = q >= 0 && std::isfinite(at(q)) && std::abs(at(q) - far) < 0.5f &&
                  edge_cost(pair, pixel(q), at(q), row_scan) + kMargin < own;
      }
      if (!farther) break;
      d = far;
    }
    if (nearer_after) i += max_trim;  // the pixels just walked are not new steps
  }
}

}  // namespace

void trim_fattening(const cv::Mat& grey_left, const cv::Mat& grey_right, cv::Point origin, int max_trim,
                    cv::Mat& disparity) {
  CV_Assert(grey_left.type() == CV_32F && grey_right.type() == CV_32F && disparity.type() == CV_32F &&
            grey_left.size() == disparity.size() && origin.x >= 0 && origin.y >= 0 &&
            origin.x + disparity.cols <= grey_right.cols && origin.y + disparity.rows <= grey_right.rows);
  if (max_trim <= 0 || disparity.cols < 3 || disparity.rows < 3) return;
  const Pair pair{grey_left, grey_right, origin};
  const int rows = disparity.rows, cols = disparity.cols;
  cv::parallel_for_(cv::Range(0, rows), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      float* row = disparity.ptr<float>(v);
      trim_line(pair, cols, max_trim, true, [row](int i) -> float& { return row[i]; },
                [v](int i) { return cv::Point(i, v); });
    }
  }, kStripes);
  cv::parallel_for_(cv::Range(0, cols), [&](const cv::Range& range) {
    for (int u = range.start; u < range.end; ++u) {
      trim_line(pair, rows, max_trim, false, [&disparity, u](int i) -> float& { return disparity.ptr<float>(i)[u]; },
                [u](int i) { return cv::Point(u, i); });
    }
  }, kStripes);
}

}  // namespace graspcell::stereo_detail
