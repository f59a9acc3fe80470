#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/clock.hpp"
#include "physics/physics.hpp"
#include "physics/world.hpp"

namespace graspcell {
namespace {

using physics::BodyKind;

constexpr double kPi = 3.14159265358979323846;

/// Minimum-jerk profile s(tau) on [0, 1]: zero velocity and acceleration at
/// both ends; its mean speed over the move is 1 (peak 1.875).
double smooth(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

/// One-row constraint keeping the midpoint of two fingers' centres, measured
/// along the palm's closing axis, at a point fixed in the palm: the linkage of
/// a real gripper, so the two force-limited drives cannot let the fingers and
/// the object drift sideways together. The palm is kinematic: its velocity is
/// fed forward, position error corrected with the joint ERP.
class MidpointCoupling final : public btTypedConstraint {
 public:
  /// `axis_P`, `p_PoM_P`: closing axis and midpoint target in the palm body frame.
  MidpointCoupling(btRigidBody& a, btRigidBody& b, const btRigidBody& palm, const btVector3& axis_P,
                   const btVector3& p_PoM_P)
      : btTypedConstraint(MAX_CONSTRAINT_TYPE, a, b), palm_(palm), axis_P_(axis_P), p_PoM_P_(p_PoM_P) {}

  void getInfo1(btConstraintInfo1* info) override {
    info->m_numConstraintRows = 1;
    info->nub = 1;
  }

  void getInfo2(btConstraintInfo2* info) override {
    const btTransform& X_WP = palm_.getWorldTransform();
    const btVector3 axis_W = X_WP.getBasis() * axis_P_;
    const btVector3 p_WM = X_WP * p_PoM_P_;
    const btVector3 mid = (m_rbA.getCenterOfMassPosition() + m_rbB.getCenterOfMassPosition()) * btScalar(0.5);
    const btVector3 v_palm =
        palm_.getLinearVelocity() + palm_.getAngularVelocity().cross(mid - X_WP.getOrigin());
    for (int k = 0; k < 3; ++k) {
      info->m_J1linearAxis[k] = btScalar(0.5) * axis_W[k];
      info->m_J2linearAxis[k] = btScalar(0.5) * axis_W[k];
    }
    info->m_constraintError[0] = axis_W.dot(v_palm) + info->fps * info->erp * axis_W.dot(p_WM - mid);
    info->cfm[0] = 0;
  }

  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0; }

 private:
  const btRigidBody& palm_;
  btVector3 axis_P_;
  btVector3 p_PoM_P_;
};

/// The gripper's bodies in one world.
struct GripperBodies {
  btRigidBody* palm = nullptr;
  Eigen::Isometry3d X_GP = Eigen::Isometry3d::Identity();  ///< palm body frame in G
  std::array<btRigidBody*, 3> fingers{};                   ///< single, pair, pair
  std::array<btSliderConstraint*, 3> sliders{};
  std::array<double, 3> sign{};  ///< +1 if closing moves the finger along +y_G
};

/// A finger's collision shape in its box frame B (axes along G's): a flat
/// box, or for a grooved interface a compound whose pad face is a V of depth
/// `groove_depth` across the full pad width, the groove running along z_G:
/// a full-width backing prism up to the groove bottom and two triangular
/// ridges on it (x_B < 0 and x_B > 0). No child has a face inside the pad
/// across its width, so a part pressed into the groove is pushed back along
/// y_B, not out through an inner face (docs/physics.md, "Refinement").
/// `pad_y` (+1 or -1) is the side of the pad face along y_B. The compound
/// keeps the box's envelope, so the planner's box geometry still bounds it.
/// The collision margin of a gripper box of half extents `half` (m): the
/// world's gripper_margin, at most 80 % of the smallest half extent.
double gripper_margin(const physics::World& world, const Eigen::Vector3d& half) {
  return std::min(world.settings().gripper_margin, 0.8 * half.minCoeff());
}

/// A palm or flat finger box of half extents `half` (m), with polyhedral
/// features when the world runs SAT for gripper pairs.
btCollisionShape* gripper_box(physics::World& world, const Eigen::Vector3d& half) {
  auto box = std::make_unique<btBoxShape>(physics::to_bt(half));
  box->setMargin(btScalar(gripper_margin(world, half)));
  if (world.settings().gripper_sat) box->initializePolyhedralFeatures();
  return world.own_shape(std::move(box));
}

btCollisionShape* finger_shape(physics::World& world, const Eigen::Vector3d& half, double pad_y,
                               FingerInterface interface, const LiftProtocol& p) {
  const double margin = world.settings().margin;
  if (interface != FingerInterface::Grooved) return gripper_box(world, half);
  // A hull's surface lies one margin outside its points: inset them by it.
  const double w2 = half.x() - margin;
  const double t2 = half.y() - margin;
  const double z2 = half.z() - margin;
  auto compound = std::make_unique<btCompoundShape>();
  auto add_prism = [&](const std::vector<Eigen::Vector2d>& section) {
    auto hull = std::make_unique<btConvexHullShape>();
    for (const Eigen::Vector2d& v : section) {
      for (const double z : {-z2, z2}) hull->addPoint(physics::to_bt(Eigen::Vector3d(v.x(), v.y(), z)), false);
    }
    hull->setMargin(btScalar(margin));
    hull->recalcLocalAabb();
    hull->initializePolyhedralFeatures();
    compound->addChildShape(btTransform::getIdentity(), world.own_shape(std::move(hull)));
  };
  // Cross-sections (x, y): the backing from the back face to the groove
  // bottom; each ridge from the groove bottom's level up to the pad face's edge.
  const double bottom = pad_y * (t2 - p.groove_depth);
  add_prism({{-w2, -pad_y * t2}, {w2, -pad_y * t2}, {w2, bottom}, {-w2, bottom}});
  for (const double side : {-1.0, 1.0}) add_prism({{0.0, bottom}, {side * w2, bottom}, {side * w2, pad_y * t2}});
  return world.own_shape(std::move(compound));
}

/// The mass (kg) each finger is simulated with: finger_mass_ratio × the mass
/// of the grasp's target when that is below the gripper's finger_mass, else
/// finger_mass. The target is the object whose bounding box is nearest p_W,
/// the point between the pads at the grasp pose (world frame, m).
double simulated_finger_mass(const std::vector<physics::ObjectBody>& objects, const Eigen::Vector3d& p_W, const GripperSpec& g, const LiftProtocol& p) {
  if (p.finger_mass_ratio <= 0.0 || objects.empty()) return g.finger_mass;
  const btVector3 at = physics::to_bt(p_W);
  std::size_t target = 0;
  double nearest = INFINITY;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    btVector3 lo, hi;
    objects[i].body->getAabb(lo, hi);
    btVector3 q = at;  // the box's point nearest p_W
    q.setMax(lo);
    q.setMin(hi);
    const double d = (at - q).length();
    if (d < nearest) {
      nearest = d;
      target = i;
    }
  }
  return std::min(g.finger_mass, p.finger_mass_ratio * objects[target].mass);
}

/// The palm (kinematic) and three fingers (dynamic, `finger_mass` kg each, on
/// slider joints) of `g` at X_WG with the fingers at `opening` (m).
GripperBodies build_gripper(physics::World& world, const GripperSpec& g, const Eigen::Isometry3d& X_WG,
                            double opening, double finger_mass, const LiftProtocol& p) {
  GripperBodies gb;
  const Eigen::Isometry3d slide_R(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));  // x -> +y_G
  int next_pair = 1;  // the single finger is index 0, the pair 1 and 2
  std::vector<GripperBox> boxes = gripper_boxes(g, opening);
  std::stable_partition(boxes.begin(), boxes.end(), [](const GripperBox& b) { return b.part == GripperPart::Palm; });
  const bool padded = g.interface == FingerInterface::Padded;
  const double pad_friction = padded ? g.friction * p.pad_friction_scale : g.friction;
  for (const GripperBox& b : boxes) {
    const Eigen::Isometry3d& X_GB = b.box.X_WB;
    const bool single_side = b.part == GripperPart::SingleFinger;
    btCollisionShape* s = nullptr;
    if (b.part == GripperPart::Palm) {
      s = gripper_box(world, b.box.half_extents);
    } else {
      // The single finger's pad faces +y_G, the pair's -y_G.
      const double pad_y = (X_GB.linear().transpose() * Eigen::Vector3d::UnitY()).y() * (single_side ? 1.0 : -1.0);
      s = finger_shape(world, b.box.half_extents, pad_y, g.interface, p);
    }
    if (b.part == GripperPart::Palm) {
      if (gb.palm != nullptr) throw std::logic_error("gripper_boxes() gave two palms");
      gb.X_GP = X_GB;
      gb.palm = world.add_body(s, 0.0, btVector3(0, 0, 0), physics::to_bt(X_WG * X_GB), BodyKind::Palm, 0,
                               g.friction, true);
      continue;
    }
    btVector3 inertia(0, 0, 0);
    s->calculateLocalInertia(btScalar(finger_mass), inertia);
    const bool single = b.part == GripperPart::SingleFinger;
    const int f = single ? 0 : next_pair++;
    if (gb.palm == nullptr || f > 2 || gb.fingers[f] != nullptr) {
      throw std::logic_error("gripper_boxes() must give a palm, one single and two paired fingers");
    }
    btRigidBody* finger = world.add_body(s, finger_mass, inertia, physics::to_bt(X_WG * X_GB),
                                         single ? BodyKind::SingleFinger : BodyKind::PairFinger, f, pad_friction);
    if (padded) finger->setContactStiffnessAndDamping(btScalar(p.pad_stiffness), btScalar(p.pad_damping));
    // Slider frame A on the palm at the finger's (x, z) with its x axis along
    // +y_G, frame B at the finger's centre: the slider position is y_G of the
    // finger's centre.
    Eigen::Isometry3d X_GA = Eigen::Isometry3d::Identity();
    X_GA.translation() = Eigen::Vector3d(X_GB.translation().x(), 0.0, X_GB.translation().z());
    X_GA = X_GA * slide_R;
    auto slider = std::make_unique<btSliderConstraint>(*gb.palm, *finger, physics::to_bt(gb.X_GP.inverse() * X_GA),
                                                       physics::to_bt(slide_R), true);
    const double near = g.opening_min / 2 + g.finger_thickness / 2;
    const double far = g.opening_max / 2 + g.finger_thickness / 2;
    slider->setLowerLinLimit(btScalar(single ? -far : near));
    slider->setUpperLinLimit(btScalar(single ? -near : far));
    slider->setLowerAngLimit(0);
    slider->setUpperAngLimit(0);
    slider->setPoweredLinMotor(true);
    slider->setMaxLinMotorForce(btScalar(g.finger_force));  // N (the slider divides by the step rate)
    slider->setTargetLinMotorVelocity(0);
    gb.fingers[f] = finger;
    gb.sign[f] = single ? 1.0 : -1.0;
    gb.sliders[f] = static_cast<btSliderConstraint*>(world.add_constraint(std::move(slider), true));
  }
  if (gb.palm == nullptr || gb.fingers[0] == nullptr || next_pair != 3) {
    throw std::logic_error("gripper_boxes() must give a palm, one single and two paired fingers");
  }
  const btVector3 axis_P = physics::to_bt(Eigen::Vector3d(gb.X_GP.linear().transpose() * Eigen::Vector3d::UnitY()));
  const btVector3 p_PoM_P = physics::to_bt(Eigen::Vector3d(gb.X_GP.inverse() * Eigen::Vector3d::Zero()));
  for (int k = 1; k < 3; ++k) {
    world.add_constraint(
        std::make_unique<MidpointCoupling>(*gb.fingers[0], *gb.fingers[k], *gb.palm, axis_P, p_PoM_P), true);
  }
  return gb;
}

/// Finger-object and gripper-static contacts of one step.
struct Contacts {
  std::vector<int> single;  ///< per object: touching points with the single finger
  std::vector<int> pair;    ///< per object: touching points with the paired fingers
  std::vector<char> touched;  ///< per object: touched by any gripper body (palm or finger)
  std::vector<std::size_t> joined;  ///< objects that began taking part in this step
  bool gripper_static = false;  ///< a gripper body penetrates the platform or an obstacle
  double deepest = 0.0;     ///< most negative contact distance of a pair with a body taking part (m)
  const btCollisionObject* deepest_a = nullptr;  ///< that pair's bodies
  const btCollisionObject* deepest_b = nullptr;
  double gripper_object_depth = 0.0;  ///< deepest gripper-object penetration (m, >= 0)
};

using physics::is_gripper;

/// An object or its bag shell: a touch on object i's bag is a touch on object i.
bool is_object(BodyKind k) { return k == BodyKind::Object || k == BodyKind::Bag; }

/// The contacts of the last step. `taking_part[i]` (per object) is set once
/// object i touches the gripper or an object taking part; `joined` lists the
/// objects it was set for in this step.
Contacts contacts(btDiscreteDynamicsWorld& world, std::size_t n_objects, double touch_distance,
                  std::vector<char>& taking_part) {
  Contacts c;
  c.single.assign(n_objects, 0);
  c.pair.assign(n_objects, 0);
  c.touched.assign(n_objects, 0);
  btDispatcher* d = world.getDispatcher();
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
    const btCollisionObject* a = pm->getBody0();
    const btCollisionObject* b = pm->getBody1();
    auto ka = static_cast<BodyKind>(a->getUserIndex2());
    auto kb = static_cast<BodyKind>(b->getUserIndex2());
    if (is_object(kb)) {
      std::swap(a, b);
      std::swap(ka, kb);
    }
    int touching = 0;
    int penetrating = 0;
    double pair_deepest = 0.0;
    for (int p = 0; p < pm->getNumContacts(); ++p) {
      const double dist = pm->getContactPoint(p).getDistance();
      pair_deepest = std::min(pair_deepest, dist);
      touching += dist < touch_distance ? 1 : 0;
      penetrating += dist < 0.0 ? 1 : 0;
    }
    auto part = [&](BodyKind k, const btCollisionObject* o) {
      return is_gripper(k) || (is_object(k) && taking_part[static_cast<std::size_t>(o->getUserIndex())] != 0);
    };
    const bool part_a = part(ka, a), part_b = part(kb, b);
    const auto join = [&](const btCollisionObject* o) {
      char& flag = taking_part[static_cast<std::size_t>(o->getUserIndex())];
      if (flag == 0) c.joined.push_back(static_cast<std::size_t>(o->getUserIndex()));
      flag = 1;
    };
    if (touching > 0 && part_b && is_object(ka)) join(a);
    if (touching > 0 && part_a && is_object(kb)) join(b);
    if ((part_a || part_b) && pair_deepest < c.deepest) {
      c.deepest = pair_deepest;
      c.deepest_a = a;
      c.deepest_b = b;
    }
    if (is_object(ka) && is_gripper(kb)) {
      c.gripper_object_depth = std::max(c.gripper_object_depth, -pair_deepest);
      if (touching > 0) c.touched[static_cast<std::size_t>(a->getUserIndex())] = 1;
    }
    if (is_object(ka) && (kb == BodyKind::SingleFinger || kb == BodyKind::PairFinger)) {
      auto& count = kb == BodyKind::SingleFinger ? c.single : c.pair;
      count[static_cast<std::size_t>(a->getUserIndex())] += touching;
    }
    const bool static_a = ka == BodyKind::Platform || ka == BodyKind::Obstacle;
    const bool static_b = kb == BodyKind::Platform || kb == BodyKind::Obstacle;
    if (penetrating > 0 && ((static_a && is_gripper(kb)) || (static_b && is_gripper(ka)))) c.gripper_static = true;
  }
  return c;
}

void validate(const Scene& scene, const SettledScene& settled, const GripperSpec& g, const Grasp& grasp,
              const LiftProtocol& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("run_lift_trial: " + what); };
  if (settled.X_WO.size() != scene.objects.size()) fail("settled poses do not match the scene's objects");
  if (!(p.time_step > 0.0) || p.solver_iterations < 1) fail("time_step must be > 0, solver_iterations >= 1");
  if (p.refine_attempts < 0 || p.refine_step_divisor < 1 || p.refine_solver_iterations < 1) {
    fail("refine_attempts must be >= 0, refine_step_divisor and refine_solver_iterations >= 1");
  }
  if (!(p.approach_speed > 0.0 && p.close_speed > 0.0 && p.lift_speed > 0.0)) fail("speeds must be > 0");
  if (!(p.pregrasp_offset >= 0.0 && p.lift_height >= 0.0 && p.hold_time >= 0.0 && p.close_timeout >= 0.0)) {
    fail("offsets and durations must be >= 0");
  }
  if (!(g.finger_force > 0.0 && g.finger_mass > 0.0 && g.opening_max >= g.opening_min)) {
    fail("gripper " + g.name + ": finger_force and finger_mass must be > 0, opening_max >= opening_min");
  }
  if (!(p.shake_force_g >= 0.0 && p.shake_lateral >= 0.0 && p.shake_tug_time > 0.0 && p.shake_ramp_time >= 0.0 &&
        p.shake_ramp_time <= p.shake_tug_time / 2)) {
    fail("shake: force_g, lateral, ramp_time must be >= 0, tug_time > 0, ramp_time <= tug_time / 2");
  }
  if (g.interface == FingerInterface::Grooved && !(p.groove_depth > 0.0 && p.groove_depth < g.finger_thickness)) {
    fail("gripper " + g.name + ": groove_depth must be in (0, finger_thickness)");
  }
  if (g.interface == FingerInterface::Padded && !(p.pad_stiffness > 0.0 && p.pad_damping >= 0.0 &&
                                                  p.pad_friction_scale > 0.0)) {
    fail("padded gripper " + g.name + ": pad_stiffness and pad_friction_scale must be > 0, pad_damping >= 0");
  }
  if (!(grasp.opening >= g.opening_min - 1e-9 && grasp.opening <= g.opening_max + 1e-9)) {
    fail("grasp opening " + std::to_string(grasp.opening) + " m outside the gripper's [" +
         std::to_string(g.opening_min) + ", " + std::to_string(g.opening_max) + "]");
  }
}

/// World-frame bounding box of the palm and fingers (m).
void gripper_bounds(const GripperBodies& gb, btVector3& lo, btVector3& hi) {
  gb.palm->getCollisionShape()->getAabb(gb.palm->getWorldTransform(), lo, hi);
  for (const btRigidBody* f : gb.fingers) {
    btVector3 flo, fhi;
    f->getCollisionShape()->getAabb(f->getWorldTransform(), flo, fhi);
    lo.setMin(flo);
    hi.setMax(fhi);
  }
}

/// `v` with `digits` decimals.
std::string fixed(double v, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << v;
  return out.str();
}

double angle_deg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / kPi; }


/// Finger position servo gain while the gripper is open (1/s).
constexpr double kServoGain = 20.0;

physics::WorldSettings world_settings(const LiftProtocol& p) {
  physics::WorldSettings ws;
  ws.solver_iterations = p.solver_iterations;
  ws.rolling_friction = p.rolling_friction;
  ws.spinning_friction = p.spinning_friction;
  ws.gripper_rolling_friction = p.pad_rolling_friction;
  ws.gripper_sat = p.gripper_sat;
  ws.gripper_sat_fallback = p.gripper_sat_fallback;
  ws.gripper_margin = p.gripper_margin;
  ws.cylinder_sides = p.cylinder_sides;
  return ws;
}

/// One lift trial: a fresh world with the scene at its settled poses and the
/// gripper open at the pre-grasp pose, and the state the phases share. The
/// phases run in order (approach, close, lift_and_hold, shake); each returns
/// the failure that ends the trial, or null to go on; finish() gives the outcome.
class LiftTrial {
 public:
  LiftTrial(const Scene& scene, const SettledScene& settled, const GripperSpec& gripper, const Grasp& grasp,
            const LiftProtocol& protocol, const TrialPerturbation& perturbation)
      : scene_(scene),
        gripper_(gripper),
        p_(protocol),
        dt_(protocol.time_step),
        world_(world_settings(protocol)),
        objects_(physics::add_scene(world_, scene, settled.X_WO, perturbation.mass_scale, perturbation.friction_scale)),
        n_(objects_.size()),
        X_WG_grasp_(grasp.X_WG * perturbation.X_GG),
        X_WG_(pregrasp_pose(X_WG_grasp_, protocol.pregrasp_offset)),
        gb_(build_gripper(world_, gripper, X_WG_, grasp.opening,
                          simulated_finger_mass(objects_, X_WG_grasp_.translation(), gripper, protocol),
                          protocol)),
        palm_state_(gb_.palm->getMotionState()),
        hold_target_(grasp.opening / 2 + gripper.finger_thickness / 2) {
    if (p_.freeze_until_reached && settled.at_rest) freeze_objects_off_the_path();
    start_.resize(n_);
    max_disp_.assign(n_, 0.0);
    taking_part_.assign(n_, 0);
    for (std::size_t i = 0; i < n_; ++i) start_[i] = objects_[i].X_WO().translation();
    for (int f = 0; f < 3; ++f) slide_[f] = -gb_.sign[f] * hold_target_;
  }

  /// Pre-grasp to grasp along +z_G. Only objects the gripper has touched
  /// count as pushed: one still settling was not moved by it. A gripper sunk
  /// into an object or the platform (e.g. spawned inside it) is a collision,
  /// even when the sunk contact also makes the step unstable.
  std::optional<LiftFailure> approach() {
    phase_ = "approach";
    const long n_approach = phase_steps(p_.pregrasp_offset / p_.approach_speed);
    std::vector<char> touched(n_, 0);
    for (long k = 1; k <= n_approach; ++k) {
      Eigen::Isometry3d X = X_WG_grasp_;
      const double back = p_.pregrasp_offset * (1.0 - smooth(static_cast<double>(k) / n_approach));
      X.translation() -= back * X_WG_grasp_.linear().col(2);
      const bool stable = step(X, false);
      bool pushed = last_.gripper_object_depth > p_.approach_max_penetration;
      if (!stable && !pushed && !last_.gripper_static) return LiftFailure::UnstableSimulation;
      for (std::size_t i = 0; i < n_; ++i) {
        touched[i] = touched[i] || last_.touched[i];
        pushed = pushed || (touched[i] && max_disp_[i] > p_.approach_max_push);
      }
      for (int f = 0; f < 3; ++f) {
        pushed = pushed || std::abs(slide_[f] + gb_.sign[f] * hold_target_) > p_.approach_max_push;
      }
      if (last_.gripper_static || pushed) {
        out_.object = nearest_object();
        return LiftFailure::CollisionDuringApproach;
      }
    }
    return std::nullopt;
  }

  /// Closes until the fingers stall on an object held from both sides, close
  /// fully, or time out; the held object's pose in G is then the reference
  /// for slip and tilt. Stalled: held from both sides for the last
  /// stall_time, over which the opening changed by less than stall_speed *
  /// stall_time (a window, not the per-step speed, which chatters on curved
  /// or edge contacts).
  std::optional<LiftFailure> close() {
    phase_ = "close";
    const long n_close = phase_steps(p_.close_timeout);
    const long window = std::max(1L, phase_steps(p_.stall_time));
    std::vector<double> openings;
    long held_steps = 0;
    for (long k = 1; k <= n_close; ++k) {
      if (!step(X_WG_grasp_, true)) return LiftFailure::UnstableSimulation;
      const double opening = slide_[1] - slide_[0] - gripper_.finger_thickness;
      openings.push_back(opening);
      if (opening <= gripper_.opening_min + p_.missed_margin) break;
      held_steps = held_object() >= 0 ? held_steps + 1 : 0;
      if (held_steps > window &&
          std::abs(opening - openings[openings.size() - 1 - static_cast<std::size_t>(window)]) <
              p_.stall_speed * p_.stall_time) {
        break;
      }
    }
    out_.object = held_object();
    if (out_.object < 0) {
      out_.object = nearest_object();
      return LiftFailure::Missed;
    }
    held_ = static_cast<std::size_t>(out_.object);
    X_GO_closed_ = X_WG_.inverse() * objects_[held_].X_WO();
    return std::nullopt;
  }

  /// Lifts along +z_W, then holds; counts the fewest contacts on the held object.
  std::optional<LiftFailure> lift_and_hold() {
    int min_contacts = std::numeric_limits<int>::max();
    const long n_lift = phase_steps(p_.lift_height / p_.lift_speed);
    const long n_hold = phase_steps(p_.hold_time);
    for (long k = 1; k <= n_lift + n_hold; ++k) {
      phase_ = k <= n_lift ? "lift" : "hold";
      Eigen::Isometry3d X = X_WG_grasp_;
      const double tau = n_lift > 0 ? static_cast<double>(std::min(k, n_lift)) / n_lift : 1.0;
      X.translation().z() += p_.lift_height * smooth(tau);
      if (!step(X, true)) return LiftFailure::UnstableSimulation;
      min_contacts = std::min(min_contacts, held_contacts());
    }
    out_.min_contacts = n_lift + n_hold > 0 ? min_contacts : held_contacts();
    if (!still_held()) return LiftFailure::DroppedDuringLift;
    return std::nullopt;
  }

  /// GraspDataGen's tug test: with the palm still, five tugs on the held
  /// object's centre of mass along (0,0,1), (0,±L,1), (±L,0,1) in frame G
  /// (normalised; +z_G pulls the object out past the finger tips), each of
  /// peak shake_force_g × m g with minimum-jerk ramps at both ends.
  std::optional<LiftFailure> shake() {
    phase_ = "shake";
    const double peak = p_.shake_force_g * objects_[held_].mass * physics::kGravity;
    const double L = p_.shake_lateral;
    const std::array<Eigen::Vector3d, 5> tugs_G = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, L, 1),
                                                   Eigen::Vector3d(0, -L, 1), Eigen::Vector3d(L, 0, 1),
                                                   Eigen::Vector3d(-L, 0, 1)};
    const long n_tug = phase_steps(p_.shake_tug_time);
    const Eigen::Isometry3d X_WG_lifted = X_WG_;
    tug_body_ = objects_[held_].body;
    for (const Eigen::Vector3d& d_G : tugs_G) {
      const Eigen::Vector3d d_W = X_WG_lifted.linear() * d_G.normalized();
      for (long k = 1; k <= n_tug; ++k) {
        const double t = (static_cast<double>(k) - 0.5) * dt_;  // mid-step time into the tug (s)
        const double envelope = p_.shake_ramp_time > 0.0
                                    ? std::min(smooth(t / p_.shake_ramp_time),
                                               smooth((p_.shake_tug_time - t) / p_.shake_ramp_time))
                                    : 1.0;
        tug_W_ = peak * envelope * d_W;
        if (!step(X_WG_lifted, true)) return LiftFailure::UnstableSimulation;
        out_.min_contacts = std::min(out_.min_contacts, held_contacts());
      }
      if (last_.single[held_] == 0 || last_.pair[held_] == 0) break;  // already lost
    }
    tug_body_ = nullptr;
    if (!still_held()) return LiftFailure::DroppedDuringShake;
    return std::nullopt;
  }

  /// The outcome: `failure` (null: success), simulated time, disturbance of
  /// the other objects, the stability score, and the wall time since `wall_start`.
  LiftOutcome finish(const std::optional<LiftFailure>& failure, std::chrono::steady_clock::time_point wall_start) {
    out_.failure = failure;
    out_.success = !failure.has_value();
    if (failure == LiftFailure::UnstableSimulation) out_.instability = instability_;
    out_.sim_s = static_cast<double>(steps_) * dt_;
    double disturbance = 0.0;
    for (std::size_t i = 0; i < n_; ++i) {
      if (static_cast<int>(i) != out_.object) disturbance = std::max(disturbance, max_disp_[i]);
    }
    out_.disturbance_mm = disturbance * 1000.0;
    out_.score = 0.0;
    if (out_.success) {
      out_.score = 1.0 - 0.5 * std::min(out_.slip_mm / 1000.0 / p_.score_slip_scale, 1.0) -
                   0.5 * std::min(out_.tilt_deg / p_.score_tilt_scale, 1.0);
    }
    out_.wall_ms = ms_since(wall_start);
    return out_;
  }

 private:
  /// Freezes the objects until reached, releasing at once those near the
  /// gripper's path (pre-grasp, grasp, lifted).
  void freeze_objects_off_the_path() {
    frozen_.emplace(objects_, p_.wake_distance);
    btVector3 lo0, hi0;
    gripper_bounds(gb_, lo0, hi0);
    btVector3 lo = lo0, hi = hi0;
    const Eigen::Vector3d approach = p_.pregrasp_offset * X_WG_grasp_.linear().col(2);
    const Eigen::Vector3d lift(0, 0, p_.lift_height);
    for (const Eigen::Vector3d& d : {approach, Eigen::Vector3d(approach + lift)}) {
      lo.setMin(lo0 + physics::to_bt(d));
      hi.setMax(hi0 + physics::to_bt(d));
    }
    frozen_->release_within(lo, hi);
  }

  /// Moves the palm to X_target, commands the fingers (closing, or holding
  /// open with the position servo), applies the tug, steps once and
  /// measures. Returns false on an unstable simulation.
  bool step(const Eigen::Isometry3d& X_target, bool closing) {
    X_WG_ = X_target;
    palm_state_->setWorldTransform(physics::to_bt(X_WG_ * gb_.X_GP));
    for (int f = 0; f < 3; ++f) {
      double v = gb_.sign[f] * p_.close_speed;
      if (!closing) {
        const double target = -gb_.sign[f] * hold_target_;
        v = std::clamp(kServoGain * (target - slide_[f]), -p_.close_speed, p_.close_speed);
      }
      gb_.sliders[f]->setTargetLinMotorVelocity(btScalar(v));
    }
    if (tug_body_ != nullptr) tug_body_->applyCentralForce(physics::to_bt(tug_W_));
    world_.step(dt_);
    ++steps_;
    if (frozen_) frozen_->wake_reached(world_.dynamics());
    for (int f = 0; f < 3; ++f) {
      gb_.sliders[f]->calculateTransforms(gb_.palm->getCenterOfMassTransform(),
                                          gb_.fingers[f]->getCenterOfMassTransform());
      slide_[f] = gb_.sliders[f]->getLinearPos();
    }
    for (std::size_t i = 0; i < n_; ++i) {
      max_disp_[i] = std::max(max_disp_[i], (objects_[i].X_WO().translation() - start_[i]).norm());
    }
    last_ = contacts(world_.dynamics(), n_, p_.touch_distance, taking_part_);
    if (p_.gripper_sat && p_.taking_part_sat) {
      for (const std::size_t i : last_.joined) {
        for (btRigidBody* b : {objects_[i].body, objects_[i].bag}) {
          if (b != nullptr) physics::mark_taking_part(*b);
        }
      }
    }
    return stable();
  }

  /// True if the bodies taking part are within the limits; else records why
  /// in instability_.
  bool stable() {
    const auto watched = [this](const btRigidBody& body) {
      const auto kind = static_cast<BodyKind>(body.getUserIndex2());
      return is_gripper(kind) || (is_object(kind) && taking_part_[static_cast<std::size_t>(body.getUserIndex())] != 0);
    };
    if (const auto r = physics::runaway(world_.dynamics(), p_.max_body_speed, p_.max_angular_speed, watched)) {
      std::string condition = "non-finite pose or velocity";
      if (r->finite && r->speed > p_.max_body_speed) {
        condition = "speed " + fixed(r->speed, 1) + " m/s > max_body_speed " + fixed(p_.max_body_speed, 1) + " m/s";
      } else if (r->finite) {
        condition = "angular speed " + fixed(r->angular_speed, 1) + " rad/s > max_angular_speed " +
                    fixed(p_.max_angular_speed, 1) + " rad/s";
      }
      instability_ = Instability{phase_, {body_name(*r->body)}, condition};
      return false;
    }
    if (last_.deepest < -p_.max_penetration) {
      instability_ = Instability{phase_,
                                 {body_name(*last_.deepest_a), body_name(*last_.deepest_b)},
                                 "penetration " + fixed(-last_.deepest * 1000.0, 1) + " mm > max_penetration " +
                                     fixed(p_.max_penetration * 1000.0, 1) + " mm"};
      return false;
    }
    return true;
  }

  /// A body's name for messages: "palm", "single finger", "paired finger 1",
  /// "object 0 (mug)", "bag of object 0 (mug)", "platform", "obstacle 1 (wall)".
  std::string body_name(const btCollisionObject& body) const {
    const int i = body.getUserIndex();
    auto object = [&](int k) { return "object " + std::to_string(k) + " (" + scene_.objects[static_cast<std::size_t>(k)].name + ")"; };
    switch (static_cast<BodyKind>(body.getUserIndex2())) {
      case BodyKind::Palm: return "palm";
      case BodyKind::SingleFinger: return "single finger";
      case BodyKind::PairFinger: return "paired finger " + std::to_string(i);
      case BodyKind::Object: return object(i);
      case BodyKind::Bag: return "bag of " + object(i);
      case BodyKind::Platform: return "platform";
      case BodyKind::Obstacle:
        return "obstacle " + std::to_string(i) + " (" + scene_.obstacles[static_cast<std::size_t>(i)].name + ")";
    }
    return "body";
  }

  /// Whole steps covering `duration` (s).
  long phase_steps(double duration) const { return std::lround(std::ceil(duration / dt_ - 1e-9)); }

  /// The object whose centre is nearest the grasp point, -1 if none.
  int nearest_object() const {
    std::vector<Eigen::Isometry3d> X_WO;
    for (std::size_t i = 0; i < n_; ++i) X_WO.push_back(objects_[i].X_WO());
    return nearest_origin(X_WO, X_WG_grasp_.translation());
  }

  /// The object touched by both finger sides with the most contact points in
  /// the last step, -1 if none.
  int held_object() const {
    int best = -1;
    int best_count = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      const int count = last_.single[i] + last_.pair[i];
      if (last_.single[i] > 0 && last_.pair[i] > 0 && count > best_count) {
        best = static_cast<int>(i);
        best_count = count;
      }
    }
    return best;
  }

  /// Finger contact points on the held object in the last step.
  int held_contacts() const { return last_.single[held_] + last_.pair[held_]; }

  /// Measures the held object against the gripper now (rise, slip, tilt);
  /// true if it is still raised and touches both finger sides.
  bool still_held() {
    const Eigen::Isometry3d X_WO_end = objects_[held_].X_WO();
    const Eigen::Isometry3d X_GO_end = X_WG_.inverse() * X_WO_end;
    out_.lift_height = X_WO_end.translation().z() - start_[held_].z();
    out_.slip_mm = (X_GO_end.translation() - X_GO_closed_.translation()).norm() * 1000.0;
    out_.tilt_deg = angle_deg(X_GO_closed_.linear().transpose() * X_GO_end.linear());
    return out_.lift_height >= p_.success_min_rise && last_.single[held_] > 0 && last_.pair[held_] > 0;
  }

  const Scene& scene_;
  const GripperSpec& gripper_;
  const LiftProtocol& p_;
  const double dt_;  ///< s
  physics::World world_;
  const std::vector<physics::ObjectBody> objects_;
  const std::size_t n_;
  const Eigen::Isometry3d X_WG_grasp_;
  Eigen::Isometry3d X_WG_;  ///< the gripper's pose commanded in the last step
  GripperBodies gb_;
  btMotionState* palm_state_;
  const double hold_target_;  ///< y_G of an open finger's centre (m)
  std::optional<physics::FrozenUntilReached> frozen_;  ///< objects frozen until reached, if any
  std::vector<Eigen::Vector3d> start_;  ///< objects' initial positions (m, frame W)
  std::vector<double> max_disp_;        ///< objects' largest displacement so far (m)
  std::vector<char> taking_part_;       ///< per object: it touched the gripper or an object taking part
  const char* phase_ = "approach";      ///< the phase running
  Instability instability_;             ///< why the last unstable step was unstable
  std::array<double, 3> slide_{};       ///< slider positions = y_G of each finger's centre (m), after the last step
  Contacts last_;                       ///< contacts of the last step
  long steps_ = 0;
  btRigidBody* tug_body_ = nullptr;  ///< shake: the body tugged every step, if any
  Eigen::Vector3d tug_W_ = Eigen::Vector3d::Zero();  ///< shake: the tug force (N, frame W)
  std::size_t held_ = 0;                             ///< the held object, once closed
  Eigen::Isometry3d X_GO_closed_ = Eigen::Isometry3d::Identity();  ///< its pose in G at the end of closing
  LiftOutcome out_;
};

}  // namespace

LiftOutcome run_lift_trial(const Scene& scene, const SettledScene& settled, const GripperSpec& gripper,
                           const Grasp& grasp, const LiftProtocol& protocol, const TrialPerturbation* perturbation) {
  const auto wall_start = std::chrono::steady_clock::now();
  validate(scene, settled, gripper, grasp, protocol);
  const TrialPerturbation none;
  const TrialPerturbation& errors = perturbation ? *perturbation : none;
  auto run = [&](const LiftProtocol& p) {
    LiftTrial trial(scene, settled, gripper, grasp, p, errors);
    std::optional<LiftFailure> failure = trial.approach();
    if (!failure) failure = trial.close();
    if (!failure) failure = trial.lift_and_hold();
    if (!failure && p.shake_enabled) failure = trial.shake();
    return trial.finish(failure, wall_start);
  };
  LiftOutcome out = run(protocol);
  std::optional<Instability> first = out.instability;
  LiftProtocol refined = protocol;
  for (int k = 1; k <= protocol.refine_attempts && out.failure == LiftFailure::UnstableSimulation; ++k) {
    refined.time_step /= protocol.refine_step_divisor;
    refined.solver_iterations = std::max(refined.solver_iterations, protocol.refine_solver_iterations);
    out = run(refined);
    out.refinements = k;
    out.refined_from = first;
  }
  return out;
}

}  // namespace graspcell
