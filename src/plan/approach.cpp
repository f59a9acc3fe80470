/// Criterion 1 along the lift trial's path: the approach from the pre-grasp
/// pose and the lift (docs/criteria.md, Collision along the path).
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "plan/criteria.hpp"

namespace graspcell {

ApproachPath approach_path(const LiftProtocol& protocol) {
  return ApproachPath{protocol.pregrasp_offset, protocol.lift_height};
}

namespace plan_detail {

Elimination collision_elimination(CollisionPhase phase) {
  switch (phase) {
    case CollisionPhase::Grasp: return Elimination::Collision;
    case CollisionPhase::Approach: return Elimination::ApproachCollision;
    case CollisionPhase::UnseenApproach: return Elimination::UnseenApproach;
    case CollisionPhase::Lift: return Elimination::LiftCollision;
    case CollisionPhase::None: break;
  }
  throw std::logic_error("collision_elimination: no collision");
}

bool approach_collision(const SurfaceModel& model, const ModelBounds& bounds,
                        const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                        const Eigen::Isometry3d& X_WG, double opening, const ApproachPath& path) {
  const Eigen::Vector3d sweep = path.pregrasp_offset * X_WG.linear().col(2);
  return swept_gripper_collision(model, bounds, obstacles,
                                 gripper_boxes_W(gripper, pregrasp_pose(X_WG, path.pregrasp_offset), opening), sweep, {});
}

bool lift_collision(const SurfaceModel& model, const ModelBounds& bounds, const ModelObject& object,
                    const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                    const Eigen::Isometry3d& X_WG, double opening, double closed_opening, const ApproachPath& path) {
  std::vector<char> rises(model.objects.size(), 0);
  for (size_t o = 0; o < model.objects.size(); ++o)
    rises[o] = &model.objects[o] == &object || reachable_extrusions(model.objects[o], gripper, X_WG, opening) > 0;
  return swept_gripper_collision(model, bounds, obstacles, gripper_boxes_W(gripper, X_WG, closed_opening),
                                 Eigen::Vector3d(0.0, 0.0, path.lift_height), rises);
}

CollisionPhase approach_phase(const SurfaceModel& model, const ModelBounds& bounds,
                              const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                              const Eigen::Isometry3d& X_WG, double opening, const ApproachPath& path) {
  if (collision(model, bounds, obstacles, gripper, X_WG, opening)) return CollisionPhase::Grasp;
  // A zero offset sweeps nothing beyond the grasp pose.
  if (path.pregrasp_offset > 0.0 && approach_collision(model, bounds, obstacles, gripper, X_WG, opening, path))
    return CollisionPhase::Approach;
  if (!model.unseen.empty() &&
      swept_gripper_unseen(model.unseen, gripper_boxes_W(gripper, pregrasp_pose(X_WG, path.pregrasp_offset), opening),
                           path.pregrasp_offset * X_WG.linear().col(2)))
    return CollisionPhase::UnseenApproach;
  return CollisionPhase::None;
}

double closed_opening(const std::vector<FaceProbe>& faces, const GripperSpec& gripper, double opening) {
  double side_min[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (const auto& face : faces)
    for (const auto& ray : face.rays)
      if (ray) side_min[face.side] = std::min(side_min[face.side], ray->gap);
  const double closed = opening - side_min[0] - side_min[1];  // -inf if a side has no hit
  return std::clamp(closed, std::min(gripper.opening_min, opening), opening);
}

}  // namespace plan_detail
}  // namespace graspcell
