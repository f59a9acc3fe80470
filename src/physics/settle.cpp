#include <cmath>
#include <stdexcept>

#include "physics/physics.hpp"
#include "physics/world.hpp"

namespace graspcell {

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
  double quiet = 0.0;  // s all objects have been below the rest speeds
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
    for (const physics::ObjectBody& o : objects) {
      still = still && o.body->getLinearVelocity().length() < params.rest_speed &&
              o.body->getAngularVelocity().length() < params.rest_angular_speed;
      // A bagged object is at rest only with its bag.
      still = still && (o.bag == nullptr || (o.bag->getLinearVelocity().length() < params.rest_speed &&
                                              o.bag->getAngularVelocity().length() < params.rest_angular_speed));
    }
    quiet = still ? quiet + params.time_step : 0.0;
    if (quiet >= params.rest_duration - 1e-9) {
      out.at_rest = true;
      break;
    }
  }
  out.settle_time = static_cast<double>(step) * params.time_step;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    out.X_WO.push_back(blew_up ? scene.objects[i].X_WO : objects[i].X_WO());
  }
  return out;
}

}  // namespace graspcell
