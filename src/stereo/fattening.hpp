#pragma once
/// Stage-internal: the fattening trim of compute_disparity's post-processing
/// (docs/sensing.md, "Fattening trim").
#include <opencv2/core.hpp>

namespace graspcell::stereo_detail {

/// Returns up to `max_trim` px of the nearer side of each disparity step to
/// the farther side's value where the images say they belong there (SGBM's
/// blocks widen nearer surfaces by up to half a block). `disparity`: CV_32F
/// px, left reference, +inf where invalid, edited in place, and `grey_left`
/// the same pixels' grey levels (CV_32F); `grey_right`: right-image grey
/// levels (CV_32F, full width, at least the map's rows), in whose pixels the
/// map's first pixel is `origin` (rectified: same row, same column). Rows
/// first, then columns; at each step of more than 1 px between two valid
/// neighbours the nearer pixels are tested from the step inwards and the walk
/// stops at the first that keeps its value. A pixel moves when, over 3 px
/// along the edge (Birchfield-Tomasi, grey levels), the farther value
/// matches it better than its own by kMargin; or, left of a nearer surface
/// in a row (a band the right camera cannot see), when the farther pixel
/// that would match the same right pixel matches it better by kMargin.
/// Rows and columns are independent, so the result does not depend on the
/// thread count.
void trim_fattening(const cv::Mat& grey_left, const cv::Mat& grey_right, cv::Point origin, int max_trim,
                    cv::Mat& disparity);

}  // namespace graspcell::stereo_detail
