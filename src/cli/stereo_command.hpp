#pragma once
/// `graspcell stereo`: disparity (and a point cloud) from an external
/// rectified pair, e.g. a real camera's.
#include <filesystem>
#include <optional>
#include <ostream>

namespace graspcell {

/// What `graspcell stereo` was asked to do.
struct StereoRequest {
  std::filesystem::path left, right;  ///< rectified pair (any image OpenCV reads; grey or colour)
  int num_disparities = 64;           ///< px, positive multiple of 16
  int min_disparity = 0;              ///< px
  std::optional<std::filesystem::path> camera;  ///< OpenCV FileStorage camera (io.hpp write_camera form)
  std::filesystem::path out;
};

/// Writes out/disparity.pfm (left reference, px, inf = none) and, with a
/// camera file, out/cloud.ply (world frame of the camera file's
/// T_world_left, or the left camera frame without one). Throws InputError on
/// bad input before anything is written.
void run_stereo(const StereoRequest& request, std::ostream& log);

}  // namespace graspcell
