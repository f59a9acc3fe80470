#include "scene/gripper.hpp"

namespace graspcell {

std::vector<GripperBox> gripper_boxes(const GripperSpec& g, double opening) {
  std::vector<GripperBox> boxes;
  const Eigen::Vector3d finger_half(g.finger_width / 2, g.finger_thickness / 2, g.finger_length / 2);
  const double pad_offset = opening / 2 + g.finger_thickness / 2;

  auto add = [&](GripperPart part, const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
    GripperBox b{part, {}};
    b.box.X_WB = Eigen::Isometry3d::Identity();
    b.box.X_WB.translation() = centre;
    b.box.half_extents = half;
    boxes.push_back(b);
  };
  add(GripperPart::Palm, Eigen::Vector3d(0, 0, -g.finger_length / 2 - g.palm_size.z() / 2), g.palm_size / 2);
  add(GripperPart::SingleFinger, Eigen::Vector3d(0, -pad_offset, 0), finger_half);
  add(GripperPart::PairFinger, Eigen::Vector3d(-g.finger_spacing / 2, pad_offset, 0), finger_half);
  add(GripperPart::PairFinger, Eigen::Vector3d(g.finger_spacing / 2, pad_offset, 0), finger_half);
  return boxes;
}

}  // namespace graspcell
