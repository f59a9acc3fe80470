#include "physics/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <Eigen/Eigenvalues>

#include "physics/mass_properties.hpp"
#include "shapes/convex.hpp"
#include "shapes/mesh.hpp"

namespace graspcell::physics {

namespace {

constexpr int kTakingPart = 1;  ///< btCollisionObject user index 3 of a body marked taking part

bool gripper_body(const void* proxy_client) {
  const auto* object = static_cast<const btCollisionObject*>(proxy_client);
  return is_gripper(static_cast<BodyKind>(object->getUserIndex2()));
}

bool marked_taking_part(const void* proxy_client) {
  return static_cast<const btCollisionObject*>(proxy_client)->getUserIndex3() == kTakingPart;
}

/// A palm or finger, or a body marked taking part in the grasp.
bool sat_body(const void* proxy_client) { return gripper_body(proxy_client) || marked_taking_part(proxy_client); }

/// The dispatcher's near callback with SAT switched on for pairs that hold a
/// palm or finger body, or a body marked taking part (btConvexConvexAlgorithm
/// reads the flag per call).
void sat_for_gripper_pairs(btBroadphasePair& pair, btCollisionDispatcher& dispatcher, const btDispatcherInfo& info) {
  if (sat_body(pair.m_pProxy0->m_clientObject) || sat_body(pair.m_pProxy1->m_clientObject)) {
    btDispatcherInfo sat = info;
    sat.m_enableSatConvex = true;
    btCollisionDispatcher::defaultNearCallback(pair, dispatcher, sat);
    return;
  }
  btCollisionDispatcher::defaultNearCallback(pair, dispatcher, info);
}

/// Bullet's convex-convex algorithm, with GJK/EPA behind SAT: when the SAT
/// pass (`m_enableSatConvex`: gripper pairs, and pairs of bodies taking part)
/// leaves the manifold empty but the two polyhedra penetrate, the pair gets
/// GJK/EPA's deepest point. Bullet's face clipping can return no point for a
/// pair that SAT itself found overlapping; a finger then sinks into a hull
/// unopposed until the clipping recovers, 10-25 mm deep (docs/physics.md,
/// "Narrow phase").
class SatWithFallback final : public btConvexConvexAlgorithm {
 public:
  using btConvexConvexAlgorithm::btConvexConvexAlgorithm;

  void processCollision(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b,
                        const btDispatcherInfo& info, btManifoldResult* out) override {
    btConvexConvexAlgorithm::processCollision(a, b, info, out);
    const btPersistentManifold* manifold = getManifold();
    if (!info.m_enableSatConvex || manifold == nullptr || manifold->getNumContacts() > 0) return;
    const auto* shape_a = static_cast<const btConvexShape*>(a->getCollisionShape());
    const auto* shape_b = static_cast<const btConvexShape*>(b->getCollisionShape());
    if (!polyhedral(shape_a) || !polyhedral(shape_b)) return;  // not the SAT path
    // A solver of its own (stateless): the base's m_pdSolver is private, and
    // the pool's element size leaves no room for a pointer here.
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver epa;
    btGjkPairDetector gjk(shape_a, shape_b, &simplex, &epa);
    btGjkPairDetector::ClosestPointInput input;
    input.m_transformA = a->getWorldTransform();
    input.m_transformB = b->getWorldTransform();
    btPointCollector closest;
    gjk.getClosestPoints(input, closest, nullptr);
    if (!closest.m_hasResult || !(closest.m_distance < 0)) return;
    out->addContactPoint(closest.m_normalOnBInWorld, closest.m_pointInWorld, closest.m_distance);
    out->refreshContactPoints();
  }

  struct CreateFunc final : btConvexConvexAlgorithm::CreateFunc {
    using btConvexConvexAlgorithm::CreateFunc::CreateFunc;
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper* a,
                                                   const btCollisionObjectWrapper* b) override {
      // The dispatcher's pool holds elements sized for Bullet's own algorithms.
      static_assert(sizeof(SatWithFallback) == sizeof(btConvexConvexAlgorithm));
      void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(SatWithFallback));
      return new (mem) SatWithFallback(ci.m_manifold, ci, a, b, m_pdSolver, m_numPerturbationIterations,
                                       m_minimumPointsPerturbationThreshold);
    }
  };

 private:
  static bool polyhedral(const btConvexShape* s) {
    return s->isPolyhedral() && static_cast<const btPolyhedralConvexShape*>(s)->getConvexPolyhedron() != nullptr;
  }
};

btDefaultCollisionConstructionInfo collision_construction_info(const WorldSettings& settings) {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = settings.collision_pool_size;
  info.m_defaultMaxCollisionAlgorithmPoolSize = settings.collision_pool_size;
  return info;
}

}  // namespace

World::World(const WorldSettings& settings)
    : settings_(settings),
      config_(std::make_unique<btDefaultCollisionConfiguration>(collision_construction_info(settings))),
      dispatcher_(std::make_unique<btCollisionDispatcher>(config_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      solver_(std::make_unique<btSequentialImpulseConstraintSolver>()),
      world_(std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                        config_.get())) {
  world_->setGravity(btVector3(0, 0, btScalar(-kGravity)));
  if (settings.gripper_sat) dispatcher_->setNearCallback(sat_for_gripper_pairs);
  if (settings.gripper_sat && settings.gripper_sat_fallback) {
    depth_solver_ = std::make_unique<btGjkEpaPenetrationDepthSolver>();
    sat_fallback_ = std::make_unique<SatWithFallback::CreateFunc>(depth_solver_.get());
    // Box-box pairs keep btBoxBoxCollisionAlgorithm, which is not SAT's clipping.
    for (const int x : {BOX_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE}) {
      dispatcher_->registerCollisionCreateFunc(x, CONVEX_HULL_SHAPE_PROXYTYPE, sat_fallback_.get());
      dispatcher_->registerCollisionCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, x, sat_fallback_.get());
    }
  }
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = settings.solver_iterations;
  info.m_erp = btScalar(settings.joint_erp);
  // Two friction directions per contact: decisive for force-limited grasps.
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
}

World::~World() {
  for (auto it = constraints_.rbegin(); it != constraints_.rend(); ++it) world_->removeConstraint(it->get());
  for (auto it = bodies_.rbegin(); it != bodies_.rend(); ++it) world_->removeRigidBody(it->get());
  constraints_.clear();
  bodies_.clear();
  motion_states_.clear();
  while (!shapes_.empty()) shapes_.pop_back();
}

btCollisionShape* World::own_shape(std::unique_ptr<btCollisionShape> shape) {
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

btRigidBody* World::add_body(btCollisionShape* shape, double mass, const btVector3& inertia, const btTransform& X_WC,
                             BodyKind kind, int index, double friction, bool kinematic) {
  motion_states_.push_back(std::make_unique<btDefaultMotionState>(X_WC));
  btRigidBody::btRigidBodyConstructionInfo ci(btScalar(mass), motion_states_.back().get(), shape, inertia);
  ci.m_friction = btScalar(friction);
  ci.m_restitution = 0;
  if (kind == BodyKind::Object) {
    ci.m_rollingFriction = btScalar(settings_.rolling_friction);
    ci.m_spinningFriction = btScalar(settings_.spinning_friction);
  }
  bodies_.push_back(std::make_unique<btRigidBody>(ci));
  btRigidBody* body = bodies_.back().get();
  body->setUserIndex(index);
  body->setUserIndex2(static_cast<int>(kind));
  if (kinematic) {
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  }
  if (kind == BodyKind::Object) {
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
  }
  if (mass > 0.0 || kinematic) body->setActivationState(DISABLE_DEACTIVATION);
  if (is_gripper(kind) && !settings_.gripper_rolling_friction) {
    // Bullet scales the two rolling axes of a contact by both bodies'
    // anisotropic rolling friction and skips an axis scaled to zero.
    body->setAnisotropicFriction(btVector3(0, 0, 0), btCollisionObject::CF_ANISOTROPIC_ROLLING_FRICTION);
  }
  world_->addRigidBody(body);
  return body;
}

btTypedConstraint* World::add_constraint(std::unique_ptr<btTypedConstraint> constraint,
                                         bool disable_linked_collisions) {
  constraints_.push_back(std::move(constraint));
  world_->addConstraint(constraints_.back().get(), disable_linked_collisions);
  return constraints_.back().get();
}

void World::step(double dt) { world_->stepSimulation(btScalar(dt), 0); }

btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }

btTransform to_bt(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  return btTransform(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
                     to_bt(Eigen::Vector3d(X.translation())));
}

Eigen::Vector3d to_eigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

Eigen::Isometry3d to_eigen(const btTransform& X) {
  const btQuaternion q = X.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  out.translation() = to_eigen(X.getOrigin());
  return out;
}

Eigen::Isometry3d ObjectBody::X_WO() const { return to_eigen(body->getWorldTransform()) * X_OC.inverse(); }

namespace {

/// A collision shape in its centre-of-mass frame C, with X_OC and the
/// principal inertia of the given mass (zero for static use).
struct BuiltShape {
  btCollisionShape* shape = nullptr;
  Eigen::Isometry3d X_OC = Eigen::Isometry3d::Identity();
  btVector3 inertia{0, 0, 0};
};

/// Convex pieces (frame O) as one hull or a btCompoundShape of hulls, in
/// the principal centre-of-mass frame C of `mp` (computed from geometry: not
/// calculatePrincipalAxisTransform, which takes child origins for centres).
BuiltShape build_pieces(World& world, const std::vector<ConvexPiece>& pieces, const MassProperties& mp, double mass) {
  const double margin = world.settings().margin;
  BuiltShape out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mp.I_Cm_O);
  Eigen::Matrix3d R_OC = eig.eigenvectors();
  if (R_OC.determinant() < 0) R_OC.col(2) = -R_OC.col(2);
  out.X_OC.linear() = R_OC;
  out.X_OC.translation() = mp.p_OoCm_O;
  const Eigen::Isometry3d X_CO = out.X_OC.inverse();
  std::vector<btCollisionShape*> hulls;
  for (const ConvexPiece& piece : pieces) {
    auto hull = std::make_unique<btConvexHullShape>();
    for (const Eigen::Vector3d& p_O : piece.points) hull->addPoint(to_bt(X_CO * p_O), false);
    hull->setMargin(btScalar(margin));
    hull->recalcLocalAabb();
    hull->initializePolyhedralFeatures();
    hulls.push_back(world.own_shape(std::move(hull)));
  }
  if (hulls.size() == 1) {
    out.shape = hulls.front();
  } else {
    auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(hulls.size()));
    for (btCollisionShape* h : hulls) compound->addChildShape(btTransform::getIdentity(), h);
    compound->setMargin(btScalar(margin));
    out.shape = world.own_shape(std::move(compound));
  }
  if (mass > 0.0) out.inertia = to_bt(eig.eigenvalues());
  return out;
}

/// A cylinder (axis z_O, centred at O) as a right prism of
/// settings().cylinder_sides sides: a hull with polyhedral features whose
/// cross-section has the circle's area, with the cylinder's exact inertia.
BuiltShape build_prism(World& world, const ShapeSpec& spec, double mass) {
  const int n = world.settings().cylinder_sides;
  // Circumradius of the regular n-gon of area pi r^2.
  const double r = spec.radius * std::sqrt(2.0 * M_PI / (n * std::sin(2.0 * M_PI / n)));
  auto hull = std::make_unique<btConvexHullShape>();
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    for (const double z : {-spec.height / 2, spec.height / 2})
      hull->addPoint(btVector3(btScalar(r * std::cos(a)), btScalar(r * std::sin(a)), btScalar(z)), false);
  }
  hull->setMargin(btScalar(world.settings().margin));
  hull->recalcLocalAabb();
  hull->initializePolyhedralFeatures();
  BuiltShape out;
  out.shape = world.own_shape(std::move(hull));
  if (mass > 0.0) {
    const double r2 = spec.radius * spec.radius;
    const double side = mass * (3.0 * r2 + spec.height * spec.height) / 12.0;
    out.inertia = btVector3(btScalar(side), btScalar(side), btScalar(mass * r2 / 2.0));
  }
  return out;
}

BuiltShape build_shape(World& world, const ShapeSpec& spec, double mass, const std::string& name) {
  const double margin = world.settings().margin;
  BuiltShape out;
  switch (spec.kind) {
    case ShapeKind::Box: {
      if (!(spec.size.minCoeff() > 0.0)) throw std::invalid_argument(name + ": box size must be > 0");
      auto box = std::make_unique<btBoxShape>(to_bt(spec.size / 2));
      box->setMargin(btScalar(margin));
      out.shape = world.own_shape(std::move(box));
      break;
    }
    case ShapeKind::Cylinder: {
      if (!(spec.radius > 0.0 && spec.height > 0.0)) throw std::invalid_argument(name + ": cylinder size must be > 0");
      if (world.settings().cylinder_sides > 0) return build_prism(world, spec, mass);
      auto cyl = std::make_unique<btCylinderShapeZ>(to_bt(Eigen::Vector3d(spec.radius, spec.radius, spec.height / 2)));
      cyl->setMargin(btScalar(margin));
      out.shape = world.own_shape(std::move(cyl));
      break;
    }
    case ShapeKind::Mesh: {
      if (spec.mesh.vertices.size() < 4) throw std::invalid_argument(name + ": mesh needs at least 4 vertices");
      if (!spec.pieces.empty()) {
        // Mass properties from the surface when it is closed, else from the pieces.
        const TriangleMesh& solid = mesh_open_edges(spec.mesh) == 0 ? spec.mesh : pieces_mesh(spec.pieces);
        return build_pieces(world, spec.pieces, mesh_mass_properties(solid, mass > 0.0 ? mass : 1.0), mass);
      }
      // Density = mass / volume; the hull is expressed in the principal
      // centre-of-mass frame C so Bullet's diagonal inertia is exact.
      const MassProperties mp = mesh_mass_properties(spec.mesh, mass > 0.0 ? mass : 1.0);
      return build_pieces(world, {ConvexPiece{spec.mesh.vertices}}, mp, mass);
    }
    case ShapeKind::Compound: {
      if (spec.pieces.empty()) throw std::invalid_argument(name + ": compound shape has no pieces");
      const MassProperties mp = mesh_mass_properties(pieces_mesh(spec.pieces), mass > 0.0 ? mass : 1.0);
      return build_pieces(world, spec.pieces, mp, mass);
    }
  }
  if (mass > 0.0) out.shape->calculateLocalInertia(btScalar(mass), out.inertia);
  return out;
}

}  // namespace

namespace {

/// The bag shell of object `index` (at X_WO) as its own body, sprung to the
/// object's body `b.body`; sets b.bag and b.X_OB.
void add_bag(World& world, const ObjectSpec& ob, double item_mass, int index, const Eigen::Isometry3d& X_WO,
             ObjectBody& b) {
  const BagSpec& bag = *ob.bag;
  const WorldSettings& ws = world.settings();
  if (bag.pieces.empty() || bag.shell.triangles.empty()) {
    throw std::invalid_argument("object " + ob.name + ": bag has no shell (build_bag was not run)");
  }
  if (!(bag.mass > 0.0)) throw std::invalid_argument("object " + ob.name + ": bag mass must be > 0");
  // A film's mass lies on its surface: inertia of the shell, not of a solid.
  const double inertial_mass = std::max(bag.mass, ws.bag_min_inertial_mass);
  const BuiltShape s = build_pieces(world, bag.pieces, surface_mass_properties(bag.shell, inertial_mass), inertial_mass);
  b.X_OB = s.X_OC;
  btRigidBody* shell = world.add_body(s.shape, inertial_mass, s.inertia, to_bt(X_WO * b.X_OB), BodyKind::Bag, index,
                                      bag.friction);
  shell->setFlags(shell->getFlags() | BT_DISABLE_WORLD_GRAVITY);
  shell->setGravity(btVector3(0, 0, btScalar(-kGravity * bag.mass / inertial_mass)));
  shell->setCollisionFlags(shell->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
  shell->setRollingFriction(btScalar(ws.rolling_friction));
  shell->setSpinningFriction(btScalar(ws.spinning_friction));
  shell->setContactStiffnessAndDamping(btScalar(ws.bag_contact_stiffness), btScalar(ws.bag_contact_damping));
  // Both constraint frames at the object's centre of mass, axes of its C.
  const btTransform frame_in_item = btTransform::getIdentity();
  const btTransform frame_in_shell = to_bt(b.X_OB.inverse() * b.X_OC);
  auto spring = std::make_unique<btGeneric6DofSpring2Constraint>(*b.body, *shell, frame_in_item, frame_in_shell);
  const btScalar lin = btScalar(ws.bag_travel), ang = btScalar(ws.bag_angular_travel);
  spring->setLinearLowerLimit(btVector3(-lin, -lin, -lin));
  spring->setLinearUpperLimit(btVector3(lin, lin, lin));
  spring->setAngularLowerLimit(btVector3(-ang, -ang, -ang));
  spring->setAngularUpperLimit(btVector3(ang, ang, ang));
  // The spring's natural frequency is set on the reduced mass (inertia) of
  // shell and item: a light item in a heavier shell is otherwise the side
  // that oscillates, and blows up at 240 Hz steps.
  const double shell_inertia = std::min({s.inertia.x(), s.inertia.y(), s.inertia.z()});
  const btVector3 item_inertia = b.body->getLocalInertia();
  auto reduced = [](double a, double c) { return a * c / (a + c); };
  for (int k = 0; k < 6; ++k) {
    const double m = k < 3 ? reduced(inertial_mass, item_mass)
                           : reduced(shell_inertia, static_cast<double>(item_inertia[k - 3]));  // kg, or kg m^2
    const double stiffness = ws.bag_spring_rate * m;
    const double damping = 2.0 * ws.bag_spring_damping_ratio * std::sqrt(stiffness * m);
    spring->enableSpring(k, true);
    // limitIfNeeded = false: Bullet otherwise silently softens springs on
    // light bodies.
    spring->setStiffness(k, btScalar(stiffness), false);
    spring->setDamping(k, btScalar(damping), false);
  }
  spring->setEquilibriumPoint();
  world.add_constraint(std::move(spring), true);
  b.bag = shell;
}

}  // namespace

std::vector<ObjectBody> add_scene(World& world, const Scene& scene, const std::vector<Eigen::Isometry3d>& X_WO,
                                  const std::vector<double>& mass_scale, const std::vector<double>& friction_scale) {
  const std::size_t n = scene.objects.size();
  if ((!X_WO.empty() && X_WO.size() != n) || (!mass_scale.empty() && mass_scale.size() != n) ||
      (!friction_scale.empty() && friction_scale.size() != n)) {
    throw std::invalid_argument("add_scene: " + std::to_string(X_WO.size()) + " poses, " +
                                std::to_string(mass_scale.size()) + " mass and " +
                                std::to_string(friction_scale.size()) + " friction scales for " + std::to_string(n) +
                                " objects");
  }
  const Platform& pf = scene.platform;
  auto slab = std::make_unique<btBoxShape>(
      to_bt(Eigen::Vector3d(pf.size.x() / 2, pf.size.y() / 2, pf.thickness / 2)));
  slab->setMargin(btScalar(world.settings().margin));
  btCollisionShape* slab_shape = world.own_shape(std::move(slab));
  btTransform X_WP = btTransform::getIdentity();
  X_WP.setOrigin(btVector3(0, 0, btScalar(-pf.thickness / 2)));
  world.add_body(slab_shape, 0.0, btVector3(0, 0, 0), X_WP, BodyKind::Platform, -1, pf.friction);

  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const ObstacleSpec& ob = scene.obstacles[i];
    const BuiltShape s = build_shape(world, ob.shape, 0.0, "obstacle " + ob.name);
    world.add_body(s.shape, 0.0, btVector3(0, 0, 0), to_bt(ob.X_WO * s.X_OC), BodyKind::Obstacle,
                   static_cast<int>(i), ob.friction);
  }

  std::vector<ObjectBody> objects;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectSpec& ob = scene.objects[i];
    const double mass = ob.mass * (mass_scale.empty() ? 1.0 : mass_scale[i]);
    const double friction = ob.friction * (friction_scale.empty() ? 1.0 : friction_scale[i]);
    if (!(mass > 0.0)) throw std::invalid_argument("object " + ob.name + ": mass must be > 0");
    if (!(friction >= 0.0)) throw std::invalid_argument("object " + ob.name + ": friction must be >= 0");
    const BuiltShape s = build_shape(world, ob.shape, mass, "object " + ob.name);
    const Eigen::Isometry3d& X = X_WO.empty() ? ob.X_WO : X_WO[i];
    ObjectBody b;
    b.mass = mass;
    b.X_OC = s.X_OC;
    b.body = world.add_body(s.shape, mass, s.inertia, to_bt(X * s.X_OC), BodyKind::Object, static_cast<int>(i),
                            friction);
    if (ob.bag) add_bag(world, ob, mass, static_cast<int>(i), X, b);
    objects.push_back(b);
  }
  return objects;
}

bool unstable(const btDiscreteDynamicsWorld& world, double max_speed, double max_angular_speed) {
  return runaway(world, max_speed, max_angular_speed, [](const btRigidBody&) { return true; }).has_value();
}

bool is_gripper(BodyKind k) { return k == BodyKind::Palm || k == BodyKind::SingleFinger || k == BodyKind::PairFinger; }

void mark_taking_part(btCollisionObject& body) { body.setUserIndex3(kTakingPart); }

FrozenUntilReached::FrozenUntilReached(const std::vector<ObjectBody>& objects, double wake_distance)
    : bodies_(objects.size()),
      boxes_(objects.size()),
      frozen_(objects.size(), 1),
      grow_(btScalar(wake_distance), btScalar(wake_distance), btScalar(wake_distance)) {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    Box& box = boxes_[i];
    box.lo = btVector3(BT_LARGE_FLOAT, BT_LARGE_FLOAT, BT_LARGE_FLOAT);
    box.hi = -box.lo;
    for (btRigidBody* b : {objects[i].body, objects[i].bag}) {
      if (b == nullptr) continue;
      btVector3 lo, hi;
      b->getCollisionShape()->getAabb(b->getWorldTransform(), lo, hi);
      box.lo.setMin(lo);
      box.hi.setMax(hi);
      bodies_[i].push_back(Held{b, btScalar(1) / b->getInvMass(), b->getLocalInertia()});
      b->setMassProps(0, btVector3(0, 0, 0));  // also sets CF_STATIC_OBJECT
      b->setCollisionFlags(b->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      b->updateInertiaTensor();
      b->setLinearVelocity(btVector3(0, 0, 0));
      b->setAngularVelocity(btVector3(0, 0, 0));
      b->forceActivationState(ISLAND_SLEEPING);
    }
  }
}

void FrozenUntilReached::release(std::size_t object) {
  frozen_[object] = 0;
  for (const Held& h : bodies_[object]) {
    btRigidBody* b = h.body;
    b->setCollisionFlags(b->getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT);
    b->setMassProps(h.mass, h.inertia);  // clears CF_STATIC_OBJECT
    b->updateInertiaTensor();
    b->setLinearVelocity(btVector3(0, 0, 0));
    b->setAngularVelocity(btVector3(0, 0, 0));
    b->setInterpolationWorldTransform(b->getWorldTransform());
    b->setInterpolationLinearVelocity(btVector3(0, 0, 0));
    b->setInterpolationAngularVelocity(btVector3(0, 0, 0));
    b->forceActivationState(DISABLE_DEACTIVATION);
  }
}

int FrozenUntilReached::wake_reached(const btDiscreteDynamicsWorld& world) {
  if (std::find(frozen_.begin(), frozen_.end(), 1) == frozen_.end()) return 0;
  moving_.clear();
  const btCollisionObjectArray& all = world.getCollisionObjectArray();
  for (int k = 0; k < all.size(); ++k) {
    const btCollisionObject* o = all[k];
    // Frozen bodies are asleep; the platform and obstacles static (the palm
    // is kinematic, and moves).
    if (!o->isActive() || (o->isStaticObject() && !o->isKinematicObject())) continue;
    Box box;
    o->getCollisionShape()->getAabb(o->getWorldTransform(), box.lo, box.hi);
    moving_.push_back(box);
  }
  return release_reached_by(moving_);
}

void FrozenUntilReached::release_within(const btVector3& lo, const btVector3& hi) {
  std::vector<Box> moving = {Box{lo, hi}};
  release_reached_by(moving);
}

void FrozenUntilReached::add_boxes(std::size_t object, std::vector<Box>& boxes) const {
  for (const Held& h : bodies_[object]) {
    Box box;
    h.body->getCollisionShape()->getAabb(h.body->getWorldTransform(), box.lo, box.hi);
    boxes.push_back(box);
  }
}

int FrozenUntilReached::release_reached_by(std::vector<Box>& moving) {
  auto reaches = [&](const Box& a, const Box& b) {
    const btVector3 lo = b.lo - grow_, hi = b.hi + grow_;
    return a.lo.x() <= hi.x() && lo.x() <= a.hi.x() && a.lo.y() <= hi.y() && lo.y() <= a.hi.y() &&
           a.lo.z() <= hi.z() && lo.z() <= a.hi.z();
  };
  int released = 0;
  for (bool more = true; more;) {
    more = false;
    for (std::size_t i = 0; i < frozen_.size(); ++i) {
      if (!frozen_[i]) continue;
      if (std::none_of(moving.begin(), moving.end(), [&](const Box& a) { return reaches(a, boxes_[i]); })) continue;
      release(i);
      add_boxes(i, moving);
      ++released;
      more = true;
    }
  }
  return released;
}

}  // namespace graspcell::physics
