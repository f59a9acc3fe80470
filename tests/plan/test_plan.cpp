/// plan(): eliminations, ranking, ties and determinism over whole models.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <utility>

#include "fixtures.hpp"

namespace graspcell {
namespace {

using test::box_object;

SurfaceModel single(const ModelObject& o) {
  SurfaceModel m;
  m.objects.push_back(o);
  return m;
}

/// The best must be the first non-eliminated candidate of highest score.
void expect_best_is_argmax(const PlanResult& r) {
  std::optional<int> best;
  for (const auto& c : r.candidates)
    if (!c.eliminated && (!best || c.score > r.candidates[*best].score)) best = c.id;
  EXPECT_EQ(r.best, best);
}

TEST(Plan, BoxWiderThanOpeningAlongOneAxisOnly) {
  // 0.12 x 0.04: closing across x (segments 1, 3) puts the fingers (|x| in
  // [0.05, 0.058]) inside the box (|x| <= 0.06); across y it fits. Side
  // grasps: origin z 0.025, palm 0.12 along the vertical x_G reaches z = -0.035.
  const auto r = plan(single(box_object(0, 0, 0, 0.12, 0.04, 0.05)), {test::default_gripper()}, {}, CriteriaWeights{});
  ASSERT_EQ(r.candidates.size(), 8u);
  for (const auto& c : r.candidates) {
    if (c.kind == GraspKind::Side || c.segment % 2 == 1) {
      EXPECT_EQ(c.eliminated, Elimination::Collision) << c.id;
    } else {
      EXPECT_FALSE(c.eliminated) << c.id;
      EXPECT_NEAR(c.values.clearance, 0.03, 1e-12);
      EXPECT_EQ(c.values.surface_contact, 1);
    }
  }
  ASSERT_TRUE(r.best);
  const Candidate& best = r.candidates[*r.best];
  EXPECT_EQ(best.kind, GraspKind::Top);
  EXPECT_NEAR(std::abs(best.grasp.X_WG.linear().col(1).y()), 1.0, 1e-12);  // closes across y
  expect_best_is_argmax(r);
}

TEST(Plan, NarrowClearanceEliminates) {
  // 0.096 x 0.04: across x the gaps are (0.10 - 0.096) / 2 = 0.002 < clearance_min 0.003.
  const auto r = plan(single(box_object(0, 0, 0, 0.096, 0.04, 0.05)), {test::default_gripper()}, {}, CriteriaWeights{});
  for (const auto& c : r.candidates)
    if (c.kind == GraspKind::Top) {
      EXPECT_EQ(c.eliminated, c.segment % 2 ? std::optional<Elimination>(Elimination::Clearance) : std::nullopt);
    }
}

TEST(Plan, NoContactBetweenThePairFingers) {
  // 0.02 x 0.02 post: the pair fingers (|x_G| >= 0.015) straddle it.
  const auto r = plan(single(box_object(0, 0, 0, 0.02, 0.02, 0.05)), {test::default_gripper()}, {}, CriteriaWeights{});
  for (const auto& c : r.candidates)
    if (c.kind == GraspKind::Top) {
      EXPECT_EQ(c.eliminated, Elimination::NoContact);
    }
  EXPECT_FALSE(r.best);
}

TEST(Plan, TallerObjectWinsOnHeight) {
  // Identical 0.04 x 0.04 boxes 0.3 apart, heights 0.04 (object 0) and 0.10
  // (object 1). Top grasp heights: 0.005 + 0.035 = 0.04 and
  // (0.10 + palm_clearance 0.005 - 0.07) + 0.035 = 0.07. Only the height weighs.
  SurfaceModel m;
  m.objects.push_back(box_object(0, -0.15, 0, 0.04, 0.04, 0.04));
  m.objects.push_back(box_object(1, 0.15, 0, 0.04, 0.04, 0.10));
  CriteriaWeights w;
  w.weights = CriterionWeights{0, 0, 1, 0, 0, 0};
  const auto r = plan(m, {test::default_gripper()}, {}, w);
  ASSERT_TRUE(r.best);
  const Candidate& best = r.candidates[*r.best];
  EXPECT_EQ(best.object, 1);
  EXPECT_NEAR(best.values.height, 0.07, 1e-12);
  EXPECT_NEAR(best.score, 0.07 / 0.3, 1e-12);
  // Ties on equal heights go to the lowest id: the first top grasp of object 1.
  EXPECT_EQ(best.segment, 0);
  expect_best_is_argmax(r);
}

TEST(Plan, ObstacleAboveAnObjectEliminatesItsGrasps) {
  SurfaceModel m = test::demo_model();
  ObstacleSpec shelf;
  shelf.shape.kind = ShapeKind::Box;
  // A 0.2 x 0.2 slab, z in [0.055, 0.065]: 5 mm over the box, across its
  // fingers' height (tips at 0.005, palm from 0.075), clear of the cylinder (x >= 0.07).
  shelf.shape.size = Eigen::Vector3d(0.2, 0.2, 0.01);
  shelf.X_WO.translation() = Eigen::Vector3d(-0.1, 0.05, 0.06);
  const auto r = plan(m, {test::default_gripper()}, {shelf}, CriteriaWeights{});
  for (const auto& c : r.candidates)
    if (c.object == 0) {
      EXPECT_EQ(c.eliminated, Elimination::Collision) << c.id;
    }
  ASSERT_TRUE(r.best);
  EXPECT_EQ(r.candidates[*r.best].object, 1);
}

TEST(Plan, ShelfOverTheBoxEliminatesAlongThePath) {
  // Box 0.04 x 0.04 x 0.05: its top grasps are clear at the grasp (tips at
  // 0.005, palm z in [0.075, 0.105]); side grasps put the palm below the
  // platform. A 0.3 x 0.3 shelf 1 cm thick over it: at z [0.12, 0.13] the
  // pre-grasp palm (0.05 higher: [0.125, 0.155]) is in it; at [0.17, 0.18]
  // only the lift (0.10: palm up to 0.205) reaches it.
  const SurfaceModel m = single(box_object(0, 0, 0, 0.04, 0.04, 0.05));
  ObstacleSpec shelf;
  shelf.shape.kind = ShapeKind::Box;
  shelf.shape.size = Eigen::Vector3d(0.3, 0.3, 0.01);
  PlanParams p;
  p.exhaustive = true;
  const ApproachPath path = approach_path(LiftProtocol{});
  for (const auto& [z, top_reason] : {std::pair{0.125, Elimination::ApproachCollision},
                                      std::pair{0.175, Elimination::LiftCollision}}) {
    shelf.X_WO.translation() = Eigen::Vector3d(0, 0, z);
    const auto r = plan(m, {test::default_gripper()}, {shelf}, CriteriaWeights{}, p, path);
    for (const auto& c : r.candidates) {
      EXPECT_EQ(c.eliminated, c.kind == GraspKind::Top ? top_reason : Elimination::Collision) << c.id;
      EXPECT_TRUE(c.values.collision) << c.id;
    }
    EXPECT_FALSE(r.best);
    EXPECT_FALSE(plan(m, {test::default_gripper()}, {shelf}, CriteriaWeights{}, PlanParams{}, path).best);
    // Checked at the grasp pose only (a path of length 0), the top grasps pass.
    const auto at_grasp = plan(m, {test::default_gripper()}, {shelf}, CriteriaWeights{}, p, ApproachPath{});
    ASSERT_TRUE(at_grasp.best) << z;
    EXPECT_EQ(at_grasp.candidates[*at_grasp.best].kind, GraspKind::Top);
  }
  EXPECT_THROW(plan(m, {test::default_gripper()}, {}, CriteriaWeights{}, p, ApproachPath{-0.01, 0.1}),
               std::invalid_argument);
}

TEST(Plan, MinScoreEliminatesEverything) {
  CriteriaWeights w;
  w.min_score = 1.0;  // no score exceeds 1
  // Pruning needs no full evaluation: no bound exceeds min_score.
  const auto pruned = plan(test::demo_model(), {test::default_gripper()}, {}, w);
  EXPECT_FALSE(pruned.best);
  EXPECT_EQ(pruned.timing.candidates_evaluated, 0);
  for (const auto& c : pruned.candidates) EXPECT_TRUE(c.eliminated);
  PlanParams p;
  p.exhaustive = true;  // every reason
  const auto r = plan(test::demo_model(), {test::default_gripper()}, {}, w, p);
  EXPECT_FALSE(r.best);
  const std::set<Elimination> reasons{Elimination::Collision, Elimination::ApproachCollision,
                                     Elimination::LiftCollision, Elimination::NoContact, Elimination::Clearance,
                                     Elimination::BelowMinScore};
  int below = 0;
  for (const auto& c : r.candidates) {
    ASSERT_TRUE(c.eliminated);
    EXPECT_TRUE(reasons.count(*c.eliminated)) << name(*c.eliminated);
    below += *c.eliminated == Elimination::BelowMinScore;
  }
  EXPECT_GT(below, 0);
}

TEST(Plan, DemoSideGraspsHitThePlatform) {
  // Side origins sit at z <= 0.04 (mid-height of 0.05 and 0.08), but the palm
  // extends 0.06 along the vertical x_G.
  const auto r = plan(test::demo_model(), {test::default_gripper()}, {}, CriteriaWeights{});
  ASSERT_EQ(r.candidates.size(), 56u);
  for (const auto& c : r.candidates)
    if (c.kind == GraspKind::Side) {
      EXPECT_EQ(c.eliminated, Elimination::Collision);
    }
  ASSERT_TRUE(r.best);
  expect_best_is_argmax(r);
}

TEST(Plan, IdenticalForAnyThreadCount) {
  const SurfaceModel m = test::demo_model();
  const std::vector<GripperSpec> grippers{test::default_gripper("a"), test::default_gripper("b")};
  PlanParams p;
  p.threads = 1;
  const auto one = plan(m, grippers, {}, CriteriaWeights{}, p);
  for (int threads : {2, 3}) {
    p.threads = threads;
    const auto many = plan(m, grippers, {}, CriteriaWeights{}, p);
    ASSERT_EQ(one.candidates.size(), many.candidates.size());
    EXPECT_EQ(one.best, many.best);
    for (size_t i = 0; i < one.candidates.size(); ++i) {
      const Candidate& a = one.candidates[i];
      const Candidate& b = many.candidates[i];
      EXPECT_TRUE(a.grasp.X_WG.matrix() == b.grasp.X_WG.matrix());
      EXPECT_EQ(a.values.collision, b.values.collision);
      EXPECT_EQ(a.values.clearance, b.values.clearance);
      EXPECT_EQ(a.values.centroid_distance, b.values.centroid_distance);
      EXPECT_EQ(a.values.height, b.values.height);
      EXPECT_EQ(a.values.angle_stddev, b.values.angle_stddev);
      EXPECT_EQ(a.values.clearance_deviation, b.values.clearance_deviation);
      EXPECT_EQ(a.values.surface_contact, b.values.surface_contact);
      EXPECT_EQ(a.score, b.score);
      EXPECT_EQ(a.eliminated, b.eliminated);
    }
  }
}

TEST(Plan, InvalidInputThrows) {
  CriteriaWeights w;
  w.weights = CriterionWeights{0, 0, 0, 0, 0, 0};
  EXPECT_THROW(plan(test::demo_model(), {test::default_gripper()}, {}, w), std::invalid_argument);
  PlanParams p;
  p.pad_rays_across = 0;
  EXPECT_THROW(plan(test::demo_model(), {test::default_gripper()}, {}, CriteriaWeights{}, p), std::invalid_argument);
  p = PlanParams{};
  p.threads = -1;
  EXPECT_THROW(plan(test::demo_model(), {test::default_gripper()}, {}, CriteriaWeights{}, p), std::invalid_argument);
}

}  // namespace
}  // namespace graspcell
