#pragma once
// Grasps the physics tests share.
#include "physics/physics.hpp"

namespace graspcell::test {

/// A top grasp: z_G = -z_W, y_G = +y_W (closing across the object's y
/// side), x_G = y_G x z_G = -x_W; origin at p_WG.
inline Grasp top_grasp(const Eigen::Vector3d& p_WG, double opening) {
  Grasp g;
  g.gripper = "default";
  g.X_WG = Eigen::Isometry3d::Identity();
  g.X_WG.linear().col(0) = -Eigen::Vector3d::UnitX();
  g.X_WG.linear().col(1) = Eigen::Vector3d::UnitY();
  g.X_WG.linear().col(2) = -Eigen::Vector3d::UnitZ();
  g.X_WG.translation() = p_WG;
  g.opening = opening;
  return g;
}

/// Origin height of a top grasp whose finger tips stop `clearance` above the
/// platform.
inline double top_height(const GripperSpec& g, double clearance) { return g.finger_length / 2 + clearance; }

}  // namespace graspcell::test
