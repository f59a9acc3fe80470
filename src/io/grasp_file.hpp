#pragma once
/// Grasps to execute, read from a file: graspcell's own grasps.json or a CSV
/// from any planner (format: docs/formats.md, "Grasp CSV"). Bad input throws
/// InputError naming the file, line and column (or JSON key).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "geometry/geometry.hpp"

namespace graspcell {

/// One grasp of a grasps file.
struct GraspEntry {
  std::string gripper;    ///< gripper name (a CSV's default when it has no `gripper` column)
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();  ///< gripper frame G in world (docs/grippers.md)
  double width = 0.0;     ///< opening before closing, between the opposing pad faces (m), >= 0
  int line = 0;           ///< 1-based line of a CSV row; 0 for grasps.json
  std::optional<int> id;  ///< candidate id (grasps.json only)
};

/// Reads `file`: grasps.json (a `.json` file) gives its non-eliminated
/// candidates by score, highest first, ties by lower id; a CSV gives its rows
/// in file order. At most `top` entries (all if nullopt). `default_gripper`
/// fills the gripper of CSV rows without a `gripper` column (or with an empty
/// value). Throws InputError.
std::vector<GraspEntry> read_grasp_file(const std::filesystem::path& file, const std::string& default_gripper,
                                        std::optional<int> top);

/// X_WG from approach a (z_G) and closing direction b (y_G minus its
/// a-component, normalised), x_G = y_G × z_G, at origin p_WG. Returns nullopt
/// if a is (near) zero or b is (near) parallel to a.
std::optional<Eigen::Isometry3d> pose_from_axes(const Eigen::Vector3d& p_WG, const Eigen::Vector3d& approach,
                                                const Eigen::Vector3d& closing);

}  // namespace graspcell
