// Bullet's narrow phase for gripper pairs (docs/physics.md, "Narrow phase"):
// real worlds, one collision pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "physics/world.hpp"

namespace graspcell {
namespace {

using physics::BodyKind;

/// A finger box (half extents 10 x 4 x 35 mm, 1 mm margin) coming down on the
/// top of a YCB master chef can's shipped V-HACD hull (72 points, frame of
/// the hull piece), posed as in a calibration trial that sank the finger 23
/// mm into the can (scene gen-000098, two_one_flat candidate 0, step 65 of
/// the approach, where GJK/EPA finds the two 3.5 mm deep). Poses in the
/// world frame (m), quaternions (x, y, z, w).
struct SunkFinger {
  btVector3 half{0.00999999978f, 0.00400000066f, 0.0350000001f};
  btTransform X_WF{btQuaternion(-0.671761572f, 0.740767419f, 0.0f, 0.0f),
                   btVector3(-0.00298568467f, -0.00900278334f, 0.174377054f)};
  btTransform X_WH{btQuaternion(0.480997711f, -0.517639995f, 0.481220216f, 0.518765032f),
                   btVector3(-0.00414194446f, -0.00293292711f, 0.0713151395f)};
  std::vector<btVector3> points = {
      {0.0704673082, 0.0098034041, 0.0482014641}, {0.0706179291, -0.00992363319, -0.0492401756},
      {0.070514366, 0.0486607514, -0.010382927}, {0.0706216916, -0.0182340723, -0.0467872061},
      {-0.0702387094, -0.0100444416, -0.0494334549}, {-0.0702349469, -0.0183548816, -0.046980489},
      {0.0706230551, -0.0259923059, -0.0429284126}, {-0.0702335909, -0.0261131153, -0.0431216955},
      {0.0706219673, -0.0329626016, -0.0377810411}, {-0.0702346712, -0.0330834091, -0.0379743204},
      {0.070618473, -0.0389331728, -0.0315014906}, {-0.0702381656, -0.0390539803, -0.0316947699},
      {0.070612669, -0.0437226072, -0.024280563}, {-0.0702439696, -0.0438434146, -0.0244738441},
      {0.0706047416, -0.0471853763, -0.0163376629}, {-0.070251897, -0.0473061837, -0.016530944},
      {0.0705949292, -0.0492162704, -0.00791413337}, {-0.0702617168, -0.0493370779, -0.00810741447},
      {0.0705835223, -0.0497535765, 0.000734082365}, {-0.0702731237, -0.0498743877, 0.000540801673},
      {0.0705708712, -0.048780974, 0.00934421364}, {-0.0702857673, -0.0489017814, 0.00915093347},
      {0.0705573633, -0.0463280119, 0.0176546462}, {-0.0702992752, -0.0464488231, 0.0174613651},
      {0.0705434084, -0.0424692258, 0.0254128687}, {-0.0703132302, -0.042590037, 0.0252195895},
      {0.0705294311, -0.0373218581, 0.0323831588}, {-0.0703272149, -0.0374426655, 0.0321898758},
      {0.0705158487, -0.0310423113, 0.0383537151}, {-0.0703407899, -0.0311631206, 0.0381604359},
      {0.0705030859, -0.0238213856, 0.0431431383}, {-0.0703535527, -0.0239421949, 0.0429498591},
      {0.0704915226, -0.0158784874, 0.0466058962}, {-0.070365116, -0.0159992967, 0.046412617},
      {0.070481509, -0.00745495455, 0.0486367792}, {-0.0703751296, -0.00757576339, 0.0484434962},
      {0.070473358, 0.00119326671, 0.0491740778}, {-0.070383288, 0.00107245788, 0.0489807986},
      {-0.0703893378, 0.0096825948, 0.0480081849}, {0.0704635456, 0.0181138441, 0.0457484983},
      {-0.0703930929, 0.0179930348, 0.0455552153}, {0.0704621822, 0.0258720759, 0.041889701},
      {-0.0703944564, 0.0257512666, 0.0416964181}, {0.0704632699, 0.0328423753, 0.0367423259},
      {-0.0703933686, 0.0327215642, 0.0365490466}, {0.0704667643, 0.0388129465, 0.0304627772},
      {-0.0703898743, 0.0386921354, 0.0302694961}, {0.0704725683, 0.0436023772, 0.0232418496},
      {-0.0703840777, 0.043481566, 0.0230485685}, {0.0704804957, 0.04706515, 0.0152989533},
      {-0.0703761429, 0.0469443426, 0.0151056731}, {0.0704903156, 0.0490960404, 0.00687542139},
      {-0.0703663304, 0.0489752293, 0.00668214075}, {0.0705017149, 0.0496333502, -0.00177279464},
      {-0.0703549236, 0.0495125428, -0.00196607527}, {-0.0703422725, 0.0485399403, -0.0105762072},
      {0.0705278739, 0.0462077856, -0.0186933577}, {-0.0703287646, 0.0460869782, -0.0188866388},
      {0.0705418289, 0.0423489958, -0.0264515821}, {-0.0703148097, 0.0422281884, -0.0266448632},
      {0.0705558062, 0.0372016318, -0.0334218703}, {-0.0703008324, 0.0370808206, -0.0336151496},
      {0.0705693886, 0.0309220813, -0.0393924303}, {-0.07028725, 0.0308012739, -0.0395857096},
      {0.0705821514, 0.0237011593, -0.0441818498}, {-0.0702744871, 0.02358035, -0.0443751328},
      {0.0705937147, 0.0157582592, -0.0476446114}, {-0.0702629238, 0.0156374499, -0.0478378907},
      {0.0706037283, 0.00733472407, -0.0496754907}, {-0.0702529103, 0.0072139157, -0.0498687737},
      {0.0706118792, -0.00131349522, -0.0502127893}, {-0.0702447593, -0.00143430394, -0.0504060686},
  };
};

/// Contact points between the box and the can after one collision pass in
/// a world with SAT for gripper pairs, with or without the fallback; the
/// deepest distance (m) in `deepest`. The box is a finger, or (`object`) a
/// box object, marked taking part in the grasp or not.
int finger_can_contacts(bool fallback, double& deepest, bool object = false, bool marked = false) {
  const SunkFinger c;
  physics::WorldSettings ws;
  ws.gripper_sat = true;
  ws.gripper_sat_fallback = fallback;
  physics::World world(ws);
  auto box = std::make_unique<btBoxShape>(c.half);
  box->setMargin(0.001f);
  box->initializePolyhedralFeatures();
  auto hull = std::make_unique<btConvexHullShape>();
  for (const btVector3& p : c.points) hull->addPoint(p, false);
  hull->recalcLocalAabb();
  hull->setMargin(0.001f);
  hull->initializePolyhedralFeatures();
  btCollisionShape* box_shape = world.own_shape(std::move(box));
  btCollisionShape* hull_shape = world.own_shape(std::move(hull));
  btRigidBody* finger = world.add_body(box_shape, 0.0, btVector3(0, 0, 0), c.X_WF,
                                       object ? BodyKind::Object : BodyKind::SingleFinger, 1, 0.8, true);
  btVector3 inertia;
  hull_shape->calculateLocalInertia(0.5f, inertia);
  btRigidBody* can = world.add_body(hull_shape, 0.5, inertia, c.X_WH, BodyKind::Object, 0, 0.6);
  if (marked) physics::mark_taking_part(*finger);
  world.dynamics().performDiscreteCollisionDetection();
  int points = 0;
  deepest = 0.0;
  btDispatcher* d = world.dynamics().getDispatcher();
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
    if (!((pm->getBody0() == finger && pm->getBody1() == can) || (pm->getBody0() == can && pm->getBody1() == finger))) continue;
    for (int k = 0; k < pm->getNumContacts(); ++k) {
      ++points;
      deepest = std::min(deepest, static_cast<double>(pm->getContactPoint(k).getDistance()));
    }
  }
  return points;
}

TEST(NarrowPhase, SatClippingLeavesAPenetratingFingerHullPairWithoutAPoint) {
  // Bullet's own behaviour, the reason for the fallback: SAT finds the pair
  // overlapping, its face clipping yields no contact, and nothing stops the
  // finger. Should a Bullet update fix it, this test says so.
  double deepest = 0.0;
  EXPECT_EQ(finger_can_contacts(false, deepest), 0);
}

TEST(NarrowPhase, TheFallbackGivesThePairGjkEpasDeepestPoint) {
  double deepest = 0.0;
  EXPECT_GE(finger_can_contacts(true, deepest), 1);
  // GJK/EPA's depth of the two shapes with their margins: 3.5 mm.
  EXPECT_NEAR(deepest, -0.0035, 0.0005);
}

TEST(NarrowPhase, AnObjectTakingPartGoesThroughSatLikeAFinger) {
  // The same box as an object: GJK/EPA finds its contact with the can; marked
  // taking part, the pair goes through SAT (whose clipping misses this pose, so no
  // point without the fallback, one with it).
  double deepest = 0.0;
  EXPECT_GE(finger_can_contacts(false, deepest, true, false), 1);
  EXPECT_LT(deepest, -0.002);
  EXPECT_EQ(finger_can_contacts(false, deepest, true, true), 0);
  EXPECT_GE(finger_can_contacts(true, deepest, true, true), 1);
  EXPECT_NEAR(deepest, -0.0035, 0.0005);
}

}  // namespace
}  // namespace graspcell
