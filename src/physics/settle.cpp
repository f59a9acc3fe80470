#include <cmath>
#include <stdexcept>
#include <vector>

#include "physics/physics.hpp"
#include "physics/world.hpp"

namespace graspcell {

bool off_platform(const Eigen::Vector3d& p_WC, const Platform& platform, double lost_depth) {
  return std::abs(p_WC.x()) > 0.5 * platform.size.x() || std::abs(p_WC.y()) > 0.5 * platform.size.y() ||
         p_WC.z() < -lost_depth;
}

SettledScene settle(const Scene& scene, const SettleParams& params) {
  if (!(params.time_step > 0.0) || !(params.max_time >= 0.0) || params.solver_iterations < 1) {
    throw std::invalid_argument("settle: time_step must be > 0, max_time >= 0, solver_iterations >= 1");
  }
  physics::WorldSettings ws;
  ws.solver_iterations = params.solver_iterations;
  ws.rolling_friction = params.rolling_friction;
  ws.spinning_friction = params.spinning_friction;
  physics::World world(ws);
  const std::vector<physics::ObjectBody> objects = physics::add_scene(world, scene, {});

  SettledScene out;
  const long max_steps = std::lround(std::ceil(params.max_time / params.time_step - 1e-9));
  // At rest: every body (bags included) moved less than rest_speed x
  // rest_duration, and turned less than rest_angular_speed x rest_duration,
  // since the start of a window of rest_duration. A mean speed over the window,
  // not the instantaneous one: bodies at rest on a face jitter in Bullet
  // (a few mm/s, a few 0.01 rad/s) without going anywhere.
  std::vector<const btRigidBody*> bodies;
  for (const physics::ObjectBody& o : objects) {
    bodies.push_back(o.body);
    if (o.bag != nullptr) bodies.push_back(o.bag);
  }
  auto poses = [&bodies]() {
    std::vector<btTransform> X;
    for (const btRigidBody* b : bodies) X.push_back(b->getWorldTransform());
    return X;
  };
  std::vector<btTransform> window_start = poses();
  const double max_move = params.rest_speed * params.rest_duration;
  const double max_turn = params.rest_angular_speed * params.rest_duration;
  double quiet = 0.0;  // s since the window started
  long step = 0;
  bool blew_up = false;
  while (step < max_steps) {
    world.step(params.time_step);
    ++step;
    // Speeds far beyond any drop are a blow-up, not a slow settle.
    if (physics::unstable(world.dynamics(), 50.0, 500.0)) {
      blew_up = true;
      break;
    }
    bool still = true;
    for (std::size_t b = 0; b < bodies.size() && still; ++b) {
      const btTransform& X = bodies[b]->getWorldTransform();
      const btTransform& X0 = window_start[b];
      const btQuaternion turn = X0.getRotation().inverse() * X.getRotation();
      still = (X.getOrigin() - X0.getOrigin()).length() < max_move && turn.getAngle() < max_turn;
    }
    if (still) {
      quiet += params.time_step;
    } else {
      window_start = poses();
      quiet = 0.0;
    }
    if (quiet >= params.rest_duration - 1e-9) {
      out.at_rest = true;
      break;
    }
  }
  out.settle_time = static_cast<double>(step) * params.time_step;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    out.X_WO.push_back(blew_up ? scene.objects[i].X_WO : objects[i].X_WO());
    if (blew_up) continue;  // the initial poses are returned: nothing is lost
    const Eigen::Vector3d p_WC = physics::to_eigen(objects[i].body->getCenterOfMassPosition());
    if (off_platform(p_WC, scene.platform, params.lost_depth)) out.lost.push_back({static_cast<int>(i), p_WC});
  }
  return out;
}

}  // namespace graspcell
