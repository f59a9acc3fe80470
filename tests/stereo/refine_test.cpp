#include "stereo/refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "io/io.hpp"
#include "support/middlebury.hpp"

namespace graspcell {
namespace {

namespace fs = std::filesystem;

constexpr float kInf = std::numeric_limits<float>::infinity();

// ---------------------------------------------------------------------------
// refine_disparity on hand-made scanlines

cv::Mat row_of(const std::vector<float>& values) {
  cv::Mat m(1, static_cast<int>(values.size()), CV_32F);
  for (size_t i = 0; i < values.size(); ++i) m.at<float>(0, static_cast<int>(i)) = values[i];
  return m;
}

/// refine_disparity on a one-row map with flat (all-zero, hence perfectly
/// matching) images: no pixel looks like a bad match.
cv::Mat fill_flat(const cv::Mat& raw, const StereoRefineParams& params) {
  const cv::Mat flat(raw.size(), CV_8UC1, cv::Scalar(0));
  return refine_disparity(flat, flat, raw, params);
}

TEST(RefineDisparity, FillsOcclusionShapedHoleWithBackground) {
  // Background 8 px, foreground 12 px: a 4 px hole left of the foreground.
  const cv::Mat raw = row_of({8, 8.25f, kInf, kInf, kInf, kInf, 12, 12});
  const cv::Mat out = fill_flat(raw, StereoRefineParams{});
  for (int u = 2; u < 6; ++u) EXPECT_FLOAT_EQ(out.at<float>(0, u), 8.25f) << "u=" << u;
  EXPECT_FLOAT_EQ(out.at<float>(0, 0), 8.0f);
  EXPECT_FLOAT_EQ(out.at<float>(0, 7), 12.0f);
  EXPECT_FALSE(std::isfinite(raw.at<float>(0, 2))) << "input must not be modified";
}

TEST(RefineDisparity, LeavesHolesThatAreNotOcclusions) {
  StereoRefineParams params;  // narrower 1 px, wider 2 px
  // Foreground on the left of the hole: not an occlusion of the left view.
  const cv::Mat fg_left = fill_flat(row_of({12, kInf, kInf, kInf, kInf, 8}), params);
  // Hole much wider than the jump (4 px): a textureless area, not an occlusion.
  const cv::Mat too_wide =
      fill_flat(row_of({8, kInf, kInf, kInf, kInf, kInf, kInf, kInf, kInf, 12}), params);
  // Hole much narrower than the jump (10 px).
  const cv::Mat too_narrow = fill_flat(row_of({8, kInf, kInf, 18}), params);
  // Touching the image border: no background on one side.
  const cv::Mat border = fill_flat(row_of({kInf, kInf, 12, 12}), params);
  for (const cv::Mat& m : {fg_left, too_wide, too_narrow, border}) {
    EXPECT_FALSE(std::isfinite(m.at<float>(0, 1)));
  }
  params.fill_occlusions = false;
  const cv::Mat off = fill_flat(row_of({8, kInf, kInf, kInf, kInf, 12}), params);
  EXPECT_FALSE(std::isfinite(off.at<float>(0, 2)));
}

TEST(RefineDisparity, AbsorbsBadlyMatchedForegroundNextToTheHole) {
  // Background 8 px up to u = 17, foreground 12 px from u = 21; SGBM
  // fattened the foreground over u = 19, 20, leaving a 1 px hole at u = 18,
  // too narrow for the 4 px jump. The left image differs from the right at
  // u = 19 only, so the 3 px cost windows of u = 19 and 20 are high and those
  // pixels join the hole; u = 21's window is clean.
  std::vector<float> values(30, 12.0f);
  for (int u = 0; u < 18; ++u) values[u] = 8.0f;
  values[18] = kInf;
  const cv::Mat raw = row_of(values);
  cv::Mat left(1, 30, CV_8UC1, cv::Scalar(0));
  const cv::Mat right(1, 30, CV_8UC1, cv::Scalar(0));
  left.at<uchar>(0, 19) = 255;
  const cv::Mat out = refine_disparity(left, right, raw, StereoRefineParams{});
  for (int u = 18; u < 21; ++u) EXPECT_FLOAT_EQ(out.at<float>(0, u), 8.0f) << "u=" << u;
  for (int u = 21; u < 30; ++u) EXPECT_FLOAT_EQ(out.at<float>(0, u), 12.0f) << "u=" << u;

  StereoRefineParams no_trim;
  no_trim.trim_max = 0;
  const cv::Mat kept = refine_disparity(left, right, raw, no_trim);
  EXPECT_FALSE(std::isfinite(kept.at<float>(0, 18)));
  EXPECT_FLOAT_EQ(kept.at<float>(0, 19), 12.0f);
}

TEST(RefineDisparity, RejectsWrongInput) {
  const cv::Mat flat(2, 2, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(refine_disparity(flat, flat, cv::Mat(2, 2, CV_16S, cv::Scalar(0)),
                                StereoRefineParams{}),
               std::invalid_argument);
  EXPECT_THROW(refine_disparity(flat, flat, cv::Mat(3, 2, CV_32F, cv::Scalar(0)),
                                StereoRefineParams{}),
               std::invalid_argument);
}

TEST(ScoreDisparity, CountsMissingAsBadOnlyOverAll) {
  const cv::Mat gt = row_of({10, 10, 10, 10, kInf});
  const cv::Mat d = row_of({10.5f, 11.5f, 13, kInf, 3});  // errors 0.5, 1.5, 3, none; unknown
  const DisparityScores s = score_disparity(d, gt);
  EXPECT_EQ(s.known, 4);
  EXPECT_EQ(s.matched, 3);
  EXPECT_DOUBLE_EQ(s.bad1_all, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.bad2_all, 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.bad2_matched, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.density, 3.0 / 4.0);
}

// ---------------------------------------------------------------------------
// Synthetic random-dot pair: a background plane at kBackground px and a
// foreground rectangle at kForeground px (columns [kFgBegin, kFgEnd), rows
// [kFgTop, kFgBottom)). The kForeground - kBackground columns left of the
// rectangle are occluded in the right view.

constexpr int kWidth = 320;
constexpr int kHeight = 200;
constexpr float kBackground = 8.0f;
constexpr float kForeground = 20.0f;
constexpr int kFgBegin = 140;
constexpr int kFgEnd = 220;
constexpr int kFgTop = 40;      // foreground rows [kFgTop, kFgBottom)
constexpr int kFgBottom = 160;
constexpr int kOccluded = static_cast<int>(kForeground - kBackground);  // 12 px

struct Synthetic {
  cv::Mat left;
  cv::Mat right;
  cv::Mat truth;  // CV_32F px
};

Synthetic make_random_dot_pair() {
  cv::RNG rng(12345);
  // Textures indexed by left-image column; wide enough for any lookup.
  cv::Mat background(kHeight, kWidth, CV_8U);
  cv::Mat foreground(kHeight, kWidth, CV_8U);
  rng.fill(background, cv::RNG::UNIFORM, 0, 256);
  rng.fill(foreground, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(background, background, cv::Size(3, 3), 0.7);
  cv::GaussianBlur(foreground, foreground, cv::Size(3, 3), 0.7);
  Synthetic s;
  s.left.create(kHeight, kWidth, CV_8U);
  s.right.create(kHeight, kWidth, CV_8U);
  s.truth.create(kHeight, kWidth, CV_32F);
  const int fg = static_cast<int>(kForeground);
  const int bg = static_cast<int>(kBackground);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const bool fg_row = v >= kFgTop && v < kFgBottom;
      const bool in_fg = fg_row && u >= kFgBegin && u < kFgEnd;
      s.left.at<uchar>(v, u) = in_fg ? foreground.at<uchar>(v, u) : background.at<uchar>(v, u);
      s.truth.at<float>(v, u) = in_fg ? kForeground : kBackground;
      // Right pixel u sees the foreground if u + fg lies on the band.
      const int uf = u + fg;
      const int ub = u + bg;
      if (fg_row && uf >= kFgBegin && uf < kFgEnd) {
        s.right.at<uchar>(v, u) = foreground.at<uchar>(v, uf);
      } else {
        s.right.at<uchar>(v, u) = ub < kWidth ? background.at<uchar>(v, ub)
                                              : background.at<uchar>(v, ub - kWidth);
      }
    }
  }
  return s;
}

SensorParams synthetic_range() {
  SensorParams sensor;
  sensor.min_disparity = 0;
  sensor.num_disparities = 32;
  return sensor;
}

/// Pixels whose true match lies inside the right image (x >= d), at least
/// one SGBM block (3 px) from every image border.
bool in_valid_area(int v, int u, float d) {
  const int margin = 3;
  return v >= margin && v < kHeight - margin && u >= static_cast<int>(d) + margin &&
         u < kWidth - margin;
}

/// Within 1 px of a depth edge: the rectangle's left and right sides, or the
/// top and bottom rows of the rectangle and of the occluded band left of it
/// (SGBM's vertical aggregation blurs those rows).
bool near_edge(int v, int u) {
  const bool rows = v >= kFgTop - 1 && v <= kFgBottom;
  const bool cols = u >= kFgBegin - kOccluded - 1 && u <= kFgEnd;
  return (rows && (std::abs(u - kFgBegin) <= 1 || std::abs(u - kFgEnd) <= 1)) ||
         (cols && (std::abs(v - kFgTop) <= 1 || std::abs(v - (kFgBottom - 1)) <= 1));
}

TEST(RefineSynthetic, RawMatcherLeavesTheOcclusionUnfilled) {
  const Synthetic s = make_random_dot_pair();
  StereoRefineParams params;
  params.fill_occlusions = false;
  const cv::Mat raw = compute_refined_disparity(s.left, s.right, synthetic_range(), params);
  long long holes = 0;
  for (int v = kFgTop + 2; v < kFgBottom - 2; ++v) {
    for (int u = kFgBegin - kOccluded + 2; u < kFgBegin - 2; ++u) {
      holes += std::isfinite(raw.at<float>(v, u)) ? 0 : 1;
    }
  }
  // Without filling, most of the occluded band has no disparity, so the
  // filling test below is not satisfied by the matcher alone.
  EXPECT_GT(holes, (kFgBottom - kFgTop - 4) * (kOccluded - 4) / 2);
}

TEST(RefineSynthetic, FillsOcclusionWithBackgroundKeepsEdgesAndIsDense) {
  const Synthetic s = make_random_dot_pair();
  const cv::Mat d = compute_refined_disparity(s.left, s.right, synthetic_range());
  ASSERT_EQ(d.type(), CV_32F);
  ASSERT_EQ(d.size(), s.left.size());

  long long valid = 0;
  long long dense = 0;
  long long off_by_more_than_1 = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const float truth = s.truth.at<float>(v, u);
      if (!in_valid_area(v, u, truth) || near_edge(v, u)) continue;
      ++valid;
      const float value = d.at<float>(v, u);
      if (!std::isfinite(value)) continue;
      ++dense;
      if (std::fabs(value - truth) > 1.0f) ++off_by_more_than_1;
    }
  }
  EXPECT_EQ(dense, valid) << "density on the valid area (off the edges) must be 100 %";
  // SGBM fattens the foreground by 2-3 px on a few rows (see the edge check).
  EXPECT_LE(off_by_more_than_1, valid / 1000) << "pixels off by more than 1 px";

  // The occluded band (left of the rectangle) gets the background disparity
  // wherever SGBM's fattened foreground does not cover it.
  long long band = 0;
  long long band_background = 0;
  for (int v = kFgTop + 2; v < kFgBottom - 2; ++v) {
    for (int u = kFgBegin - kOccluded; u < kFgBegin - 1; ++u) {
      ++band;
      const float value = d.at<float>(v, u);
      if (std::isfinite(value) && std::fabs(value - kBackground) <= 1.0f) ++band_background;
    }
  }
  EXPECT_GE(band_background, band * 98 / 100) << "of " << band << " occluded pixels";

  // The rectangle's edges: the first and last pixel above the mid disparity,
  // per row and per column, within 1 px of the truth on at least 85 % of the
  // lines, and within 3 px (SGBM's fattening) on every line at least 5 px
  // from the rectangle's corners (SGBM blurs the corners themselves more).
  const float mid = 0.5f * (kBackground + kForeground);
  auto is_fg = [&](int v, int u) {
    const float value = d.at<float>(v, u);
    return std::isfinite(value) && value > mid;
  };
  int lines = 0;
  int lines_within_1 = 0;
  auto check_edges = [&](int first, int last, int first_truth, int last_truth, bool off_corner,
                         const char* what, int index) {
    ++lines;
    const int error = std::max(std::abs(first - first_truth), std::abs(last - last_truth));
    if (error <= 1) ++lines_within_1;
    if (off_corner) {
      EXPECT_LE(error, 3) << what << " " << index;
    }
  };
  for (int v = kFgTop + 2; v < kFgBottom - 2; ++v) {
    int first = -1;
    int last = -1;
    for (int u = 0; u < kWidth; ++u) {
      if (!is_fg(v, u)) continue;
      if (first < 0) first = u;
      last = u;
    }
    check_edges(first, last, kFgBegin, kFgEnd - 1, v >= kFgTop + 5 && v < kFgBottom - 5, "row", v);
  }
  for (int u = kFgBegin + 2; u < kFgEnd - 2; ++u) {
    int first = -1;
    int last = -1;
    for (int v = 0; v < kHeight; ++v) {
      if (!is_fg(v, u)) continue;
      if (first < 0) first = v;
      last = v;
    }
    check_edges(first, last, kFgTop, kFgBottom - 1, u >= kFgBegin + 5 && u < kFgEnd - 5, "column",
                u);
  }
  EXPECT_GE(lines_within_1, lines * 85 / 100) << "of " << lines << " rows and columns";
}

TEST(RefineSynthetic, Deterministic) {
  const Synthetic s = make_random_dot_pair();
  const cv::Mat a = compute_refined_disparity(s.left, s.right, synthetic_range());
  const cv::Mat b = compute_refined_disparity(s.left, s.right, synthetic_range());
  // Compare bit patterns so that +inf == +inf.
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data, b.data, a.total() * a.elemSize()));
}

TEST(RefineSynthetic, RejectsBadInput) {
  const Synthetic s = make_random_dot_pair();
  SensorParams sensor = synthetic_range();
  sensor.num_disparities = 20;
  EXPECT_THROW(compute_refined_disparity(s.left, s.right, sensor), std::invalid_argument);
  EXPECT_THROW(compute_refined_disparity(s.left, s.right.colRange(0, 100), synthetic_range()),
               std::invalid_argument);
  EXPECT_THROW(default_sgbm_disparity(s.left, s.right, 0, 0), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Real data: the Middlebury pairs under $GRASPCELL_REAL_DATA.

TEST(RefineMiddlebury, BeatsDefaultSgbmOnEveryPair) {
  const char* env = std::getenv("GRASPCELL_REAL_DATA");
  if (env == nullptr || *env == '\0' || !fs::is_directory(env)) {
    GTEST_SKIP() << "GRASPCELL_REAL_DATA is unset or not a directory; set it to the shared data "
                    "folder (holding stereo/<pair>/left.png, right.png, disp_left.pfm) to run "
                    "the Middlebury comparison";
  }
  const std::vector<MiddleburyPair> pairs = load_middlebury_pairs(env);
  ASSERT_FALSE(pairs.empty()) << "no stereo pairs under " << env;

  for (const MiddleburyPair& pair : pairs) {
    SCOPED_TRACE(pair.name);
    const cv::Mat& left = pair.left;
    const cv::Mat& right = pair.right;
    const cv::Mat& truth = pair.ground_truth;
    SensorParams sensor;
    sensor.min_disparity = 0;
    sensor.num_disparities = pair.num_disparities;

    const DisparityScores base =
        score_disparity(default_sgbm_disparity(left, right, 0, sensor.num_disparities), truth);
    const DisparityScores mine = score_disparity(compute_refined_disparity(left, right, sensor),
                                                 truth);
    // Goal, per pair: bad-2 over all known pixels at least 25 % lower, bad-2
    // over matched pixels at most 1.1 times the default's.
    EXPECT_LE(mine.bad2_all, 0.75 * base.bad2_all)
        << "default " << base.bad2_all << ", refined " << mine.bad2_all;
    EXPECT_LE(mine.bad2_matched, 1.1 * base.bad2_matched)
        << "default " << base.bad2_matched << ", refined " << mine.bad2_matched;
    EXPECT_GT(mine.density, base.density);
  }
}

}  // namespace
}  // namespace graspcell
