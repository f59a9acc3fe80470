#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "grasps.hpp"
#include "parsing/load.hpp"
#include "physics/mass_properties.hpp"
#include "physics/physics.hpp"
#include "shapes/generators.hpp"

namespace graspcell {
namespace {
using test::top_grasp;
using test::top_height;

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

ObjectSpec box_object(const std::string& name, const Eigen::Vector3d& size, double mass, const Eigen::Isometry3d& X) {
  ObjectSpec o;
  o.name = name;
  o.shape.kind = ShapeKind::Box;
  o.shape.size = size;
  o.mass = mass;
  o.friction = 0.6;
  o.X_WO = X;
  return o;
}

/// The shipped demo scene (scenes/demo.yaml): the box 0.06 x 0.04 x 0.05 m
/// at (-0.1, 0.05) and the cylinder r 0.03 m, h 0.08 m at (0.1, -0.05).
Scene demo_scene() { return load_scene(std::filesystem::path(GRASPCELL_SOURCE_DIR) / "scenes/demo.yaml"); }

Scene single_box_scene(const Eigen::Vector3d& size, double mass, const Eigen::Vector3d& p) {
  Scene s;
  s.objects.push_back(box_object("box", size, mass, at(p.x(), p.y(), p.z())));
  return s;
}


SettledScene settled(const Scene& s) {
  const SettledScene out = settle(s, SettleParams{});
  EXPECT_TRUE(out.at_rest);
  return out;
}

double tilt_from_upright_deg(const Eigen::Isometry3d& X) {
  return std::acos(std::clamp(X.linear().col(2).z(), -1.0, 1.0)) * 180.0 / kPi;
}

TEST(Settle, BoxDroppedFromFiveMillimetresRestsUpright) {
  const Scene s = single_box_scene({0.06, 0.04, 0.05}, 0.2, {0.0, 0.0, 0.025 + 0.005});
  const SettledScene out = settle(s, SettleParams{});
  ASSERT_TRUE(out.at_rest);
  EXPECT_GT(out.settle_time, 0.0);
  EXPECT_NEAR(out.X_WO[0].translation().z(), 0.025, 1e-3);
  EXPECT_NEAR(out.X_WO[0].translation().x(), 0.0, 1e-3);
  EXPECT_NEAR(out.X_WO[0].translation().y(), 0.0, 1e-3);
  EXPECT_LT(tilt_from_upright_deg(out.X_WO[0]), 0.5);
}

TEST(Settle, CylinderRestsOnItsBase) {
  Scene s = demo_scene();
  s.objects.erase(s.objects.begin());
  const SettledScene out = settle(s, SettleParams{});
  ASSERT_TRUE(out.at_rest);
  EXPECT_NEAR(out.X_WO[0].translation().z(), 0.04, 1e-3);
  EXPECT_LT(tilt_from_upright_deg(out.X_WO[0]), 0.5);
}

TEST(Settle, BoxDroppedOnThePlatformIsNotLost) {
  // Near the edge of the default 0.6 x 0.6 m platform, but with its centre on it.
  const Scene s = single_box_scene({0.06, 0.04, 0.05}, 0.2, {0.27, -0.27, 0.03});
  const SettledScene out = settle(s, SettleParams{});
  ASSERT_TRUE(out.at_rest);
  EXPECT_TRUE(out.lost.empty());
}

TEST(Settle, BoxDroppedBeyondThePlatformEdgeIsLostWhereItFell) {
  // Two boxes: one on the platform, one dropped 5 cm beyond its +x edge (x = 0.3 m).
  Scene s = single_box_scene({0.06, 0.04, 0.05}, 0.2, {0.0, 0.0, 0.03});
  s.objects.push_back(box_object("off", {0.04, 0.04, 0.04}, 0.1, at(0.35, 0.0, 0.03)));
  SettleParams params;
  params.max_time = 1.0;
  const SettledScene out = settle(s, params);
  EXPECT_FALSE(out.at_rest);  // it is still falling
  ASSERT_EQ(out.lost.size(), 1u);
  EXPECT_EQ(out.lost[0].object, 1);
  EXPECT_NEAR(out.lost[0].p_WC.x(), 0.35, 1e-3);
  // Free fall for 1 s from z = 0.03 m: 0.03 - 9.81 / 2 m.
  EXPECT_NEAR(out.lost[0].p_WC.z(), 0.03 - 0.5 * 9.81, 0.05);
  EXPECT_TRUE(out.lost[0].p_WC.isApprox(out.X_WO[1].translation(), 1e-6));  // a box's centre is its frame's origin
}

TEST(Settle, CentreBelowThePlatformTopByMoreThanLostDepthIsOffThePlatform) {
  const Platform platform;  // 0.6 x 0.6 m
  EXPECT_FALSE(off_platform({0.0, 0.0, 0.02}, platform, 0.01));
  EXPECT_FALSE(off_platform({0.299, -0.299, -0.0099}, platform, 0.01));
  EXPECT_TRUE(off_platform({0.0, 0.0, -0.0101}, platform, 0.01));
  EXPECT_TRUE(off_platform({0.301, 0.0, 0.02}, platform, 0.01));
  EXPECT_TRUE(off_platform({0.0, -0.301, 0.02}, platform, 0.01));
}

TEST(Settle, IsBitIdenticalTwice) {
  const Scene s = demo_scene();
  const SettledScene a = settle(s, SettleParams{});
  const SettledScene b = settle(s, SettleParams{});
  ASSERT_EQ(a.X_WO.size(), 2u);
  EXPECT_EQ(a.settle_time, b.settle_time);
  for (std::size_t i = 0; i < a.X_WO.size(); ++i) {
    EXPECT_TRUE(a.X_WO[i].matrix() == b.X_WO[i].matrix()) << "object " << i;
  }
}

TEST(Lift, CentredTopGraspOnTheDemoBoxHolds) {
  const Scene s = demo_scene();
  const SettledScene st = settled(s);
  const GripperSpec g;
  const Eigen::Vector3d c = st.X_WO[0].translation();
  const LiftOutcome out = run_lift_trial(s, st, g, top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.06), {});
  EXPECT_TRUE(out.success) << (out.failure ? name(*out.failure) : "");
  EXPECT_FALSE(out.failure.has_value());
  EXPECT_EQ(out.object, 0);
  EXPECT_LT(out.slip_mm, 1.0);
  EXPECT_LT(out.tilt_deg, 1.0);
  EXPECT_NEAR(out.lift_height, LiftProtocol{}.lift_height, 0.002);
  EXPECT_GE(out.min_contacts, 2);
  EXPECT_LT(out.disturbance_mm, 0.5);  // the cylinder is 0.2 m away
  EXPECT_GT(out.score, 0.9);
  EXPECT_LE(out.score, 1.0);
  EXPECT_GT(out.sim_s, 0.0);
}

TEST(Lift, SameTrialTwiceIsIdentical) {
  const Scene s = demo_scene();
  const SettledScene st = settled(s);
  const GripperSpec g;
  const Eigen::Vector3d c = st.X_WO[0].translation();
  const Grasp grasp = top_grasp({c.x() + 0.005, c.y(), top_height(g, 0.005)}, 0.06);
  const LiftOutcome a = run_lift_trial(s, st, g, grasp, {});
  const LiftOutcome b = run_lift_trial(s, st, g, grasp, {});
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.failure, b.failure);
  EXPECT_EQ(a.object, b.object);
  EXPECT_EQ(a.lift_height, b.lift_height);
  EXPECT_EQ(a.slip_mm, b.slip_mm);
  EXPECT_EQ(a.tilt_deg, b.tilt_deg);
  EXPECT_EQ(a.min_contacts, b.min_contacts);
  EXPECT_EQ(a.disturbance_mm, b.disturbance_mm);
  EXPECT_EQ(a.score, b.score);
  EXPECT_EQ(a.sim_s, b.sim_s);
}

TEST(Lift, GraspOnThinAirIsMissed) {
  const Scene s = demo_scene();
  const SettledScene st = settled(s);
  const GripperSpec g;
  const LiftOutcome out = run_lift_trial(s, st, g, top_grasp({0.1, 0.2, top_height(g, 0.005)}, 0.06), {});
  EXPECT_FALSE(out.success);
  EXPECT_EQ(out.failure, LiftFailure::Missed);
  EXPECT_EQ(out.score, 0.0);
  EXPECT_LT(out.disturbance_mm, 0.5);
}

TEST(Lift, SideGraspOnATallBoxHolds) {
  // The demo box (0.05 m tall) cannot be side-grasped: the 0.12 m palm would
  // reach below the platform. A standing 0.05 x 0.05 x 0.12 box can.
  const Scene s = single_box_scene({0.05, 0.05, 0.12}, 0.2, {0.0, 0.0, 0.061});
  const SettledScene st = settled(s);
  const GripperSpec g;
  Grasp grasp;
  grasp.X_WG = Eigen::Isometry3d::Identity();
  grasp.X_WG.linear().col(0) = -Eigen::Vector3d::UnitZ();  // pair split vertically
  grasp.X_WG.linear().col(1) = Eigen::Vector3d::UnitY();
  grasp.X_WG.linear().col(2) = Eigen::Vector3d::UnitX();   // approach along +x_W
  grasp.X_WG.translation() = Eigen::Vector3d(0.0, 0.0, 0.075);
  grasp.opening = 0.07;
  const LiftOutcome out = run_lift_trial(s, st, g, grasp, {});
  EXPECT_TRUE(out.success) << (out.failure ? name(*out.failure) : "");
  EXPECT_EQ(out.object, 0);
  EXPECT_LT(out.slip_mm, 2.0);
  EXPECT_GE(out.lift_height, LiftProtocol{}.success_min_rise);
}

TEST(Lift, ApproachThroughAnObstacleIsACollision) {
  Scene s = demo_scene();
  ObstacleSpec plate;
  plate.name = "plate";
  plate.shape.kind = ShapeKind::Box;
  plate.shape.size = Eigen::Vector3d(0.12, 0.12, 0.01);
  plate.X_WO = at(-0.1, 0.05, 0.07);
  s.obstacles.push_back(plate);
  const SettledScene st = settled(s);
  const GripperSpec g;
  LiftProtocol p;
  p.pregrasp_offset = 0.1;  // start with the tips above the plate
  const Eigen::Vector3d c = st.X_WO[0].translation();
  const LiftOutcome out = run_lift_trial(s, st, g, top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.06), p);
  EXPECT_FALSE(out.success);
  EXPECT_EQ(out.failure, LiftFailure::CollisionDuringApproach);
  EXPECT_EQ(out.object, 0);
}

TEST(Lift, TipsIntoThePlatformIsACollision) {
  const Scene s = demo_scene();
  const SettledScene st = settled(s);
  const GripperSpec g;
  const LiftOutcome out = run_lift_trial(s, st, g, top_grasp({0.1, 0.2, top_height(g, -0.005)}, 0.06), {});
  EXPECT_EQ(out.failure, LiftFailure::CollisionDuringApproach);
}

TEST(Lift, FingersLandingOnTheObjectIsACollision) {
  // An opening narrower than the box (0.035 < 0.04 m): the finger tips come
  // down on its top face.
  const Scene s = demo_scene();
  const SettledScene st = settled(s);
  const GripperSpec g;
  const Eigen::Vector3d c = st.X_WO[0].translation();
  const LiftOutcome out = run_lift_trial(s, st, g, top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.035), {});
  EXPECT_EQ(out.failure, LiftFailure::CollisionDuringApproach);
  EXPECT_EQ(out.object, 0);
}

TEST(Lift, TopGraspOnTheDemoCylinderHolds) {
  // Origin 0.07 m up keeps the palm above the cylinder's top (0.08 m).
  const Scene s = demo_scene();
  const SettledScene st = settled(s);
  const GripperSpec g;
  const Eigen::Vector3d c = st.X_WO[1].translation();
  // A standing cylinder in flat pads is chaotic (docs/physics.md,
  // Limitations): moving the grasp by 0.2 mm can take its slip from 0.2 to
  // 15 mm. So the grasp is tried from a 3 x 3 grid of origins 0.2 mm apart:
  // lift and hold must hold from each, with a median slip under 1 mm.
  LiftProtocol no_shake;
  no_shake.shake_enabled = false;
  std::vector<double> slips, tilts;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      const Eigen::Vector3d p(c.x() + 0.0002 * i, c.y() + 0.0002 * j, 0.07);
      const LiftOutcome held = run_lift_trial(s, st, g, top_grasp(p, 0.08), no_shake);
      EXPECT_TRUE(held.success) << i << " " << j << ": " << (held.failure ? name(*held.failure) : "");
      EXPECT_EQ(held.object, 1);
      slips.push_back(held.slip_mm);
      tilts.push_back(held.tilt_deg);
    }
  }
  std::nth_element(slips.begin(), slips.begin() + 4, slips.end());
  std::nth_element(tilts.begin(), tilts.begin() + 4, tilts.end());
  EXPECT_LT(slips[4], 1.0);
  EXPECT_LT(tilts[4], 2.0);
  const LiftOutcome shaken = run_lift_trial(s, st, g, top_grasp({c.x(), c.y(), 0.07}, 0.08), {});
  EXPECT_TRUE(shaken.success) << (shaken.failure ? name(*shaken.failure) : "");
  EXPECT_EQ(shaken.object, 1);
}

TEST(Lift, LyingCylinderPrismIsGraspedAcrossItsAxisWithoutDeepContacts) {
  // A cylinder r 0.03 m, h 0.12 m lying along x_W, grasped from above across
  // its axis at five places along it and two heights. As a 32-sided prism
  // with polyhedral features (cylinder_sides) the fingers' SAT narrow phase
  // keeps every contact shallow: no trial may end unstable even with
  // max_penetration cut from 10 to 3 mm, and the centred grasp lifts (as
  // Bullet's implicit cylinder, cylinder_sides 0, the centred grasp's
  // approach collides).
  Scene s;
  ObjectSpec c;
  c.name = "lying_cylinder";
  c.shape.kind = ShapeKind::Cylinder;
  c.shape.radius = 0.03;
  c.shape.height = 0.12;
  c.mass = 0.2;
  c.friction = 0.6;
  c.X_WO = at(0.0, 0.0, 0.0305);
  c.X_WO.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.objects.push_back(c);
  SettleParams no_roll;  // an implicit cylinder settling on its side rolls on without rolling friction
  no_roll.rolling_friction = 0.01;
  const SettledScene st = settle(s, no_roll);
  ASSERT_TRUE(st.at_rest);
  const Eigen::Vector3d p = st.X_WO[0].translation();
  const GripperSpec g;
  LiftProtocol strict;
  strict.max_penetration = 0.003;
  ASSERT_EQ(strict.cylinder_sides, 32);
  for (const double x : {-0.04, -0.02, 0.0, 0.02, 0.04}) {
    for (const double clearance : {0.005, 0.015}) {
      const Eigen::Vector3d p_WG(p.x() + x, p.y(), top_height(g, clearance));
      const LiftOutcome out = run_lift_trial(s, st, g, top_grasp(p_WG, 0.08), strict);
      EXPECT_NE(out.failure, LiftFailure::UnstableSimulation)
          << "x " << x << ", clearance " << clearance << ": "
          << (out.instability ? out.instability->condition : std::string());
      if (x == 0.0) {
        EXPECT_TRUE(out.success) << "clearance " << clearance << ": " << (out.failure ? name(*out.failure) : "");
      }
    }
  }
}

TEST(Lift, HeavyBoxIsDropped) {
  // 5 kg weighs 49 N; 20 N drives through the linkage squeeze with 30 N per
  // side, friction 0.8 * 0.6 on two sides holds at most 28.8 N.
  const Scene s = single_box_scene({0.06, 0.04, 0.05}, 5.0, {0.0, 0.0, 0.026});
  const SettledScene st = settled(s);
  const GripperSpec g;
  const LiftOutcome out = run_lift_trial(s, st, g, top_grasp({0.0, 0.0, top_height(g, 0.005)}, 0.06), {});
  EXPECT_FALSE(out.success);
  EXPECT_EQ(out.failure, LiftFailure::DroppedDuringLift);
  EXPECT_LT(out.lift_height, LiftProtocol{}.success_min_rise);
  EXPECT_EQ(out.score, 0.0);
}

TEST(Lift, OffCentroidGraspOnALongBarTiltsMore) {
  const Scene s = single_box_scene({0.3, 0.04, 0.04}, 1.0, {0.0, 0.0, 0.021});
  const SettledScene st = settled(s);
  const GripperSpec g;
  const double z = top_height(g, 0.005);
  const LiftOutcome centred = run_lift_trial(s, st, g, top_grasp({0.0, 0.0, z}, 0.06), {});
  const LiftOutcome offset = run_lift_trial(s, st, g, top_grasp({0.11, 0.0, z}, 0.06), {});
  EXPECT_TRUE(centred.success) << (centred.failure ? name(*centred.failure) : "");
  EXPECT_LT(centred.tilt_deg, 1.0);
  EXPECT_GT(offset.tilt_deg, centred.tilt_deg + 2.0);
  EXPECT_GT(centred.score, offset.score);
}

/// A closed box mesh (12 triangles, outward CCW) of extents `size`, centred
/// at `centre` in its own frame.
TriangleMesh box_mesh(const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(centre + Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                                                  (i & 4 ? 0.5 : -0.5) * size.z()));
  }
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

TEST(MassProperties, BoxMeshMatchesTheAnalyticBox) {
  const Eigen::Vector3d size(0.06, 0.04, 0.05);
  const MassProperties mp = mesh_mass_properties(box_mesh(size, {0.01, -0.02, 0.03}), 0.2);
  EXPECT_NEAR(mp.volume, size.prod(), 1e-12);
  EXPECT_NEAR((mp.p_OoCm_O - Eigen::Vector3d(0.01, -0.02, 0.03)).norm(), 0.0, 1e-12);
  const double m = 0.2;
  EXPECT_NEAR(mp.I_Cm_O(0, 0), m * (0.04 * 0.04 + 0.05 * 0.05) / 12, 1e-12);
  EXPECT_NEAR(mp.I_Cm_O(1, 1), m * (0.06 * 0.06 + 0.05 * 0.05) / 12, 1e-12);
  EXPECT_NEAR(mp.I_Cm_O(2, 2), m * (0.06 * 0.06 + 0.04 * 0.04) / 12, 1e-12);
  EXPECT_NEAR(mp.I_Cm_O(0, 1), 0.0, 1e-12);
  TriangleMesh inside_out = box_mesh(size, Eigen::Vector3d::Zero());
  for (auto& t : inside_out.triangles) std::swap(t[1], t[2]);
  EXPECT_THROW(mesh_mass_properties(inside_out, 0.2), std::invalid_argument);
}

TEST(Lift, MeshObjectWithOffsetCentreSettlesAndIsLifted) {
  // Frame O sits 0.015 m off the mesh's centre along x_O: the reported X_WO
  // must be of O, not of the centre of mass.
  const Eigen::Vector3d size(0.06, 0.04, 0.05);
  const Eigen::Vector3d p_OoCm_O(0.015, 0.0, 0.0);
  Scene s;
  ObjectSpec o;
  o.name = "mesh box";
  o.shape.kind = ShapeKind::Mesh;
  o.shape.mesh = box_mesh(size, p_OoCm_O);
  o.mass = 0.2;
  o.friction = 0.6;
  o.X_WO = at(-0.05, 0.02, 0.025 + 0.005);
  s.objects.push_back(o);
  const SettledScene st = settle(s, SettleParams{});
  ASSERT_TRUE(st.at_rest);
  // A hull's collision surface lies one margin (1 mm) outside the mesh.
  EXPECT_NEAR(st.X_WO[0].translation().z(), 0.025, 1.5e-3);
  EXPECT_NEAR(st.X_WO[0].translation().x(), -0.05, 1e-3);
  EXPECT_NEAR(st.X_WO[0].translation().y(), 0.02, 1e-3);
  EXPECT_LT(tilt_from_upright_deg(st.X_WO[0]), 0.5);

  const GripperSpec g;
  const Eigen::Vector3d c = st.X_WO[0] * p_OoCm_O;
  const LiftOutcome out = run_lift_trial(s, st, g, top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.06), {});
  EXPECT_TRUE(out.success) << (out.failure ? name(*out.failure) : "");
  EXPECT_LT(out.slip_mm, 1.0);
}

TEST(Lift, BlowUpIsReportedAsAFailure) {
  // A speed bound below the fingers' approach speed exercises the
  // instability path: the trial must end with a failure, not throw.
  const Scene s = demo_scene();
  const SettledScene st = settled(s);
  const GripperSpec g;
  LiftProtocol p;
  p.max_body_speed = 0.01;
  const Eigen::Vector3d c = st.X_WO[0].translation();
  const LiftOutcome out = run_lift_trial(s, st, g, top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.06), p);
  EXPECT_FALSE(out.success);
  EXPECT_EQ(out.failure, LiftFailure::UnstableSimulation);
  EXPECT_EQ(out.score, 0.0);
}

TEST(Shake, GoodGraspSurvivesTheFiveTugs) {
  const Scene s = demo_scene();
  const SettledScene st = settled(s);
  const GripperSpec g;
  const Eigen::Vector3d c = st.X_WO[0].translation();
  const Grasp grasp = top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.06);
  LiftProtocol no_shake;
  no_shake.shake_enabled = false;
  const LiftOutcome with = run_lift_trial(s, st, g, grasp, {});
  const LiftOutcome without = run_lift_trial(s, st, g, grasp, no_shake);
  EXPECT_TRUE(with.success) << (with.failure ? name(*with.failure) : "");
  EXPECT_TRUE(without.success) << (without.failure ? name(*without.failure) : "");
  // Five tugs of shake_tug_time each follow the hold.
  const LiftProtocol p;
  EXPECT_NEAR(with.sim_s - without.sim_s, 5 * p.shake_tug_time, 2 * p.time_step);
  EXPECT_GE(with.min_contacts, 2);
  EXPECT_LT(with.slip_mm, 1.0);
}

TEST(Shake, MarginalGraspHoldsTheLiftButDropsInTheShake) {
  // 2 kg: lifting needs m (g + a_max) = 20.8 N of friction, the first tug
  // (1 g along +z_G, i.e. down for a top grasp) 2 m g = 39.2 N; the default
  // gripper gives 2 sides x 0.48 x 30 N = 28.8 N.
  const Scene s = single_box_scene({0.06, 0.04, 0.05}, 2.0, {0.0, 0.0, 0.026});
  const SettledScene st = settled(s);
  const GripperSpec g;
  const Grasp grasp = top_grasp({0.0, 0.0, top_height(g, 0.005)}, 0.06);
  LiftProtocol no_shake;
  no_shake.shake_enabled = false;
  const LiftOutcome held = run_lift_trial(s, st, g, grasp, no_shake);
  EXPECT_TRUE(held.success) << (held.failure ? name(*held.failure) : "");
  const LiftOutcome shaken = run_lift_trial(s, st, g, grasp, {});
  EXPECT_FALSE(shaken.success);
  EXPECT_EQ(shaken.failure, LiftFailure::DroppedDuringShake);
  EXPECT_EQ(shaken.score, 0.0);
  // A gentler shake (0.25 g: 24.5 N needed) is survived.
  LiftProtocol gentle;
  gentle.shake_force_g = 0.25;
  const LiftOutcome survived = run_lift_trial(s, st, g, grasp, gentle);
  EXPECT_TRUE(survived.success) << (survived.failure ? name(*survived.failure) : "");
}

TEST(Coulomb, GripForceAtWhichTheLiftFailsMatchesThePrediction) {
  // Coulomb with the linkage: each side is squeezed with N = (1 + 2) F / 2
  // = 1.5 F (F = finger_force), two sides carry 2 mu N = 3 mu F, and lifting
  // needs m (g + a_max), a_max = 10 / sqrt(3) h / T^2 the minimum-jerk peak
  // (h = lift_height, T = h / lift_speed). So F* = m (g + a_max) / (3 mu).
  const double m = 0.5;
  const Scene s = single_box_scene({0.06, 0.04, 0.05}, m, {0.0, 0.0, 0.026});
  const SettledScene st = settled(s);
  LiftProtocol p;
  p.shake_enabled = false;
  p.hold_time = 0.25;
  GripperSpec g;
  const double mu = g.friction * s.objects[0].friction;
  const double T = p.lift_height / p.lift_speed;
  const double a_max = 10.0 / std::sqrt(3.0) * p.lift_height / (T * T);
  const double predicted = m * (9.81 + a_max) / (3.0 * mu);
  const Grasp grasp = top_grasp({0.0, 0.0, top_height(g, 0.005)}, 0.06);
  // Held: lifted with under 1 mm of slip. Bisection between a force that
  // fails and one that holds.
  auto holds = [&](double force) {
    g.finger_force = force;
    const LiftOutcome out = run_lift_trial(s, st, g, grasp, p);
    return out.success && out.slip_mm < 1.0;
  };
  double lo = 0.5 * predicted;
  double hi = 2.0 * predicted;
  ASSERT_FALSE(holds(lo));
  ASSERT_TRUE(holds(hi));
  for (int k = 0; k < 7; ++k) {
    const double mid = 0.5 * (lo + hi);
    (holds(mid) ? hi : lo) = mid;
  }
  const double measured = 0.5 * (lo + hi);
  RecordProperty("measured_N", std::to_string(measured));
  RecordProperty("predicted_N", std::to_string(predicted));
  EXPECT_NEAR(measured / predicted, 1.0, 0.15) << "measured " << measured << " N, predicted " << predicted << " N";
}

/// A standing cylinder of radius 0.03 m, height 0.08 m, mass 0.25 kg, at
/// the origin.
Scene cylinder_scene(double friction) {
  Scene s = demo_scene();
  s.objects.erase(s.objects.begin());
  s.objects[0].friction = friction;
  s.objects[0].X_WO = at(0.0, 0.0, 0.041);
  return s;
}

TEST(Interface, GroovedPadsHoldAStandingCylinderThroughTheShakeBetterThanFlat) {
  // Flat pads touch a standing cylinder along one line each and resist the
  // x_G tugs by friction only; each grooved pad's V touches it along two
  // lines and centres it. Over three object frictions the grooved gripper
  // must hold every time and tilt the cylinder less than flat pads do
  // (a dropped cylinder counts as 90 deg). The cylinder is a 32-sided prism
  // (cylinder_sides): flat pads then hold all three (0.4 deg of tilt in all)
  // where, on Bullet's implicit cylinder, GJK's one contact point let two drop.
  double flat_tilt = 0.0;
  double grooved_tilt = 0.0;
  for (const double friction : {0.3, 0.4, 0.6}) {
    const Scene s = cylinder_scene(friction);
    const SettledScene st = settled(s);
    GripperSpec flat;
    GripperSpec grooved;
    grooved.interface = FingerInterface::Grooved;
    const Grasp grasp = top_grasp({0.0, 0.0, 0.07}, 0.08);
    const LiftOutcome f = run_lift_trial(s, st, flat, grasp, {});
    const LiftOutcome v = run_lift_trial(s, st, grooved, grasp, {});
    EXPECT_TRUE(v.success) << "friction " << friction << ": " << (v.failure ? name(*v.failure) : "");
    EXPECT_LT(v.tilt_deg, 5.0) << "friction " << friction;
    flat_tilt += f.success ? f.tilt_deg : 90.0;
    grooved_tilt += v.success ? v.tilt_deg : 90.0;
  }
  EXPECT_LT(grooved_tilt, flat_tilt);
}

TEST(Interface, PaddedPadsHoldABoxThatSlipsOutOfFlatPads) {
  // 3.5 kg needs 36.3 N of friction while lifting: flat pads give 28.8 N,
  // padded ones 1.5 x that (pad_friction_scale).
  const Scene s = single_box_scene({0.06, 0.04, 0.05}, 3.5, {0.0, 0.0, 0.026});
  const SettledScene st = settled(s);
  LiftProtocol p;
  p.shake_enabled = false;
  GripperSpec flat;
  GripperSpec padded;
  padded.interface = FingerInterface::Padded;
  const Grasp grasp = top_grasp({0.0, 0.0, top_height(flat, 0.005)}, 0.06);
  const LiftOutcome f = run_lift_trial(s, st, flat, grasp, p);
  const LiftOutcome pd = run_lift_trial(s, st, padded, grasp, p);
  EXPECT_EQ(f.failure, LiftFailure::DroppedDuringLift);
  EXPECT_TRUE(pd.success) << (pd.failure ? name(*pd.failure) : "");
}

TEST(Lift, BadInputThrows) {
  const Scene s = demo_scene();
  const SettledScene st = settled(s);
  const GripperSpec g;
  EXPECT_THROW(run_lift_trial(s, st, g, top_grasp({0, 0, 0.05}, 0.2), {}), std::invalid_argument);
  SettledScene wrong = st;
  wrong.X_WO.pop_back();
  EXPECT_THROW(run_lift_trial(s, wrong, g, top_grasp({0, 0, 0.05}, 0.06), {}), std::invalid_argument);
}

// A compound (the shattered cylinder's base disc and broken wedges) dropped
// 3 cm onto the platform comes to rest upright on its flat bottom: lowest
// surface point one margin (1 mm) above z = 0 at most, axis vertical.
TEST(Lift, ALightThinTubeInHeavyFingersStaysWithinThePenetrationLimit) {
  // A standing tube of 1 mm wall, 2.5 g, squeezed across by the default
  // gripper's 50 g fingers from six top grasps. With the fingers simulated
  // at the gripper's mass (finger_mass_ratio 0) and no refinement the
  // solver's 20 iterations cannot stop them on so light a body: they sink
  // through its wall until a contact passes max_penetration. Simulated at
  // the tube's mass (the default ratio, 1) no trial ends unstable; nor does
  // one at the gripper's mass that is refined (1/480 s, 100 iterations).
  TubeParams t;
  t.radius = 0.0165;
  t.height = 0.058;
  t.wall = 0.001;
  ObjectSpec o;
  o.name = "tube";
  o.shape = make_tube(t);
  o.mass = 0.0025;
  o.friction = 0.6;
  o.X_WO = at(0.0, 0.0, t.height / 2 + 0.0005);
  Scene s;
  s.objects.push_back(o);
  const SettledScene st = settled(s);
  const Eigen::Vector3d c = st.X_WO[0].translation();
  const GripperSpec g;
  ASSERT_GT(g.finger_mass, 10 * o.mass);
  std::vector<Grasp> grasps;
  for (const double deg : {0.0, 30.0, 60.0, 90.0}) {
    Grasp gr = top_grasp({c.x(), c.y(), top_height(g, 0.005)}, 0.1);
    gr.X_WG.linear() = Eigen::AngleAxisd(deg * kPi / 180, Eigen::Vector3d::UnitZ()) * gr.X_WG.linear();
    grasps.push_back(gr);
  }
  grasps.push_back(top_grasp({c.x() + 0.005, c.y(), top_height(g, 0.005)}, 0.1));
  grasps.push_back(top_grasp({c.x(), c.y() + 0.005, top_height(g, 0.025)}, 0.08));
  LiftProtocol refined;
  refined.finger_mass_ratio = 0.0;
  LiftProtocol heavy = refined;
  heavy.refine_attempts = 0;
  int unstable_heavy = 0, lifted = 0, refined_runs = 0;
  for (std::size_t k = 0; k < grasps.size(); ++k) {
    const LiftOutcome light = run_lift_trial(s, st, g, grasps[k], LiftProtocol{});
    EXPECT_NE(light.failure, LiftFailure::UnstableSimulation)
        << "grasp " << k << ": " << (light.instability ? light.instability->condition : std::string());
    lifted += light.success ? 1 : 0;
    const LiftOutcome once = run_lift_trial(s, st, g, grasps[k], heavy);
    unstable_heavy += once.failure == LiftFailure::UnstableSimulation ? 1 : 0;
    const LiftOutcome again = run_lift_trial(s, st, g, grasps[k], refined);
    EXPECT_NE(again.failure, LiftFailure::UnstableSimulation)
        << "grasp " << k << ": " << (again.instability ? again.instability->condition : std::string());
    EXPECT_EQ(again.refinements > 0, once.failure == LiftFailure::UnstableSimulation) << "grasp " << k;
    EXPECT_EQ(again.refined_from.has_value(), again.refinements > 0) << "grasp " << k;
    refined_runs += again.refinements > 0 ? 1 : 0;
  }
  EXPECT_GE(lifted, 4);
  EXPECT_GE(unstable_heavy, 3);
  EXPECT_EQ(refined_runs, unstable_heavy);
}

TEST(Compound, ShatteredCylinderDroppedOnThePlatformComesToRestOnItsBase) {
  ShatteredCylinderParams p;
  p.seed = 3;
  ObjectSpec o;
  o.name = "shattered";
  o.shape = make_shattered_cylinder(p);
  o.mass = 0.15;
  o.X_WO = at(0.02, -0.01, p.height / 2 + 0.03);
  Scene s;
  s.objects.push_back(o);
  const SettledScene r = settle(s, SettleParams{});
  EXPECT_TRUE(r.at_rest);
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& v : o.shape.mesh.vertices) lowest = std::min(lowest, (r.X_WO[0] * v).z());
  EXPECT_GT(lowest, -0.0005);
  EXPECT_LT(lowest, 0.0015);
  EXPECT_GT(r.X_WO[0].linear().col(2).z(), std::cos(1.0 * kPi / 180));
  EXPECT_LT((r.X_WO[0].translation().head<2>() - Eigen::Vector2d(0.02, -0.01)).norm(), 0.005);
}

}  // namespace
}  // namespace graspcell
