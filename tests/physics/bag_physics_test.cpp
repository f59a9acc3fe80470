// Plastic bags in Bullet (docs/physics.md, "Plastic bags"): real worlds, real
// lift trials through run_lift_trial.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "grasps.hpp"
#include "physics/mass_properties.hpp"
#include "physics/physics.hpp"
#include "physics/world.hpp"
#include "shapes/bag.hpp"

namespace graspcell {
namespace {

/// One 0.06 x 0.04 x 0.05 m box (the demo box) resting at the origin, bare or
/// in a bag with the given friction.
Scene box_scene(double mass, std::optional<double> bag_friction, std::uint64_t seed = 1) {
  Scene s;
  ObjectSpec o;
  o.name = "box";
  o.shape.kind = ShapeKind::Box;
  o.shape.size = {0.06, 0.04, 0.05};
  o.mass = mass;
  o.friction = 0.6;
  o.X_WO.translation() = Eigen::Vector3d(0, 0, 0.025 + 0.012);
  if (bag_friction) {
    BagSpec b;
    b.friction = *bag_friction;
    b.seed = seed;
    build_bag(o.shape, b);
    o.bag = b;
  }
  s.objects.push_back(o);
  return s;
}

/// A centred top grasp closing across the box's 0.04 m side (y_W), finger
/// tips 5 mm above the platform, opened `opening` (m).
Grasp centred_top_grasp(const Eigen::Vector3d& c, const GripperSpec& g, double opening = 0.07) {
  return test::top_grasp(Eigen::Vector3d(c.x(), c.y(), test::top_height(g, 0.005)), opening);
}

struct Trial {
  SettledScene settled;
  LiftOutcome out;
};

Trial lift(const Scene& s, const LiftProtocol& p = {}, double opening = 0.07) {
  Trial t;
  t.settled = settle(s, SettleParams{});
  const GripperSpec g;
  t.out = run_lift_trial(s, t.settled, g, centred_top_grasp(t.settled.X_WO[0].translation(), g, opening), p);
  return t;
}

TEST(BagPhysics, ShellSurfaceMassPropertiesOfACubeShell) {
  // A thin cube shell of side a, mass m (m/6 per face): about z, the two z
  // faces give 2 (m/6)(a^2/6), the four side faces 4 (m/6)(a^2/4 + a^2/12):
  // I = 5/18 m a^2.
  TriangleMesh cube;
  const double h = 0.05;
  for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
  cube.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                    {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  const MassProperties mp = surface_mass_properties(cube, 0.6);
  const double a = 2 * h;
  EXPECT_NEAR(mp.p_OoCm_O.norm(), 0.0, 1e-12);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mp.I_Cm_O(k, k), 5.0 / 18.0 * 0.6 * a * a, 1e-9);
  EXPECT_NEAR(mp.I_Cm_O(0, 1), 0.0, 1e-12);
}

TEST(BagPhysics, BaggedBoxSettlesAtRestWithItsBag) {
  const Scene s = box_scene(0.2, 0.3);
  const SettledScene st = settle(s, SettleParams{});
  EXPECT_TRUE(st.at_rest);
  const Eigen::Isometry3d& X = st.X_WO[0];
  // The item hangs in the shell, which rests on the platform: it floats by
  // the clearance less the spring's sag (at most the travel).
  const double z = X.translation().z() - 0.025;
  std::cout << "bagged box settled: item bottom at " << z * 1000 << " mm, " << st.settle_time << " s\n";
  EXPECT_GT(z, 0.006 - 0.003 - 0.0015);
  EXPECT_LT(z, 0.006 + 0.0015);
  EXPECT_NEAR(X.translation().x(), 0.0, 0.003);
  EXPECT_NEAR(X.translation().y(), 0.0, 0.003);
  EXPECT_GT(X.linear()(2, 2), std::cos(3.0 * M_PI / 180));
}

TEST(BagPhysics, BagBodyIsSprungToTheItemWithCollisionsOff) {
  const Scene s = box_scene(0.2, 0.3);
  physics::World world{physics::WorldSettings{}};
  const std::vector<physics::ObjectBody> bodies = physics::add_scene(world, s, {});
  ASSERT_EQ(bodies.size(), 1u);
  ASSERT_NE(bodies[0].bag, nullptr);
  EXPECT_EQ(bodies[0].bag->getUserIndex(), 0);
  EXPECT_EQ(static_cast<physics::BodyKind>(bodies[0].bag->getUserIndex2()), physics::BodyKind::Bag);
  // Its weight is the bag's 5 g (simulated with a larger inertial mass).
  const physics::WorldSettings ws;
  const double inertial = 1.0 / bodies[0].bag->getInvMass();
  EXPECT_NEAR(inertial, std::max(0.005, ws.bag_min_inertial_mass), 1e-9);
  EXPECT_NEAR(-bodies[0].bag->getGravity().z() * inertial, 0.005 * physics::kGravity, 1e-6);
  EXPECT_FALSE(bodies[0].body->checkCollideWith(bodies[0].bag));
  EXPECT_TRUE(bodies[0].bag->getCollisionFlags() & btCollisionObject::CF_HAS_CONTACT_STIFFNESS_DAMPING);
}

TEST(BagPhysics, CentredTopGraspLiftsABaggedBoxWithMoreSlipThanBare) {
  const Trial bare = lift(box_scene(0.2, std::nullopt));
  const Trial bag = lift(box_scene(0.2, 0.3));
  std::cout << "bare: success " << bare.out.success << " slip " << bare.out.slip_mm << " mm tilt "
            << bare.out.tilt_deg << " deg, " << bare.out.wall_ms << " ms\n"
            << "bag:  success " << bag.out.success << " " << (bag.out.failure ? name(*bag.out.failure) : "") << " slip "
            << bag.out.slip_mm << " mm tilt " << bag.out.tilt_deg << " deg, " << bag.out.wall_ms << " ms\n";
  ASSERT_TRUE(bare.out.success) << (bare.out.failure ? name(*bare.out.failure) : "");
  ASSERT_TRUE(bag.out.success) << (bag.out.failure ? name(*bag.out.failure) : "");
  EXPECT_EQ(bag.out.object, 0);
  EXPECT_GE(bag.out.min_contacts, 2);
  // Measured 0.49 mm in the bag vs 0.009 mm bare (with the shake).
  EXPECT_GT(bag.out.slip_mm, bare.out.slip_mm + 0.2);
  EXPECT_GT(bag.out.slip_mm, 10.0 * bare.out.slip_mm);
  EXPECT_LT(bag.out.slip_mm, 5.0);
}

TEST(BagPhysics, LowFrictionBagOnAHeavyItemSlipsMoreOrDrops) {
  // 0.6 kg: bare, pad-item mu 0.8 x 0.6 holds with 28.8 N of friction
  // available; in a friction-0.1 bag (mu 0.08) only 4.8 N, less than its
  // 5.9 N weight: Coulomb says it drops during the lift. Opened 0.08 m: at
  // 0.07 the fingers come down on this bag's folds (collision during approach).
  const Trial bare = lift(box_scene(0.6, std::nullopt), {}, 0.08);
  const Trial slick = lift(box_scene(0.6, 0.1), {}, 0.08);
  std::cout << "0.6 kg bare: success " << bare.out.success << " slip " << bare.out.slip_mm << " mm; bag mu 0.1: "
            << (slick.out.failure ? name(*slick.out.failure) : "success") << " slip " << slick.out.slip_mm << " mm\n";
  ASSERT_TRUE(bare.out.success) << (bare.out.failure ? name(*bare.out.failure) : "");
  EXPECT_NE(slick.out.failure, LiftFailure::UnstableSimulation);
  EXPECT_NE(slick.out.failure, LiftFailure::CollisionDuringApproach);
  EXPECT_TRUE(!slick.out.success || slick.out.slip_mm > bare.out.slip_mm + 1.0);
  EXPECT_FALSE(slick.out.success);
}

TEST(BagPhysics, FingersComingDownOnAFlapCatchIt) {
  // A top grasp closing along the first flap's direction, opened 0.09 m: the
  // fingers clear the inflated hull but land on the flap (a fold caught).
  const Scene bagged = box_scene(0.2, 0.3);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : bagged.objects[0].bag->pieces.at(1).points) centre += p;
  const double phi = std::atan2(centre.y(), centre.x());
  const GripperSpec g;
  const Eigen::Vector3d y(std::cos(phi), std::sin(phi), 0.0), z(0.0, 0.0, -1.0);
  auto run = [&](const Scene& s) {
    const SettledScene st = settle(s, SettleParams{});
    Grasp grasp;
    grasp.X_WG.linear().col(0) = y.cross(z);
    grasp.X_WG.linear().col(1) = y;
    grasp.X_WG.linear().col(2) = z;
    const Eigen::Vector3d c = st.X_WO[0].translation();
    grasp.X_WG.translation() = Eigen::Vector3d(c.x(), c.y(), g.finger_length / 2 + 0.005);
    grasp.opening = 0.09;
    return run_lift_trial(s, st, g, grasp, {});
  };
  EXPECT_EQ(run(bagged).failure, LiftFailure::CollisionDuringApproach);
  EXPECT_TRUE(run(box_scene(0.2, std::nullopt)).success);
}

TEST(BagPhysics, BaggedTrialsAreDeterministicAndStable) {
  const Scene s = box_scene(0.2, 0.3, 5);
  const Trial a = lift(s), b = lift(s);
  EXPECT_EQ(a.out.success, b.out.success);
  EXPECT_EQ(a.out.slip_mm, b.out.slip_mm);
  EXPECT_EQ(a.out.tilt_deg, b.out.tilt_deg);
  EXPECT_NE(a.out.failure, LiftFailure::UnstableSimulation);
}

}  // namespace
}  // namespace graspcell
