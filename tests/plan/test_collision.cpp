/// Criterion 1 (collision): exact box-vs-extrusion, box-vs-box and
/// box-vs-obstacle tests, and the gripper against model, obstacles, platform.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"

namespace graspcell::plan_detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using test::rectangle;

OrientedBox box_at(const Vector3d& centre, const Vector3d& half,
                   const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  OrientedBox b;
  b.X_WB.linear() = R;
  b.X_WB.translation() = centre;
  b.half_extents = half;
  return b;
}

Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }

struct BoxPrismCase {
  const char* name;
  OrientedBox box;
  bool expected;
};

TEST(BoxExtrusionOverlap, SquarePrismTable) {
  // Extrusion: square |x|, |y| <= 0.02, z in [0, 0.05].
  const Extrusion square{rectangle(0, 0, 0.04, 0.04), 0.0, 0.05};
  const double h = 0.01;
  // r2 = h sqrt(2) = 0.014142: centre-to-vertex of a cube face turned 45 degrees.
  const BoxPrismCase cases[] = {
      {"box inside the prism", box_at({0, 0, 0.025}, {h, h, h}), true},
      {"prism inside the box", box_at({0, 0, 0.025}, {0.1, 0.1, 0.1}), true},
      // x-range [0.025, 0.045] vs |x| <= 0.02: 5 mm apart.
      {"box beside, 5 mm gap", box_at({0.035, 0, 0.025}, {h, h, h}), false},
      // x-range [0.015, 0.035]: 5 mm overlap, no box corner inside the square.
      {"box across an edge", box_at({0.025, 0, 0.025}, {h, h, h}), true},
      // z-range [0.06, 0.08] vs [0, 0.05].
      {"box above", box_at({0, 0, 0.07}, {h, h, h}), false},
      // z-range [0.05, 0.07]: touching the top face only.
      {"box resting on the top", box_at({0, 0, 0.06}, {h, h, h}), false},
      // Diamond at (0.03, 0.03): its edge facing the corner (0.02, 0.02) is
      // the line x + y = 0.06 - r2 = 0.04586 > 0.04: apart, although its
      // axis-aligned bound [0.01586, 0.04414]^2 overlaps the corner.
      {"diamond off the corner", box_at({0.03, 0.03, 0.025}, {h, h, h}, rot_z(M_PI / 4)), false},
      // Diamond at (0.025, 0.025): x + y = 0.05 - r2 = 0.03586 < 0.04.
      {"diamond into the corner", box_at({0.025, 0.025, 0.025}, {h, h, h}, rot_z(M_PI / 4)), true},
      // Cube turned 45 degrees about y, centre z 0.06: bottom vertex at
      // z = 0.06 - r2 = 0.04586; over z in [0.04586, 0.05] its section spans
      // x = 0.03 -+ (0.05 - 0.04586) = [0.02586, 0.03414], clear of x <= 0.02
      // although the whole box's x-range [0.01586, 0.04414] is not.
      {"tilted cube, section clear", box_at({0.03, 0, 0.06}, {h, h, h}, rot_y(M_PI / 4)), false},
      // Same at x = 0.02: section x in [0.01586, 0.02414] crosses x = 0.02.
      {"tilted cube, section overlaps", box_at({0.02, 0, 0.06}, {h, h, h}, rot_y(M_PI / 4)), true},
  };
  for (const auto& c : cases) EXPECT_EQ(box_extrusion_overlap(c.box, square), c.expected) << c.name;
}

TEST(BoxExtrusionOverlap, NonConvexLShape) {
  // L: arms |x| in [0, 0.06] x [0, 0.02] and [0, 0.02] x [0, 0.06]; the notch
  // is x > 0.02 and y > 0.02.
  const Extrusion ell{{{0, 0}, {0.06, 0}, {0.06, 0.02}, {0.02, 0.02}, {0.02, 0.06}, {0, 0.06}}, 0.0, 0.05};
  const BoxPrismCase cases[] = {
      // [0.03, 0.05]^2 lies wholly in the notch.
      {"box in the notch", box_at({0.04, 0.04, 0.02}, {0.01, 0.01, 0.01}), false},
      // Corner (0.015, 0.015) lies inside the L.
      {"box over the inner corner", box_at({0.03, 0.03, 0.02}, {0.015, 0.015, 0.01}), true},
      // A bar x in [-0.02, 0.04], y in [0.038, 0.042] crosses the upright arm
      // (x in [0, 0.02]) with both ends outside the L: edges cross only.
      {"bar across an arm", box_at({0.01, 0.04, 0.02}, {0.03, 0.002, 0.01}), true},
      // The same bar at y in [0.068, 0.072], beyond the arm's top y = 0.06.
      {"bar above the arm", box_at({0.01, 0.07, 0.02}, {0.03, 0.002, 0.01}), false},
  };
  for (const auto& c : cases) EXPECT_EQ(box_extrusion_overlap(c.box, ell), c.expected) << c.name;
}

TEST(BoxBoxOverlap, Table) {
  const Vector3d h(0.01, 0.01, 0.01);
  const OrientedBox a = box_at({0, 0, 0}, h);
  // A's corner edge at x + y = 0.02. A diamond (B turned 45 deg about z) at
  // (c, c) has its facing edge at x + y = 2c - 0.014142.
  EXPECT_TRUE(box_box_overlap(a, box_at({0.015, 0, 0}, h)));      // 5 mm overlap along x
  EXPECT_FALSE(box_box_overlap(a, box_at({0.025, 0, 0}, h)));     // 5 mm gap along x
  EXPECT_FALSE(box_box_overlap(a, box_at({0, 0, 0.02}, h)));      // face contact only
  EXPECT_FALSE(box_box_overlap(a, box_at({0.02, 0.02, 0}, h, rot_z(M_PI / 4))));   // 0.02586 > 0.02
  EXPECT_TRUE(box_box_overlap(a, box_at({0.015, 0.015, 0}, h, rot_z(M_PI / 4))));  // 0.01586 < 0.02
}

TEST(BoxBelowPlatform, Table) {
  EXPECT_FALSE(box_below_platform(box_at({0, 0, 0.01}, {0.01, 0.01, 0.01})));  // bottom at z = 0
  EXPECT_TRUE(box_below_platform(box_at({0, 0, 0.009}, {0.01, 0.01, 0.01})));  // bottom at -1 mm
  // Turned 45 deg about y at z 0.0141: lowest corner at 0.0141 - 0.014142 < 0.
  EXPECT_TRUE(box_below_platform(box_at({0, 0, 0.0141}, {0.01, 0.01, 0.01}, rot_y(M_PI / 4))));
}

/// The default gripper over a 0.04 x 0.04 x 0.05 box at the origin, top grasp
/// closing along +x_W: z_G = -z_W, y_G = +x_W, x_G = +y_W; origin z 0.04 so
/// the tips are at 0.005. In world: single finger x in [-0.058, -0.05],
/// pair x in [0.05, 0.058], fingers |y| <= 0.035 (pair: [0.015, 0.035]),
/// z in [0.005, 0.075]; palm |x| <= 0.07, |y| <= 0.06, z in [0.075, 0.105].
class GripperCollision : public ::testing::Test {
 protected:
  GripperSpec gripper = test::default_gripper();
  SurfaceModel model;
  std::vector<ObstacleSpec> obstacles;
  Eigen::Isometry3d X_WG = test::top_pose({0, 0, 0.04}, {1, 0});
  void SetUp() override { model.objects.push_back(test::box_object(0, 0, 0, 0.04, 0.04, 0.05)); }
  bool hit() const { return collision(model, obstacles, gripper, X_WG, gripper.opening_max); }
};

TEST_F(GripperCollision, ClearCase) { EXPECT_FALSE(hit()); }

TEST_F(GripperCollision, FingersOverlapTheGraspedObject) {
  // 0.12 wide along the closing axis: |x| <= 0.06 reaches the fingers at |x| >= 0.05.
  model.objects[0] = test::box_object(0, 0, 0, 0.12, 0.04, 0.05);
  EXPECT_TRUE(hit());
}

TEST_F(GripperCollision, PalmHitsTallerNeighbour) {
  // Neighbour 0.02 x 0.02 at (0, 0.065): y in [0.055, 0.075], past the
  // fingers (|y| <= 0.035) but under the palm (|y| <= 0.06).
  model.objects.push_back(test::box_object(1, 0, 0.065, 0.02, 0.02, 0.06));  // top 0.06 < palm 0.075
  EXPECT_FALSE(hit());
  model.objects[1] = test::box_object(1, 0, 0.065, 0.02, 0.02, 0.10);  // top 0.10 > 0.075
  EXPECT_TRUE(hit());
}

TEST_F(GripperCollision, FingerBelowPlatform) {
  X_WG.translation().z() = 0.03;  // tips at 0.03 - 0.035 = -0.005
  EXPECT_TRUE(hit());
  X_WG.translation().z() = 0.035;  // tips at 0: touching, not below
  EXPECT_FALSE(hit());
}

TEST_F(GripperCollision, BoxObstacle) {
  ObstacleSpec ob;
  ob.shape.kind = ShapeKind::Box;
  ob.shape.size = Vector3d(0.02, 0.02, 0.02);
  ob.X_WO.translation() = Vector3d(0, 0.2, 0.09);  // far from the palm
  obstacles.push_back(ob);
  EXPECT_FALSE(hit());
  obstacles[0].X_WO.translation() = Vector3d(0, 0, 0.09);  // z in [0.08, 0.10] inside the palm
  EXPECT_TRUE(hit());
}

TEST_F(GripperCollision, CylinderObstacleNearPairFinger) {
  // Upright cylinder at (0.064, 0), z in [0, 0.06] (below the palm). Nearest
  // pair-finger section [0.05, 0.058] x [0.015, 0.035]: corner (0.058, 0.015)
  // at sqrt(0.006^2 + 0.015^2) = 0.016155 from the axis.
  ObstacleSpec ob;
  ob.shape.kind = ShapeKind::Cylinder;
  ob.shape.height = 0.06;
  ob.shape.radius = 0.016;
  ob.X_WO.translation() = Vector3d(0.064, 0, 0.03);
  obstacles.push_back(ob);
  EXPECT_FALSE(hit());
  obstacles[0].shape.radius = 0.0163;
  EXPECT_TRUE(hit());
}

// ------------------------------------------------------------- swept boxes

/// A cube of half 0.01 swept across the square prism of SquarePrismTable
/// (|x|, |y| <= 0.02, z in [0, 0.05]), and the same prism as a box obstacle.
struct SweptCase {
  const char* name;
  Vector3d start;  ///< the cube's centre before the sweep
  Vector3d sweep;
  bool expected;
};

const SweptCase kSweptCases[] = {
    // Along x at y = 0: ends x in [-0.06, -0.04] and [0.04, 0.06], both clear of
    // |x| <= 0.02; the middle of the sweep passes through the prism.
    {"through, both ends clear", {-0.05, 0, 0.025}, {0.1, 0, 0}, true},
    // y in [0.025, 0.045]: 5 mm beside the prism's face y = 0.02 all along.
    {"beside, 5 mm gap", {-0.05, 0.035, 0.025}, {0.1, 0, 0}, false},
    // y in [0.02, 0.04]: sliding along the face y = 0.02 touches only.
    {"sliding along a face", {-0.05, 0.03, 0.025}, {0.1, 0, 0}, false},
    // z in [0.06, 0.08]: over the top (z = 0.05) all along.
    {"over the top", {-0.05, 0, 0.07}, {0.1, 0, 0}, false},
    // Diagonal (0.1, 0.1, 0) along the line y = x + 0.055: the cube covers
    // perpendicular distance <= 0.01 sqrt(2) = 0.014142 from it; the prism's
    // corner (-0.02, 0.02) is (0.055 - 0.04) / sqrt(2) = 0.010607 away. Ends
    // (-0.05, 0.005) and (0.05, 0.105): x in [-0.06, -0.04], y in [0.095, 0.115].
    {"diagonal across the corner", {-0.05, 0.005, 0.025}, {0.1, 0.1, 0}, true},
    // The line y = x + 0.065: the corner (0.065 - 0.04) / sqrt(2) = 0.017678 away.
    {"diagonal past the corner", {-0.05, 0.015, 0.025}, {0.1, 0.1, 0}, false},
    // Down and across by (0.1, 0, -0.1): the centre runs along z = 0.055 - x
    // and at x = 0 the cube spans |x| <= 0.01, z in [0.045, 0.065], 5 mm into
    // the top. Ends at x in [-0.06, -0.04] and [0.04, 0.06]: clear.
    {"descending through the top", {-0.05, 0, 0.105}, {0.1, 0, -0.1}, true},
};

TEST(SweptBoxExtrusionOverlap, Table) {
  const Extrusion square{rectangle(0, 0, 0.04, 0.04), 0.0, 0.05};
  const Vector3d h(0.01, 0.01, 0.01);
  for (const auto& c : kSweptCases) {
    EXPECT_EQ(swept_box_extrusion_overlap(box_at(c.start, h), c.sweep, square), c.expected) << c.name;
    // Neither end alone overlaps.
    EXPECT_FALSE(box_extrusion_overlap(box_at(c.start, h), square)) << c.name;
    EXPECT_FALSE(box_extrusion_overlap(box_at(c.start + c.sweep, h), square)) << c.name;
  }
}

TEST(SweptBoxBoxOverlap, AgreesWithThePrismTable) {
  const OrientedBox prism = box_at({0, 0, 0.025}, {0.02, 0.02, 0.025});
  const Vector3d h(0.01, 0.01, 0.01);
  for (const auto& c : kSweptCases)
    EXPECT_EQ(swept_box_box_overlap(box_at(c.start, h), c.sweep, prism), c.expected) << c.name;
  // A zero sweep is the box test: 5 mm overlap along x.
  EXPECT_TRUE(swept_box_box_overlap(box_at({0.025, 0, 0.025}, h), Vector3d::Zero(), prism));
  // The prism turned 45 deg about z: its corner on +y is at (0, 0.028284); a
  // cube sliding along x at y = 0.04 (y >= 0.03) passes 1.7 mm beside it, at
  // y = 0.035 (y >= 0.025) crosses it.
  const OrientedBox diamond = box_at({0, 0, 0.025}, {0.02, 0.02, 0.025}, rot_z(M_PI / 4));
  EXPECT_FALSE(swept_box_box_overlap(box_at({-0.08, 0.04, 0.025}, h), {0.16, 0, 0}, diamond));
  EXPECT_TRUE(swept_box_box_overlap(box_at({-0.08, 0.035, 0.025}, h), {0.16, 0, 0}, diamond));
}

TEST(SweptBoxObstacleOverlap, UprightCylinderBesideThePath) {
  // Cylinder r 0.02 on the z axis, z in [0, 0.05]. The cube slides along x:
  // at y = 0.035 its face y = 0.025 stays 5 mm off the axis' circle; at
  // y = 0.025 (face y = 0.015) it cuts the circle; both ends (x = -+0.05) clear.
  ObstacleSpec ob;
  ob.shape.kind = ShapeKind::Cylinder;
  ob.shape.height = 0.05;
  ob.shape.radius = 0.02;
  ob.X_WO.translation() = Vector3d(0, 0, 0.025);
  const Vector3d h(0.01, 0.01, 0.01);
  EXPECT_FALSE(swept_box_obstacle_overlap(box_at({-0.05, 0.035, 0.025}, h), {0.1, 0, 0}, ob));
  EXPECT_TRUE(swept_box_obstacle_overlap(box_at({-0.05, 0.025, 0.025}, h), {0.1, 0, 0}, ob));
  EXPECT_FALSE(box_obstacle_overlap(box_at({-0.05, 0.025, 0.025}, h), ob));
  EXPECT_FALSE(box_obstacle_overlap(box_at({0.05, 0.025, 0.025}, h), ob));
}

/// The GripperCollision grasp (clear at the grasp) along the shipped
/// protocol's path: pre-grasp 0.05 above (z_G = -z_W), so the approach sweeps
/// the palm over z in [0.075, 0.155] and the fingers over [0.005, 0.125]; the
/// lift (0.10) sweeps the palm up to z 0.205.
class ApproachCollision : public GripperCollision {
 protected:
  ApproachPath path = approach_path(LiftProtocol{});
  /// A floating slab x in [x0, x1], |y| <= 0.01, z in [z0, z1] (a neighbour's overhang).
  void add_slab(double x0, double x1, double z0, double z1) {
    const int id = static_cast<int>(model.objects.size());
    model.objects.push_back(test::make_object(id, {Extrusion{rectangle((x0 + x1) / 2, 0, x1 - x0, 0.02), z0, z1}}));
  }
  bool approach_hit() const {
    return approach_collision(model, model_bounds(model), obstacles, gripper, X_WG, gripper.opening_max, path);
  }
  bool lift_hit(double closed) const {
    return lift_collision(model, model_bounds(model), model.objects[0], obstacles, gripper, X_WG, gripper.opening_max,
                          closed, path);
  }
  bool hit_at_pregrasp() const {
    return collision(model, obstacles, gripper, pregrasp_pose(X_WG, path.pregrasp_offset), gripper.opening_max);
  }
  CollisionPhase phase() const {
    return approach_phase(model, model_bounds(model), obstacles, gripper, X_WG, gripper.opening_max, path);
  }
};

TEST_F(ApproachCollision, PathOfTheProtocol) {
  LiftProtocol p;
  p.pregrasp_offset = 0.07;
  p.lift_height = 0.2;
  const ApproachPath a = approach_path(p);
  EXPECT_EQ(a.pregrasp_offset, 0.07);
  EXPECT_EQ(a.lift_height, 0.2);
  // Backed off along -z_G, i.e. up for a top grasp.
  EXPECT_NEAR((pregrasp_pose(X_WG, a.pregrasp_offset).translation() - Vector3d(0, 0, 0.11)).norm(), 0.0, 1e-12);
}

TEST_F(ApproachCollision, ClearAllTheWay) {
  EXPECT_FALSE(approach_hit());
  EXPECT_FALSE(lift_hit(0.04));
  EXPECT_EQ(phase(), CollisionPhase::None);
}

TEST_F(ApproachCollision, PalmInsideANeighbourAtThePregrasp) {
  // Overhang x in [0.057, 0.10], z in [0.11, 0.20]: the palm at the grasp
  // (top 0.105) passes under it, at the pre-grasp (x <= 0.07, z in [0.125,
  // 0.155]) it is 13 mm inside.
  add_slab(0.057, 0.10, 0.11, 0.20);
  EXPECT_FALSE(hit());
  EXPECT_TRUE(hit_at_pregrasp());
  EXPECT_TRUE(approach_hit());
  EXPECT_EQ(phase(), CollisionPhase::Approach);
}

TEST_F(ApproachCollision, SweptPalmHitsWhatBothEndsMiss) {
  // Slab x in [0.02, 0.045], z in [0.108, 0.122]: above the palm at the
  // grasp (top 0.105), below it at the pre-grasp (bottom 0.125), and clear of
  // the pre-grasp fingers (x >= 0.05); the palm sweeps through it.
  add_slab(0.02, 0.045, 0.108, 0.122);
  EXPECT_FALSE(hit());
  EXPECT_FALSE(hit_at_pregrasp());
  EXPECT_TRUE(approach_hit());
}

TEST_F(ApproachCollision, TouchingIsNotColliding) {
  // Above the palm at the grasp (top 0.105), the neighbour's face x = 0.07 is
  // the palm's: the approach and the lift slide along it.
  add_slab(0.07, 0.10, 0.11, 0.20);
  EXPECT_FALSE(approach_hit());
  EXPECT_FALSE(lift_hit(0.04));
  model.objects.pop_back();
  add_slab(0.069, 0.10, 0.11, 0.20);  // 1 mm in
  EXPECT_FALSE(hit());
  EXPECT_TRUE(approach_hit());
  EXPECT_TRUE(lift_hit(0.04));
}

TEST_F(ApproachCollision, LiftThroughAnOverhang) {
  // Overhang over the grasp, |x| <= 0.03, z in [0.17, 0.19]: above the
  // approach (palm up to 0.155), in the lift (palm up to 0.205).
  add_slab(-0.03, 0.03, 0.17, 0.19);
  EXPECT_FALSE(approach_hit());
  EXPECT_TRUE(lift_hit(0.04));
  // A lower lift (palm up to 0.075 + 0.03 + 0.06 = 0.165) stays under it.
  path.lift_height = 0.06;
  EXPECT_FALSE(lift_hit(0.04));
}

TEST_F(ApproachCollision, LiftSkipsWhatRisesWithTheGripper) {
  // Fingers closed to 0.03 lie 5 mm inside the grasped box (0.04 wide):
  // that object rises with the gripper.
  EXPECT_FALSE(lift_hit(0.03));
  // The box modelled as two halves, x in [-0.02, 0] (grasped) and [0, 0.02]:
  // the pad rays on the grasped half give gaps 0.03 and 0.05, closed opening
  // 0.02, and the closed pair finger (x in [0.01, 0.018]) lies in the other
  // half -- which is between the open pads, so the fingers close on it too.
  model.objects[0] = test::box_object(0, -0.01, 0, 0.02, 0.04, 0.05);
  model.objects.push_back(test::box_object(1, 0.01, 0, 0.02, 0.04, 0.05));
  const auto faces = probe_pads(model.objects[0], gripper, X_WG, gripper.opening_max, PlanParams{});
  EXPECT_NEAR(closed_opening(faces, gripper, gripper.opening_max), 0.02, 1e-9);
  EXPECT_FALSE(lift_hit(0.02));
  // A neighbour outside the pads is not skipped: an overhang at x in [0.06,
  // 0.08] (beyond the pads' reach, x <= 0.05), z in [0.16, 0.20]: over the
  // approach (palm up to 0.155), in the lift.
  add_slab(0.06, 0.08, 0.16, 0.20);
  EXPECT_FALSE(hit());
  EXPECT_TRUE(lift_hit(0.02));
}

TEST_F(ApproachCollision, ClosedOpeningFromThePadRays) {
  // Open at 0.1 around the 0.04-wide box: 0.03 gap on each side.
  const PlanParams params;
  const auto faces = probe_pads(model.objects[0], gripper, X_WG, gripper.opening_max, params);
  EXPECT_NEAR(closed_opening(faces, gripper, gripper.opening_max), 0.04, 1e-9);
  // Off to the side by 0.01: gaps 0.02 and 0.04, the same closed opening.
  Eigen::Isometry3d X = X_WG;
  X.translation().x() += 0.01;
  EXPECT_NEAR(closed_opening(probe_pads(model.objects[0], gripper, X, gripper.opening_max, params), gripper,
                             gripper.opening_max),
              0.04, 1e-9);
  // Nothing between the pads: closed to opening_min.
  X.translation().y() = 0.5;
  EXPECT_EQ(closed_opening(probe_pads(model.objects[0], gripper, X, gripper.opening_max, params), gripper,
                           gripper.opening_max),
            gripper.opening_min);
}

/// An unseen space of 2 mm cells over x, y in [-0.1, 0.1] with the columns
/// whose centres lie in [x0, x1] x [y0, y1] unseen from `floor` to `top`.
UnseenSpace unseen_block(double x0, double x1, double y0, double y1, float floor, float top) {
  UnseenSpace u;
  u.cell_size = 0.002;
  u.origin = {-0.1, -0.1};
  u.cols = u.rows = 100;
  u.floor.assign(10000, 0.0f);
  u.top.assign(10000, 0.0f);
  u.block_cols = (u.cols + UnseenSpace::kBlock - 1) / UnseenSpace::kBlock;
  u.block_top.assign(static_cast<size_t>(u.block_cols) * u.block_cols, 0.0f);
  for (int row = 0; row < u.rows; ++row)
    for (int col = 0; col < u.cols; ++col) {
      const double x = -0.1 + (col + 0.5) * 0.002, y = -0.1 + (row + 0.5) * 0.002;
      if (x < x0 || x > x1 || y < y0 || y > y1) continue;
      const size_t i = static_cast<size_t>(row) * u.cols + col;
      u.floor[i] = floor;
      u.top[i] = top;
      float& b = u.block_top[static_cast<size_t>(row / UnseenSpace::kBlock) * u.block_cols + col / UnseenSpace::kBlock];
      b = std::max(b, top);
    }
  return u;
}

TEST(SweptGripperUnseen, AColumnCountsWhereItRunsThroughTheSweptBox) {
  // A box over z [0.04, 0.06] around (0, 0): the column at the origin's cell.
  const std::vector<GripperBox> boxes = {{GripperPart::Palm, box_at({0, 0, 0.05}, {0.01, 0.01, 0.01})}};
  const Vector3d still = Vector3d::Zero();
  EXPECT_TRUE(swept_gripper_unseen(unseen_block(-0.0015, 0.0015, -0.0015, 0.0015, 0.0f, 0.045f), boxes, still));
  EXPECT_FALSE(swept_gripper_unseen(unseen_block(-0.0015, 0.0015, -0.0015, 0.0015, 0.0f, 0.039f), boxes, still));
  EXPECT_FALSE(swept_gripper_unseen(unseen_block(-0.0015, 0.0015, -0.0015, 0.0015, 0.07f, 0.1f), boxes, still));
  // Beside the box, then in its sweep along +x (to x 0.06).
  const UnseenSpace beside = unseen_block(0.0285, 0.0315, -0.0015, 0.0015, 0.0f, 0.05f);
  EXPECT_FALSE(swept_gripper_unseen(beside, boxes, still));
  EXPECT_TRUE(swept_gripper_unseen(beside, boxes, {0.05, 0, 0}));
  EXPECT_FALSE(swept_gripper_unseen(beside, boxes, {0.0, 0.05, 0}));
  // A sweep that descends onto the column from above reaches it only at its low end.
  const std::vector<GripperBox> high = {{GripperPart::Palm, box_at({0.03, 0, 0.10}, {0.01, 0.01, 0.01})}};
  EXPECT_FALSE(swept_gripper_unseen(beside, high, {0, 0, -0.035}));  // bottom stops at 0.055
  EXPECT_TRUE(swept_gripper_unseen(beside, high, {0, 0, -0.045}));   // bottom reaches 0.045
  EXPECT_FALSE(swept_gripper_unseen(UnseenSpace{}, boxes, still));
}

TEST_F(ApproachCollision, UnseenSpaceInTheFingersPathIsOccupied) {
  // Unseen columns 10 mm high beside the box where the fingers come down
  // (x = +-[0.05, 0.058]), and the same columns 4 mm high, under the tips (0.005).
  EXPECT_EQ(phase(), CollisionPhase::None);
  for (double sign : {-1.0, 1.0}) {
    model.unseen = unseen_block(sign > 0 ? 0.051 : -0.057, sign > 0 ? 0.057 : -0.051, -0.04, 0.04, 0.0f, 0.01f);
    EXPECT_EQ(phase(), CollisionPhase::UnseenApproach) << sign;
    EXPECT_EQ(collision_elimination(phase()), Elimination::UnseenApproach);
    model.unseen = unseen_block(sign > 0 ? 0.051 : -0.057, sign > 0 ? 0.057 : -0.051, -0.04, 0.04, 0.0f, 0.004f);
    EXPECT_EQ(phase(), CollisionPhase::None) << sign;
  }
  // Unseen space between the fingers but below the palm (0.075): clear; up to 0.08: the palm's.
  model.unseen = unseen_block(0.025, 0.035, -0.005, 0.005, 0.0f, 0.07f);
  EXPECT_EQ(phase(), CollisionPhase::None);
  model.unseen = unseen_block(0.025, 0.035, -0.005, 0.005, 0.0f, 0.08f);
  EXPECT_EQ(phase(), CollisionPhase::UnseenApproach);
}

TEST(ConvexHull, DropsInnerAndCollinearPoints) {
  const Polygon2 hull = convex_hull({{0, 0}, {1, 0}, {0.5, 0}, {1, 1}, {0, 1}, {0.5, 0.5}});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_DOUBLE_EQ(signed_area(hull), 1.0);
}

}  // namespace
}  // namespace graspcell::plan_detail
