#pragma once
/// A grasp to execute: what the planner produces and the lift trial consumes.
#include <string>

#include <Eigen/Geometry>

namespace graspcell {

/// A grasp to execute: gripper pose X_WG (frame G of scene/gripper.hpp) and
/// the opening (m) before closing.
struct Grasp {
  std::string gripper;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  double opening = 0.0;
};

/// The pre-grasp pose of a grasp at X_WG: moved back `offset` (m, >= 0)
/// along -z_G, the orientation kept. The lift trial starts there and the
/// planner's approach check sweeps from there.
inline Eigen::Isometry3d pregrasp_pose(const Eigen::Isometry3d& X_WG, double offset) {
  Eigen::Isometry3d X_WG_pre = X_WG;
  X_WG_pre.translation() -= offset * X_WG.linear().col(2);
  return X_WG_pre;
}

}  // namespace graspcell
