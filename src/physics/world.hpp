#pragma once
/// Internal to graspcell_physics: the RAII Bullet world and the bodies built
/// from a Scene. Not part of the public API (tests may use it).
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/geometry.hpp"
#include "scene/scene.hpp"

namespace graspcell::physics {

/// Gravitational acceleration of every world, along -z_W (m/s^2).
inline constexpr double kGravity = 9.81;

/// Settings common to every world graspcell builds.
struct WorldSettings {
  int solver_iterations = 20;      ///< sequential-impulse iterations per step
  double joint_erp = 0.8;          ///< error reduction of joints (solverInfo.m_erp)
  double margin = 0.001;           ///< collision margin of every shape (m)
  double rolling_friction = 1e-4;  ///< objects' rolling friction (dimensionless)
  double spinning_friction = 0.003; ///< objects' spinning friction (m)
  /// false: no rolling-friction rows at contacts with palm or fingers (their
  /// spinning-friction row stays), by a zero anisotropic rolling friction.
  bool gripper_rolling_friction = true;
  /// Contact manifolds and collision algorithms preallocated per world (each
  /// pool); more fall back to the heap. Bullet's default, 4096, is ~4 MB that
  /// every fresh world page-faults in and unmaps again, which also makes
  /// concurrent trials contend in the kernel (docs/physics.md, "Measured").
  int collision_pool_size = 128;
  /// true: every pair with a palm or finger body goes through Bullet's SAT
  /// polyhedral narrow phase (the gripper's boxes carry polyhedral features);
  /// other pairs keep GJK/EPA. false: GJK/EPA everywhere, whose contact with a
  /// sliding box appears late and already millimetres deep (docs/physics.md,
  /// "Narrow phase").
  bool gripper_sat = true;
  /// With gripper_sat: a polyhedral pair whose SAT pass leaves its manifold
  /// empty (Bullet's face clipping can find no point for a pair SAT found
  /// overlapping) gets GJK/EPA's deepest point when GJK/EPA finds the two
  /// penetrating (docs/physics.md, "Narrow phase").
  bool gripper_sat_fallback = true;
  /// Collision margin of the palm and finger shapes (m), inside their
  /// envelope (rounded edges of this radius): GJK then resolves contacts up
  /// to this deep on the shapes' cores, without EPA (docs/physics.md, "Narrow phase").
  double gripper_margin = 0.001;
  /// > 0: cylinder objects are right prisms of this many sides (a convex
  /// hull with polyhedral features, of the cylinder's cross-section area and
  /// exact inertia), so the gripper's SAT narrow phase applies to them too;
  /// 0: Bullet's implicit btCylinderShape, which has no features and goes
  /// through GJK/EPA (docs/physics.md, "Narrow phase").
  int cylinder_sides = 0;
  // Plastic bags (docs/physics.md, "Plastic bags"): a rigid shell with
  // compliant contact, held to its item by a 6-DOF spring with small limits.
  double bag_contact_stiffness = 10000.0;  ///< N/m, shell contacts (the loose film taking up its gap)
  double bag_contact_damping = 50.0;       ///< N s/m, shell contacts
  /// 1/s^2: shell-item spring stiffness per unit reduced mass of shell and item
  /// (linear, N/m per kg) and per unit reduced inertia (angular, N m/rad per
  /// kg m^2). A fixed natural frequency (sqrt(2e4) = 141 rad/s, 22 Hz) keeps
  /// the pair stable at 240 Hz steps whatever their masses.
  double bag_spring_rate = 20000.0;
  /// kg: the shell is simulated with at least this inertial mass (its
  /// gravity scaled down so its weight stays bag.mass x g): a 5 g body between
  /// 50 g fingers and a heavy item is the sequential-impulse solver's worst case.
  double bag_min_inertial_mass = 0.05;
  double bag_spring_damping_ratio = 1.0;   ///< damping of the shell-item springs, fraction of critical
  double bag_travel = 0.003;               ///< m, shell-item translation limit, each axis (±)
  double bag_angular_travel = 0.05;        ///< rad, shell-item rotation limit, each axis (±)
};

/// What a body is, stored in btCollisionObject::getUserIndex2().
/// A Bag is the plastic-bag shell of the object whose index it carries in
/// getUserIndex().
enum class BodyKind : int { Platform = 1, Obstacle, Object, Palm, SingleFinger, PairFinger, Bag };

/// A Bullet dynamics world that owns everything added to it: configuration,
/// dispatcher, broadphase, solver, the world, and every shape, motion state,
/// body and constraint. Destruction removes constraints and bodies from the
/// world before anything is freed. Not copyable, not movable.
class World {
 public:
  explicit World(const WorldSettings& settings);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  btDiscreteDynamicsWorld& dynamics() { return *world_; }
  const WorldSettings& settings() const { return settings_; }

  /// Takes ownership of a shape (compound children too) and returns it.
  btCollisionShape* own_shape(std::unique_ptr<btCollisionShape> shape);

  /// Adds a rigid body with its centre-of-mass frame at X_WC. mass 0 makes it
  /// static; `kinematic` makes a mass-0 body kinematic. `inertia` is the
  /// principal inertia (kg m^2) in frame C.
  btRigidBody* add_body(btCollisionShape* shape, double mass, const btVector3& inertia, const btTransform& X_WC,
                        BodyKind kind, int index, double friction, bool kinematic = false);

  /// Adds a constraint and takes ownership of it.
  btTypedConstraint* add_constraint(std::unique_ptr<btTypedConstraint> constraint, bool disable_linked_collisions);

  /// One fixed step of dt seconds (stepSimulation(dt, 0)).
  void step(double dt);

 private:
  WorldSettings settings_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btConvexPenetrationDepthSolver> depth_solver_;         ///< for sat_fallback_
  std::unique_ptr<btCollisionAlgorithmCreateFunc> sat_fallback_;         ///< hull pairs' algorithm (gripper_sat_fallback)
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMotionState>> motion_states_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints_;
};

/// Conversions between Eigen (double) and Bullet (btScalar).
btVector3 to_bt(const Eigen::Vector3d& v);
btTransform to_bt(const Eigen::Isometry3d& X);
Eigen::Vector3d to_eigen(const btVector3& v);
Eigen::Isometry3d to_eigen(const btTransform& X);

/// A scene object as a body: the body's frame is C (centre of mass, principal
/// axes); X_OC maps it back to the object's frame O (X_WO = X_WC * X_OC^-1).
struct ObjectBody {
  btRigidBody* body = nullptr;
  double mass = 0.0;  ///< kg, as simulated: the scene's mass times the trial's scale
  Eigen::Isometry3d X_OC = Eigen::Isometry3d::Identity();
  btRigidBody* bag = nullptr;  ///< the object's bag shell (BodyKind::Bag), if it is bagged
  Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();  ///< the bag body's frame at rest, in O

  /// Current pose of frame O in world.
  Eigen::Isometry3d X_WO() const;
};

/// The static platform and obstacles, and every object at the pose X_WO[i]
/// (the scene's initial poses if X_WO is empty). Objects are dynamic with
/// CF_HAS_FRICTION_ANCHOR, no deactivation, restitution 0; friction
/// coefficients are the scene's per-surface values (Bullet multiplies the two
/// bodies' coefficients at a contact). A bagged object also gets its shell:
/// a dynamic compound of the bag's pieces (mass bag.mass spread over the
/// shell's surface, friction bag.friction, compliant contact) joined to the
/// object by a btGeneric6DofSpring2Constraint, shell-object collisions off.
/// Object i's mass and friction are scaled by mass_scale[i] and
/// friction_scale[i] (empty: 1; a perturbed trial's). Throws
/// std::invalid_argument on bad shapes (e.g. a mesh with non-positive volume)
/// or scale lists of the wrong size.
std::vector<ObjectBody> add_scene(World& world, const Scene& scene, const std::vector<Eigen::Isometry3d>& X_WO,
                                  const std::vector<double>& mass_scale = {},
                                  const std::vector<double>& friction_scale = {});

/// Scene objects held still until something awake reaches them: each object
/// (with its bag shell) is made kinematic, massless and asleep, so it costs
/// no solver rows and no narrowphase against the platform or other frozen
/// bodies. An object gets its mass back, for good, once the bounding box of
/// an awake body (the palm, a finger, a released object) comes within
/// `wake_distance` (m) of its own; released objects release the frozen ones
/// their boxes reach in turn, in the same call.
class FrozenUntilReached {
 public:
  FrozenUntilReached(const std::vector<ObjectBody>& objects, double wake_distance);
  /// Releases every frozen object whose bounding box comes within the wake
  /// distance of the world-frame box [lo, hi] (m), and those their boxes
  /// reach in turn (e.g. before the first step, around the gripper's path).
  void release_within(const btVector3& lo, const btVector3& hi);
  /// After a step: releases every frozen object an awake body has reached.
  /// Returns how many objects it released.
  int wake_reached(const btDiscreteDynamicsWorld& world);
  /// True while object `i` is still frozen.
  bool frozen(std::size_t i) const { return frozen_[i] != 0; }

 private:
  struct Held {
    btRigidBody* body;
    btScalar mass;      ///< kg
    btVector3 inertia;  ///< kg m^2, principal, frame C
  };
  struct Box {
    btVector3 lo, hi;  ///< world frame (m)
  };
  void release(std::size_t object);
  /// Releases, until none is left, the frozen objects that a box in `moving`
  /// reaches, adding each one's boxes to `moving`; returns how many.
  int release_reached_by(std::vector<Box>& moving);
  void add_boxes(std::size_t object, std::vector<Box>& boxes) const;
  std::vector<std::vector<Held>> bodies_;  ///< per object: the item, then its bag shell
  std::vector<Box> boxes_;                 ///< per object: bounds of its bodies where frozen
  std::vector<Box> moving_;                ///< wake_reached's awake boxes, kept to reuse its storage
  std::vector<char> frozen_;
  btVector3 grow_;                         ///< the wake distance along each axis (m)
};

/// True for the palm and the fingers.
bool is_gripper(BodyKind kind);

/// Marks `body` as taking part in the grasp: with gripper_sat, its pairs go
/// through the SAT narrow phase as the gripper's do (a lift trial marks the
/// objects it watches for instability; docs/physics.md, "Narrow phase").
void mark_taking_part(btCollisionObject& body);

/// A body past the stability limits: which, and how.
struct Runaway {
  const btRigidBody* body = nullptr;
  bool finite = true;          ///< false: its pose or velocity is not finite
  double speed = 0.0;          ///< m/s
  double angular_speed = 0.0;  ///< rad/s
};

/// The first dynamic body, in the world's order, whose state is non-finite or
/// faster than the limits (m/s, rad/s) and for which `watched(body)` holds;
/// nullopt if none.
template <typename Watched>
std::optional<Runaway> runaway(const btDiscreteDynamicsWorld& world, double max_speed, double max_angular_speed,
                               Watched watched) {
  const btCollisionObjectArray& all = world.getCollisionObjectArray();
  for (int i = 0; i < all.size(); ++i) {
    const btRigidBody* body = btRigidBody::upcast(all[i]);
    if (body == nullptr || body->isStaticObject() || !watched(*body)) continue;
    const btTransform& X = body->getWorldTransform();
    const btVector3 v = body->getLinearVelocity();
    const btVector3 w = body->getAngularVelocity();
    const btMatrix3x3& R = X.getBasis();
    bool finite = std::isfinite(X.getOrigin().length2()) && std::isfinite(v.length2()) && std::isfinite(w.length2());
    for (int r = 0; r < 3; ++r) finite = finite && std::isfinite(R[r].length2());
    const double speed = v.length(), angular = w.length();
    if (!finite || speed > max_speed || angular > max_angular_speed) return Runaway{body, finite, speed, angular};
  }
  return std::nullopt;
}

/// True if any dynamic body's state is non-finite or faster than the limits
/// (m/s, rad/s).
bool unstable(const btDiscreteDynamicsWorld& world, double max_speed, double max_angular_speed);

}  // namespace graspcell::physics
