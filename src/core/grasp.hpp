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

}  // namespace graspcell
