// Objects frozen until reached (docs/physics.md, "Objects frozen until
// reached"): real Bullet worlds, stepped as run_lift_trial steps them.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "grasps.hpp"
#include "parsing/load.hpp"
#include "physics/physics.hpp"
#include "physics/world.hpp"

namespace graspcell {
namespace {

ObjectSpec box_at(const std::string& name, double x, double y) {
  ObjectSpec o;
  o.name = name;
  o.shape.kind = ShapeKind::Box;
  o.shape.size = Eigen::Vector3d(0.04, 0.04, 0.04);
  o.mass = 0.2;
  o.friction = 0.6;
  o.X_WO = Eigen::Isometry3d::Identity();
  o.X_WO.translation() = Eigen::Vector3d(x, y, 0.02);
  return o;
}

/// Two 40 mm boxes resting on the platform, `a` at x = 0 and `b` at x = gap + 0.04.
Scene two_boxes(double gap) {
  Scene s;
  s.objects = {box_at("a", 0.0, 0.0), box_at("b", 0.04 + gap, 0.0)};
  return s;
}

TEST(FrozenUntilReached, AReleasedObjectReleasesTheFrozenOneItPushes) {
  const Scene s = two_boxes(0.03);
  physics::World world{physics::WorldSettings{}};
  const std::vector<physics::ObjectBody> bodies = physics::add_scene(world, s, {});
  physics::FrozenUntilReached frozen(bodies, 0.01);
  ASSERT_TRUE(frozen.frozen(0));
  ASSERT_TRUE(frozen.frozen(1));
  // A box around a only (b is 30 mm away, beyond the 10 mm wake distance).
  frozen.release_within(btVector3(-0.021, -0.021, 0.0), btVector3(0.021, 0.021, 0.041));
  EXPECT_FALSE(frozen.frozen(0));
  EXPECT_TRUE(frozen.frozen(1));
  const btTransform b_start = bodies[1].body->getWorldTransform();

  bodies[0].body->setLinearVelocity(btVector3(0.5, 0, 0));  // slides into b
  int released_at = -1;
  for (int k = 0; k < 240; ++k) {
    world.step(1.0 / 240);
    if (frozen.frozen(1)) {
      // Untouched, b has not moved by a single bit.
      EXPECT_EQ(bodies[1].body->getWorldTransform().getOrigin(), b_start.getOrigin());
      ASSERT_TRUE(bodies[0].body->getWorldTransform().getOrigin().x() < 0.04 + 0.03 - 0.04) << "a went into b";
    }
    if (frozen.wake_reached(world.dynamics()) > 0 && released_at < 0) released_at = k;
  }
  ASSERT_GE(released_at, 0) << "b was never released";
  EXPECT_FALSE(frozen.frozen(1));
  // Released before a could touch it: a is 30 mm away at 0.5 m/s (~60 ms,
  // less with friction), the release comes 10 mm before contact.
  EXPECT_GT(released_at, 1);
  EXPECT_GT(bodies[1].body->getWorldTransform().getOrigin().x() - b_start.getOrigin().x(), 0.001)
      << "b was released but a did not push it";
  // b stays a free body on the platform: resting, not sunk or launched.
  EXPECT_NEAR(bodies[1].body->getWorldTransform().getOrigin().z(), 0.02, 0.002);
}

TEST(FrozenUntilReached, AFrozenObjectIsReleasedByAnAwakeBodysContact) {
  Scene s;
  s.objects = {box_at("a", 0.0, 0.0)};
  physics::World world{physics::WorldSettings{}};
  const std::vector<physics::ObjectBody> bodies = physics::add_scene(world, s, {});
  physics::FrozenUntilReached frozen(bodies, 0.01);
  // A 0.5 kg, 20 mm cube (not a scene object, so awake) dropped onto the box
  // from 50 mm: it hits at about 1 m/s, 4 mm per step.
  auto cube_shape = std::make_unique<btBoxShape>(btVector3(0.01, 0.01, 0.01));
  btCollisionShape* cube_ptr = world.own_shape(std::move(cube_shape));
  btVector3 inertia;
  cube_ptr->calculateLocalInertia(0.5, inertia);
  btTransform X(btQuaternion::getIdentity(), btVector3(0, 0, 0.04 + 0.05));
  btRigidBody* cube = world.add_body(cube_ptr, 0.5, inertia, X, physics::BodyKind::Obstacle, -1, 0.6);
  const btTransform a_start = bodies[0].body->getWorldTransform();
  bool released = false;
  for (int k = 0; k < 120 && !released; ++k) {
    world.step(1.0 / 240);
    released = frozen.wake_reached(world.dynamics()) > 0;
    if (!released) {
      EXPECT_EQ(bodies[0].body->getWorldTransform().getOrigin(), a_start.getOrigin());
    }
  }
  ASSERT_TRUE(released) << "the cube never released the box";
  EXPECT_GT(cube->getWorldTransform().getOrigin().z(), 0.04 + 0.01 - 0.002) << "the cube went into the box";
  for (int k = 0; k < 240; ++k) world.step(1.0 / 240);
  // The cube rests on the box and the box, now dynamic, on the platform.
  EXPECT_NEAR(cube->getWorldTransform().getOrigin().z(), 0.05, 0.002);
  EXPECT_NEAR(bodies[0].body->getWorldTransform().getOrigin().z(), 0.02, 0.002);
}

TEST(FrozenUntilReached, AFarBystanderChangesNoTrialAndIsNotDisturbed) {
  const Scene s = load_scene(std::filesystem::path(GRASPCELL_SOURCE_DIR) / "scenes/demo.yaml");
  const SettledScene st = settle(s, SettleParams{});
  ASSERT_TRUE(st.at_rest);
  const GripperSpec g;
  const Eigen::Vector3d c = st.X_WO[0].translation();  // centred top grasp on the box; the cylinder is 0.2 m away
  const Grasp grasp = test::top_grasp({c.x(), c.y(), test::top_height(g, 0.005)}, 0.06);
  LiftProtocol awake;
  awake.freeze_until_reached = false;
  const LiftOutcome a = run_lift_trial(s, st, g, grasp, awake);
  const LiftOutcome f = run_lift_trial(s, st, g, grasp, LiftProtocol{});
  ASSERT_TRUE(f.success) << (f.failure ? name(*f.failure) : "");
  EXPECT_EQ(f.success, a.success);
  EXPECT_EQ(f.object, a.object);
  EXPECT_EQ(f.sim_s, a.sim_s);
  EXPECT_NEAR(f.slip_mm, a.slip_mm, 0.05);
  EXPECT_NEAR(f.tilt_deg, a.tilt_deg, 0.05);
  EXPECT_EQ(f.disturbance_mm, 0.0);  // frozen: not a bit of drift
}

}  // namespace
}  // namespace graspcell
