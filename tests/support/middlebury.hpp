#pragma once
/// The Middlebury stereo pairs with ground truth under $GRASPCELL_REAL_DATA,
/// read for the refined matcher's test and benchmark
/// (tests/stereo/refine_test.cpp, benchmarks/bench_middlebury.cpp).
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace graspcell {

/// A rectified pair with ground truth, laid out as Middlebury's: a folder
/// holding left.png, right.png and disp_left.pfm.
struct MiddleburyPair {
  std::string name;          ///< the folder's name
  cv::Mat left;              ///< CV_8UC1, reference image
  cv::Mat right;             ///< CV_8UC1
  cv::Mat ground_truth;      ///< CV_32FC1, left disparity (px), +inf unknown
  int num_disparities = 0;   ///< px: smallest multiple of 16 above the largest known disparity
};

/// Every pair in the folders of `root/stereo` (or of `root` itself when it has
/// no stereo/ folder), sorted by name; empty when there is none. Throws
/// InputError (core/errors.hpp) on an unreadable image or PFM.
std::vector<MiddleburyPair> load_middlebury_pairs(const std::filesystem::path& root);

}  // namespace graspcell
