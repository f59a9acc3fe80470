/// Candidate generation: counts, order, chord centres and poses.
#include <gtest/gtest.h>

#include "fixtures.hpp"

namespace graspcell::plan_detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using test::box_object;

constexpr double kTol = 1e-12;

TEST(GenerateCandidates, TwoPerSegmentPerGripperInOrder) {
  SurfaceModel m;
  m.objects.push_back(box_object(0, 0, 0, 0.06, 0.04, 0.05));
  const std::vector<GripperSpec> grippers{test::default_gripper("a"), test::default_gripper("b")};
  const auto c = generate_candidates(m, grippers, PlanParams{});
  ASSERT_EQ(c.size(), 16u);  // 4 segments x 2 grippers x {top, side}
  for (int k = 0; k < 16; ++k) {
    EXPECT_EQ(c[k].id, k);
    EXPECT_EQ(c[k].object, 0);
    EXPECT_EQ(c[k].extrusion, 0);
    EXPECT_EQ(c[k].segment, k / 4);
    EXPECT_EQ(c[k].gripper, (k / 2) % 2);
    EXPECT_EQ(c[k].kind, k % 2 == 0 ? GraspKind::Top : GraspKind::Side);
    EXPECT_EQ(c[k].grasp.gripper, grippers[c[k].gripper].name);
    EXPECT_DOUBLE_EQ(c[k].grasp.opening, 0.10);
    EXPECT_FALSE(c[k].eliminated);
  }
  // Demo: box (4 segments) + 24-gon, one gripper: (4 + 24) x 2.
  EXPECT_EQ(generate_candidates(test::demo_model(), {test::default_gripper()}, PlanParams{}).size(), 56u);
}

TEST(GenerateCandidates, ZeroLengthSegmentIsDegenerate) {
  SurfaceModel m;
  m.objects.push_back(test::make_object(
      0, {Extrusion{{{0, 0}, {0.04, 0}, {0.04, 0}, {0.04, 0.04}, {0, 0.04}}, 0.0, 0.05}}));
  const auto c = generate_candidates(m, {test::default_gripper()}, PlanParams{});
  ASSERT_EQ(c.size(), 10u);
  for (const auto& x : c) EXPECT_EQ(x.eliminated.has_value(), x.segment == 1) << x.id;
  EXPECT_EQ(c[2].eliminated, Elimination::DegenerateSegment);
}

TEST(ChordMidpoint, Table) {
  // L: arms [0, 0.06] x [0, 0.02] and [0, 0.02] x [0, 0.06].
  const ModelObject ell = test::make_object(
      0, {Extrusion{{{0, 0}, {0.06, 0}, {0.06, 0.02}, {0.02, 0.02}, {0.02, 0.06}, {0, 0.06}}, 0, 0.05}});
  // U: [0, 0.06] x [0, 0.06] without the slot [0.02, 0.04] x [0.02, 0.06].
  const ModelObject u = test::make_object(
      0, {Extrusion{{{0, 0}, {0.06, 0}, {0.06, 0.06}, {0.04, 0.06}, {0.04, 0.02}, {0.02, 0.02}, {0.02, 0.06}, {0, 0.06}},
                    0, 0.05}});
  // Union: 0.10 x 0.04 below a 0.04 x 0.04, both centred at the origin.
  const ModelObject stack = test::make_object(
      0, {Extrusion{test::rectangle(0, 0, 0.10, 0.04), 0, 0.02}, Extrusion{test::rectangle(0, 0, 0.04, 0.04), 0.02, 0.05}});
  struct {
    const char* name;
    const ModelObject* object;
    Vector2d start, inward, expected;
  } cases[] = {
      {"L, up through the lower arm: exit y = 0.02", &ell, {0.03, 0}, {0, 1}, {0.03, 0.01}},
      {"L, right through the upright arm: exit x = 0.02", &ell, {0, 0.03}, {1, 0}, {0.01, 0.03}},
      {"L, left along the lower arm: exit x = 0", &ell, {0.06, 0.01}, {-1, 0}, {0.03, 0.01}},
      {"U, down the right post: exit y = 0", &u, {0.05, 0.06}, {0, -1}, {0.05, 0.03}},
      {"U, across the slot: first exit x = 0.02", &u, {0, 0.03}, {1, 0}, {0.01, 0.03}},
      {"union, from the upper's edge: exit x = -0.05", &stack, {0.02, 0}, {-1, 0}, {-0.015, 0}},
      {"ray pointing out: the start itself", &ell, {0.03, 0}, {0, -1}, {0.03, 0}},
  };
  for (const auto& c : cases)
    EXPECT_TRUE(chord_midpoint(*c.object, c.start, c.inward).isApprox(c.expected, 1e-12))
        << c.name << ": " << chord_midpoint(*c.object, c.start, c.inward).transpose();
}

TEST(CandidatePose, TopGraspIsCentredOnTheBox) {
  // Box 0.12 x 0.04 x 0.05 at (0.1, -0.05): every chord through an edge
  // midpoint passes through the centre; tips at 0.005 -> origin z 0.04.
  const ModelObject box = box_object(0, 0.1, -0.05, 0.12, 0.04, 0.05);
  const GripperSpec g = test::default_gripper();
  const Vector2d inward[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};  // CCW edges: bottom, right, top, left
  for (int s = 0; s < 4; ++s) {
    const auto X = candidate_pose(box, 0, s, GraspKind::Top, g, PlanParams{});
    ASSERT_TRUE(X);
    EXPECT_LT((X->translation().head<2>() - Vector2d(0.1, -0.05)).norm(), 1e-3) << s;
    EXPECT_NEAR(X->translation().z(), 0.04, kTol);
    EXPECT_TRUE(X->linear().col(2).isApprox(-Vector3d::UnitZ()));
    EXPECT_TRUE(X->linear().col(1).head<2>().isApprox(inward[s]));
    EXPECT_NEAR(X->linear().determinant(), 1.0, kTol);
  }
  // Taller than the fingers: the palm stays palm_clearance above the top, so
  // the tips stop at 0.12 + 0.005 - 0.07 = 0.055.
  const auto tall = candidate_pose(box_object(0, 0, 0, 0.04, 0.04, 0.12), 0, 0, GraspKind::Top, g, PlanParams{});
  EXPECT_NEAR(tall->translation().z(), 0.055 + 0.035, kTol);
  PlanParams no_gap;
  no_gap.palm_clearance = 0.0;
  const auto flush = candidate_pose(box_object(0, 0, 0, 0.04, 0.04, 0.12), 0, 0, GraspKind::Top, g, no_gap);
  EXPECT_NEAR(flush->translation().z(), 0.05 + 0.035, kTol);
}

TEST(CandidatePose, ThePalmStaysAboveThePeakNotJustTheTopLayer) {
  // The same tall box with a peak seen 8 mm above its top extrusion's 0.12:
  // the tips stop at 0.128 + 0.005 - 0.07 = 0.063; a side grasp is unchanged.
  const GripperSpec g = test::default_gripper();
  ModelObject peaked = box_object(0, 0, 0, 0.04, 0.04, 0.12);
  const auto side = candidate_pose(peaked, 0, 0, GraspKind::Side, g, PlanParams{});
  peaked.z_peak = 0.128;
  const auto top = candidate_pose(peaked, 0, 0, GraspKind::Top, g, PlanParams{});
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->translation().z(), 0.063 + 0.035, kTol);
  EXPECT_TRUE(candidate_pose(peaked, 0, 0, GraspKind::Side, g, PlanParams{})->isApprox(*side));
}

TEST(CandidatePose, SideGraspOnTheSegment) {
  const GripperSpec g = test::default_gripper();
  // Segment 0 of a box at the origin runs along +x with inward normal +y:
  // z_G = +x_W (CCW tangent), y_G = +y_W, x_G = y_G x z_G = -z_W.
  const auto X = candidate_pose(box_object(0, 0, 0, 0.06, 0.04, 0.05), 0, 0, GraspKind::Side, g, PlanParams{});
  ASSERT_TRUE(X);
  EXPECT_TRUE(X->linear().col(0).isApprox(-Vector3d::UnitZ()));
  EXPECT_TRUE(X->linear().col(1).isApprox(Vector3d::UnitY()));
  EXPECT_TRUE(X->linear().col(2).isApprox(Vector3d::UnitX()));
  EXPECT_TRUE(X->translation().isApprox(Vector3d(0, 0, 0.025)));  // mid-height of [0, 0.05]
  // Low box: mid-height 0.01 is raised to finger_width/2 + tip_clearance = 0.015.
  const auto low = candidate_pose(box_object(0, 0, 0, 0.06, 0.04, 0.02), 0, 0, GraspKind::Side, g, PlanParams{});
  EXPECT_NEAR(low->translation().z(), 0.015, kTol);
}

}  // namespace
}  // namespace graspcell::plan_detail
