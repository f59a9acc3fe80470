#pragma once
/// Refined stereo matching: a border-padded StereoSGBM (MODE_SGBM_3WAY) pass
/// followed by occlusion-aware hole filling, plus the Middlebury bad-N scores
/// used to measure it (benchmarks/bench_middlebury.cpp, tests/stereo/refine_test.cpp).
///
/// Why it beats OpenCV's defaults on all pixels with known ground truth:
///  1. Left border. OpenCV leaves the band x < min_disparity + num_disparities
///     of the left image without a disparity (its candidates would fall off
///     the right image). We pad both images on the left by that many columns
///     (border replicate), match, crop, and then drop any disparity d > x
///     whose match would lie in the padding. Pixels whose true match is inside
///     the right image thus get a real match.
///  2. Occlusions. A left-image pixel just left of a foreground edge is seen
///     only by the left camera. For fronto-parallel surfaces such a hole in a
///     scanline is bounded by the background on its left (disparity L) and the
///     foreground on its right (R > L) and is R - L px wide. Each invalid run
///     that matches this geometry (within the tolerances below) is filled with
///     the background disparity L, after first absorbing foreground pixels
///     next to it that match badly (SGBM's foreground fattening). Any other
///     run (textureless areas, runs touching the image border, runs with the
///     foreground on the left) stays invalid, so the filled pixels are about
///     as reliable as matched ones.
///  3. A smaller block (3 px), a stricter uniqueness test (15 %) and speckle
///     range (1 px) than the scene defaults, which on the Middlebury pairs
///     trade a little density for fewer wrong matches; the fills above
///     recover the density. Left-border pixels whose match lies outside the
///     right image (x < d) stay invalid: extrapolating them was measured to
///     double bad-2 over matched pixels on two of the four pairs.
#include <opencv2/core.hpp>

#include "core/params.hpp"

namespace graspcell {

/// Settings of the refined matcher. Penalties follow OpenCV's convention
/// P1 = p1_per_channel * channels * block_size^2 (likewise P2), channels = 1
/// or 3 for the images passed in.
struct StereoRefineParams {
  int block_size = 3;             ///< SGBM block, px, odd, 1..11
  int p1_per_channel = 8;         ///< P1 = p1_per_channel * channels * block_size^2, >= 0
  int p2_per_channel = 32;        ///< P2 = p2_per_channel * channels * block_size^2, > p1_per_channel
  int uniqueness = 15;            ///< percent, >= 0: best cost must beat the second best by this margin
  int speckle_window = 100;       ///< px, 0 disables OpenCV's speckle filter
  int speckle_range = 1;          ///< px, disparity variation allowed inside a speckle
  int disp12_max_diff = 1;        ///< px, OpenCV's internal left-right check; < 0 disables
  int pre_filter_cap = 15;        ///< x-derivative prefilter clip, 1..63 (OpenCV clamps < 15 up to 15)
  bool pad_left_border = true;    ///< match the left band x < min + num disparities by padding (see 1.)
  bool fill_occlusions = true;    ///< fill occlusion-shaped holes with the background (see 2.)
  double occlusion_narrower = 2.0; ///< px, >= 0: a hole may be this much narrower than R - L
  double occlusion_wider = 2.0;   ///< px, >= 0: a hole may be this much wider than R - L
  int trim_max = 6;               ///< px, >= 0: at most this many fattened foreground pixels join a hole
  double trim_cost = 4.0;         ///< grey levels (0..255), >= 0: a foreground pixel next to a hole whose mean Birchfield-Tomasi cost over a block_size window exceeds this is a bad match
};

/// Bad-N scores of a disparity map against ground truth (Middlebury protocol).
/// All shares are fractions in [0, 1]; pixels with non-finite ground truth
/// are ignored.
struct DisparityScores {
  long long known = 0;      ///< pixels with finite ground truth
  long long matched = 0;    ///< of those, pixels with a finite disparity
  double bad1_all = 0.0;    ///< share of known pixels with error > 1 px or no disparity
  double bad2_all = 0.0;    ///< share of known pixels with error > 2 px or no disparity
  double bad2_matched = 0.0; ///< share of matched pixels with error > 2 px (0 if none matched)
  double density = 0.0;     ///< matched / known (0 if nothing is known)
};

/// Scores `disparity` against `ground_truth` (both CV_32F, px, same size;
/// non-finite = none / unknown). Throws std::invalid_argument otherwise.
DisparityScores score_disparity(const cv::Mat& disparity, const cv::Mat& ground_truth);

/// The reference matcher: a raw cv::StereoSGBM MODE_SGBM_3WAY call with
/// block 5, P1 = 200, P2 = 800 (8 and 32 times 25: grey images), uniqueness
/// 10 %, speckle window 100 px range 2 px, disp12MaxDiff 1 px and OpenCV's
/// default preFilterCap (0, used as 15). `left`, `right`: CV_8UC1, same size.
/// Returns CV_32F disparity (px, 1/16 px steps), +inf where OpenCV found none.
/// Throws std::invalid_argument on bad images or a num_disparities that is
/// not a positive multiple of 16.
cv::Mat default_sgbm_disparity(const cv::Mat& left, const cv::Mat& right, int min_disparity,
                               int num_disparities);

/// Step 1: StereoSGBM (MODE_SGBM_3WAY) with `params`, on left-padded images
/// when params.pad_left_border. `left`, `right`: CV_8UC1 or CV_8UC3, same
/// size and type. Returns CV_32F disparity (px, 1/16 px steps) for the left
/// image, +inf where there is no valid match (including every d > x).
/// Throws std::invalid_argument on bad images or parameters.
cv::Mat match_padded_disparity(const cv::Mat& left, const cv::Mat& right, int min_disparity,
                               int num_disparities, const StereoRefineParams& params);

/// Step 2: occlusion-aware hole filling of a CV_32F disparity map (px,
/// non-finite = none) of the pair `left`, `right` (CV_8UC1 or CV_8UC3, same
/// size as the map), scanline by scanline. For each maximal run of invalid
/// pixels with valid neighbours L (left) and R (right):
///  - foreground fattening: SGBM often extends the foreground a few pixels
///    over the occlusion, matching them badly. Candidate edges are the pixels
///    e = end of run .. + trim_max such that every pixel between the run and
///    e has a disparity above L and a mean Birchfield-Tomasi cost (grey
///    levels, block_size window, at its own disparity) above trim_cost;
///  - among the candidates, with R = disparity at e and width = e - start,
///    those with R - L - occlusion_narrower <= width <= R - L +
///    occlusion_wider fit an occlusion; the best fit (smallest
///    |width - (R - L)|, then smallest e) has [start, e) set to L.
/// Other pixels are returned unchanged (a copy; the input is not modified).
/// Does nothing when params.fill_occlusions is false.
/// Throws std::invalid_argument on bad images, a map that is not CV_32FC1
/// of the images' size, or bad occlusion settings.
cv::Mat refine_disparity(const cv::Mat& left, const cv::Mat& right, const cv::Mat& raw_disparity,
                         const StereoRefineParams& params);

/// The whole refined pipeline: match_padded_disparity then refine_disparity.
/// Reads only num_disparities and min_disparity from `sensor`; all matcher
/// settings come from `params` (they differ from SensorParams' defaults on
/// purpose, see above). Same images, return value and errors as
/// match_padded_disparity.
cv::Mat compute_refined_disparity(const cv::Mat& left, const cv::Mat& right,
                                  const SensorParams& sensor,
                                  const StereoRefineParams& params = StereoRefineParams{});

}  // namespace graspcell
