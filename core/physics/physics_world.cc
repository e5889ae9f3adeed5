#include "core/physics/physics_world.h"

#include <cmath>

#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include "core/geometry/convex_polyhedron.h"
#include "core/physics/ring_hull_shape.h"

namespace pilesafe {

struct PhysicsWorld::Impl {
  PhysicsOptions options;
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<Eigen::Vector3d> p_BoCm_B;  // from the shape's frame origin to the body's centre of mass
  std::vector<bool> present, movable;

  ~Impl() {
    for (auto& body : bodies) {
      if (body && body->isInWorld()) world.removeRigidBody(body.get());
    }
  }
};

namespace {

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d FromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

PhysicsWorld::PhysicsWorld(const std::vector<SceneObject>& objects, const PhysicsOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->world.setGravity(btVector3(0, 0, -9.81));
  impl_->world.getSolverInfo().m_numIterations = options.solver_iterations;
  // Split impulse for every penetration (Bullet's default starts at 4 cm): positions are
  // corrected without adding energy, so resting penetration stays well below a millimetre.
  impl_->world.getSolverInfo().m_splitImpulse = true;
  impl_->world.getSolverInfo().m_splitImpulsePenetrationThreshold = -1e-5;
  if (options.two_friction_directions) impl_->world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  for (const auto& object : objects) Add(object);
}

PhysicsWorld::~PhysicsWorld() = default;

int PhysicsWorld::Add(const SceneObject& object) {
  Impl& s = *impl_;
  const double margin = s.options.margin;
  std::unique_ptr<btCollisionShape> shape;
  Eigen::Vector3d centre_B = Eigen::Vector3d::Zero();
  double volume = 0.0;
  if (const auto* box = std::get_if<Box>(&object.shape)) {
    shape = std::make_unique<btBoxShape>(ToBt(box->size / 2.0));  // margin inside the box
    shape->setMargin(std::min(margin, box->size.minCoeff() / 4.0));
    volume = box->size.prod();
  } else if (!std::holds_alternative<Convex>(object.shape)) {  // a cylinder or a barrel
    const auto local = ConvexPolyhedron::FromShape(object.shape, Pose{});
    volume = local.volume();  // its centre of mass is its frame's origin by symmetry: centre_B stays 0
    std::vector<RingHullShape::Ring> rings;
    int segments = 0;
    if (const auto* cylinder = std::get_if<Cylinder>(&object.shape)) {
      segments = cylinder->segments;
      rings = {{cylinder->radius, -cylinder->height / 2}, {cylinder->radius, cylinder->height / 2}};
    } else {
      const auto& barrel = std::get<Barrel>(object.shape);
      segments = barrel.segments;
      rings = {
          {barrel.end_radius, -barrel.height / 2}, {barrel.mid_radius, 0.0}, {barrel.end_radius, barrel.height / 2}};
    }
    shape = std::make_unique<RingHullShape>(rings, segments, margin, ToBt(InertiaDiagonalPerKg(local, centre_B)));
  } else {
    const auto local = ConvexPolyhedron::FromShape(object.shape, Pose{});
    centre_B = local.centroid();
    volume = local.volume();
    std::vector<Eigen::Vector3d> points;
    for (const auto& v : local.vertices()) points.push_back(v - centre_B);
    btConvexHullComputer shrunk;
    // shrinkClamp caps the shrink at that fraction of the distance from the centre to the
    // nearest face, so that a thin shape keeps a core.
    shrunk.compute(points.front().data(), sizeof(Eigen::Vector3d), static_cast<int>(points.size()), margin, 0.25);
    auto hull = std::make_unique<btConvexHullShape>();
    for (int i = 0; i < shrunk.vertices.size(); ++i) hull->addPoint(shrunk.vertices[i], false);
    hull->setMargin(margin);
    hull->recalcLocalAabb();
    shape = std::move(hull);
  }
  const bool movable = !object.is_static;
  const double mass = movable ? object.mass.value_or(s.options.density * volume) : 0.0;
  btVector3 inertia(0, 0, 0);
  if (movable) shape->calculateLocalInertia(mass, inertia);

  const Eigen::Isometry3d X_WB = object.pose.ToIsometry();
  btTransform X_WCm;
  X_WCm.setOrigin(ToBt(X_WB * centre_B));
  const Eigen::Quaterniond& q = object.pose.q_WB;
  X_WCm.setRotation(btQuaternion(q.x(), q.y(), q.z(), q.w()));
  auto motion = std::make_unique<btDefaultMotionState>(X_WCm);
  btRigidBody::btRigidBodyConstructionInfo info(mass, motion.get(), shape.get(), inertia);
  info.m_friction = std::sqrt(object.friction.value_or(s.options.friction));
  info.m_rollingFriction = 0.0;
  info.m_restitution = 0.0;
  info.m_linearDamping = s.options.linear_damping;
  info.m_angularDamping = s.options.angular_damping;
  info.m_linearSleepingThreshold = 0.05;
  info.m_angularSleepingThreshold = 0.2;
  auto body = std::make_unique<btRigidBody>(info);
  if (movable && !s.options.allow_sleep) body->setActivationState(DISABLE_DEACTIVATION);
  s.world.addRigidBody(body.get());

  s.shapes.push_back(std::move(shape));
  s.motion_states.push_back(std::move(motion));
  s.bodies.push_back(std::move(body));
  s.p_BoCm_B.push_back(centre_B);
  s.present.push_back(true);
  s.movable.push_back(movable);
  return static_cast<int>(s.bodies.size()) - 1;
}

void PhysicsWorld::Remove(int i) {
  if (!impl_->present[i]) return;
  impl_->world.removeRigidBody(impl_->bodies[i].get());
  impl_->present[i] = false;
  for (size_t k = 0; k < impl_->bodies.size(); ++k) {
    if (impl_->present[k] && impl_->movable[k]) impl_->bodies[k]->activate(true);
  }
}

void PhysicsWorld::Step(double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / impl_->options.time_step));
  for (int k = 0; k < steps; ++k) impl_->world.stepSimulation(impl_->options.time_step, 0, impl_->options.time_step);
}

Pose PhysicsWorld::pose(int i) const {
  const btTransform& X_WCm = impl_->bodies[i]->getWorldTransform();
  const btQuaternion r = X_WCm.getRotation();
  Pose pose;
  pose.q_WB = Eigen::Quaterniond(r.w(), r.x(), r.y(), r.z()).normalized();
  pose.p_WB = FromBt(X_WCm.getOrigin()) - pose.q_WB * impl_->p_BoCm_B[i];
  return pose;
}

void PhysicsWorld::Place(int i, const Pose& pose) {
  btRigidBody& body = *impl_->bodies[i];
  btTransform X_WCm;
  X_WCm.setOrigin(ToBt(pose.ToIsometry() * impl_->p_BoCm_B[i]));
  X_WCm.setRotation(btQuaternion(pose.q_WB.x(), pose.q_WB.y(), pose.q_WB.z(), pose.q_WB.w()));
  body.setWorldTransform(X_WCm);
  body.getMotionState()->setWorldTransform(X_WCm);
  body.setLinearVelocity(btVector3(0, 0, 0));
  body.setAngularVelocity(btVector3(0, 0, 0));
}

double PhysicsWorld::linear_speed(int i) const { return impl_->bodies[i]->getLinearVelocity().length(); }
double PhysicsWorld::angular_speed(int i) const { return impl_->bodies[i]->getAngularVelocity().length(); }
void PhysicsWorld::SetDamping(double linear, double angular) {
  for (auto& body : impl_->bodies) body->setDamping(linear, angular);
}

int PhysicsWorld::size() const { return static_cast<int>(impl_->bodies.size()); }
bool PhysicsWorld::present(int i) const { return impl_->present[i]; }

Eigen::AlignedBox3d PhysicsWorld::bounding_box(int i) const {
  btVector3 lo, hi;
  impl_->bodies[i]->getAabb(lo, hi);
  return Eigen::AlignedBox3d(FromBt(lo), FromBt(hi));
}

bool PhysicsWorld::Settle(double max_seconds, const SettleCriteria& criteria) {
  // Sleeping bodies report zero velocity.
  const double dt = impl_->options.time_step;
  const int quiet_steps_needed = static_cast<int>(std::lround(0.25 / dt));
  int quiet = 0;
  for (double t = 0.0; t < max_seconds; t += dt) {
    impl_->world.stepSimulation(dt, 0, dt);
    bool calm = true;
    for (int i = 0; i < size() && calm; ++i) {
      if (!impl_->present[i] || !impl_->movable[i]) continue;
      if (!criteria.region.isEmpty() &&
          !criteria.region.contains(FromBt(impl_->bodies[i]->getCenterOfMassPosition()))) {
        continue;
      }
      calm = linear_speed(i) < criteria.max_linear && angular_speed(i) < criteria.max_angular;
    }
    quiet = calm ? quiet + 1 : 0;
    if (quiet >= quiet_steps_needed) return true;
  }
  return false;
}

// Σ over the tetrahedra (centre, a, b, c) of a fan of each face: ∫ r rᵀ dV = V/20 (Σ vᵢvᵢᵀ + (Σ vᵢ)(Σ vᵢ)ᵀ).
Eigen::Vector3d InertiaDiagonalPerKg(const ConvexPolyhedron& polyhedron, const Eigen::Vector3d& centre) {
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();
  double volume = 0.0;
  for (const auto& face : polyhedron.faces()) {
    const Eigen::Vector3d a = polyhedron.vertices()[face.loop[0]] - centre;
    for (size_t i = 1; i + 1 < face.loop.size(); ++i) {
      const Eigen::Vector3d b = polyhedron.vertices()[face.loop[i]] - centre;
      const Eigen::Vector3d c = polyhedron.vertices()[face.loop[i + 1]] - centre;
      const double v = a.dot(b.cross(c)) / 6.0;
      const Eigen::Vector3d sum = a + b + c;
      second_moment += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
      volume += v;
    }
  }
  second_moment /= volume;
  return Eigen::Vector3d::Constant(second_moment.trace()) - second_moment.diagonal();
}

bool SettleDamped(PhysicsWorld& world, double max_seconds, const PhysicsOptions& physics,
                  const SettleCriteria& criteria) {
  if (world.Settle(max_seconds / 2, criteria)) return true;
  world.SetDamping(0.9, 0.9);
  const bool settled = world.Settle(max_seconds / 2, criteria);
  world.SetDamping(physics.linear_damping, physics.angular_damping);
  return settled;
}

}  // namespace pilesafe
