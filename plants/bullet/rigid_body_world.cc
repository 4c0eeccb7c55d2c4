#include "plants/bullet/rigid_body_world.h"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <set>

#include "framework/check.h"
#include "plants/bullet/bullet_internal.h"

namespace handsim {

using bullet_internal::FromBt;
using bullet_internal::ToBt;

void ValidateRigidBodyWorldSpec(const RigidBodyWorldSpec& spec, const std::string& owner) {
  if (spec.bodies.empty()) throw DiagramError(owner + ": the world has no bodies");
  HANDSIM_THROW_UNLESS(
      std::isfinite(spec.period) && spec.period > 0, owner,
      "period = " + FormatNumber(spec.period) + " s is not allowed: it must be > 0");
  if (spec.solver_iterations < 1) throw DiagramError(owner + ": solver_iterations must be >= 1");
  if (!spec.gravity.allFinite()) throw DiagramError(owner + ": gravity must be finite");
  std::set<std::string> names;
  for (const RigidBodySpec& body : spec.bodies) {
    const std::string who = owner + " body '" + body.name + "'";
    if (body.name.empty()) throw DiagramError(owner + ": a body has no name");
    if (!names.insert(body.name).second)
      throw DiagramError(owner + ": two bodies are called '" + body.name + "'");
    HANDSIM_THROW_UNLESS(std::isfinite(body.mass) && body.mass >= 0, who,
                         "mass = " + FormatNumber(body.mass) +
                             " kg is not allowed: it must be >= 0 (0 for a fixed body)");
    if (!body.inertia.allFinite() || (body.inertia.array() < 0).any())
      throw DiagramError(who + ": inertia must be finite and >= 0");
    if (!(body.friction >= 0) || !(body.restitution >= 0) || !std::isfinite(body.friction) ||
        !std::isfinite(body.restitution))
      throw DiagramError(who + ": friction and restitution must be finite and >= 0");
    if (!body.pose.position.allFinite() || !(std::abs(body.pose.orientation.norm() - 1) < 1e-9) ||
        !body.linear_velocity.allFinite() || !body.angular_velocity.allFinite())
      throw DiagramError(who + ": needs a finite pose with a unit quaternion and finite velocity");
    ValidateShape(body.shape, who);
  }
}

struct RigidBodyWorldState::Impl {
  std::shared_ptr<const RigidBodyWorldSpec> spec;
  // Declared in the order they must be built; destroyed in reverse (world before its parts).
  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btSimpleBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::vector<bullet_internal::BodyShapes> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<Eigen::Matrix<double, 6, 1>> contact;
  std::vector<btVector3> centre_before_step;
  long steps = 0;

  explicit Impl(std::shared_ptr<const RigidBodyWorldSpec> s) : spec(std::move(s)) {
    const int n = static_cast<int>(spec->bodies.size());
    configuration = std::make_unique<btDefaultCollisionConfiguration>();
    // Manifolds start empty every step, so each collision must give its full set of points at
    // once: perturbed re-runs add points for curved and hull shapes.
    configuration->setConvexConvexMultipointIterations(3, 3);
    configuration->setPlaneConvexMultipointIterations(3, 3);
    dispatcher = std::make_unique<btCollisionDispatcher>(configuration.get());
    broadphase = std::make_unique<btSimpleBroadphase>(n + 1);
    solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    world = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                      solver.get(), configuration.get());
    world->setGravity(ToBt(spec->gravity));
    world->getSolverInfo().m_numIterations = spec->solver_iterations;
    contact.assign(n, Eigen::Matrix<double, 6, 1>::Zero());
    centre_before_step.assign(n, btVector3(0, 0, 0));
    for (int i = 0; i < n; ++i) {
      const RigidBodySpec& b = spec->bodies[i];
      shapes.push_back(bullet_internal::MakeBodyShapes(b.shape));
      btCollisionShape* shape = shapes.back().root();
      btVector3 inertia = ToBt(b.inertia);
      if (b.mass > 0 && b.inertia.isZero(0)) shape->calculateLocalInertia(b.mass, inertia);
      btRigidBody::btRigidBodyConstructionInfo info(b.mass, nullptr, shape, inertia);
      info.m_startWorldTransform = ToBt(b.pose);
      info.m_friction = b.friction;
      info.m_restitution = b.restitution;
      auto body = std::make_unique<btRigidBody>(info);
      body->setUserIndex(i);
      body->setActivationState(DISABLE_DEACTIVATION);  // sleeping would be hidden state
      if (b.mass > 0) {
        body->setLinearVelocity(ToBt(b.linear_velocity));
        body->setAngularVelocity(ToBt(b.angular_velocity));
      }
      world->addRigidBody(body.get());
      bodies.push_back(std::move(body));
    }
  }

  ~Impl() {
    if (!world) return;
    for (auto& body : bodies) world->removeRigidBody(body.get());
  }

  // Copies what a step depends on: each body's pose and velocities, and the last results.
  void CopyStateFrom(const Impl& other) {
    for (size_t i = 0; i < bodies.size(); ++i) {
      const btRigidBody& from = *other.bodies[i];
      btRigidBody& to = *bodies[i];
      to.setLinearVelocity(from.getLinearVelocity());
      to.setAngularVelocity(from.getAngularVelocity());
      to.setCenterOfMassTransform(from.getCenterOfMassTransform());
    }
    contact = other.contact;
    steps = other.steps;
  }

  // Removes every cache a step could carry over, and rebuilds each body's derived state from its
  // pose and velocity with the same calls in every copy.
  void ResetCaches() {
    btOverlappingPairCache* pairs = broadphase->getOverlappingPairCache();
    for (auto& body : bodies)
      pairs->removeOverlappingPairsContainingProxy(body->getBroadphaseHandle(), dispatcher.get());
    solver->reset();
    for (auto& body : bodies) {
      if (body->isStaticObject()) continue;
      const btVector3 v = body->getLinearVelocity(), w = body->getAngularVelocity();
      const btTransform t = body->getCenterOfMassTransform();
      body->setLinearVelocity(v);
      body->setAngularVelocity(w);
      body->setCenterOfMassTransform(t);
      body->clearForces();
    }
  }

  void CollectContacts(double dt) {
    for (auto& c : contact) c.setZero();
    const int manifolds = dispatcher->getNumManifolds();
    for (int m = 0; m < manifolds; ++m) {
      const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
      const int a = manifold->getBody0()->getUserIndex();
      const int b = manifold->getBody1()->getUserIndex();
      for (int k = 0; k < manifold->getNumContacts(); ++k) {
        const btManifoldPoint& p = manifold->getContactPoint(k);
        // Body a receives +impulse along the normal (which points from b to a) and friction.
        const btVector3 impulse = p.m_normalWorldOnB * p.m_appliedImpulse +
                                  p.m_lateralFrictionDir1 * p.m_appliedImpulseLateral1 +
                                  p.m_lateralFrictionDir2 * p.m_appliedImpulseLateral2;
        const btVector3 force = impulse / dt;
        const btVector3 moment_a = (p.getPositionWorldOnA() - centre_before_step[a]).cross(force);
        const btVector3 moment_b = (p.getPositionWorldOnB() - centre_before_step[b]).cross(-force);
        contact[a].head<3>() += FromBt(force);
        contact[a].tail<3>() += FromBt(moment_a);
        contact[b].head<3>() -= FromBt(force);
        contact[b].tail<3>() += FromBt(moment_b);
      }
    }
  }

  void Step(const double* forces, const Eigen::Vector3d& gravity, double dt) {
    ResetCaches();
    world->setGravity(ToBt(gravity));
    for (size_t i = 0; i < bodies.size(); ++i) {
      btRigidBody& body = *bodies[i];
      centre_before_step[i] = body.getCenterOfMassPosition();
      if (body.isStaticObject()) continue;
      const double* f = forces + 6 * i;
      body.applyCentralForce(btVector3(f[0], f[1], f[2]));
      body.applyTorque(btVector3(f[3], f[4], f[5]));
    }
    // maxSubSteps = 0: exactly one step of dt, no accumulated fractional time.
    world->stepSimulation(dt, 0, dt);
    CollectContacts(dt);
    ++steps;
  }
};

RigidBodyWorldState::RigidBodyWorldState(std::shared_ptr<const RigidBodyWorldSpec> spec) {
  ValidateRigidBodyWorldSpec(*spec, "RigidBodyWorldState");
  impl_ = std::make_unique<Impl>(std::move(spec));
}

RigidBodyWorldState::RigidBodyWorldState(const RigidBodyWorldState& other)
    : impl_(std::make_unique<Impl>(other.impl_->spec)) {
  impl_->CopyStateFrom(*other.impl_);
}

RigidBodyWorldState& RigidBodyWorldState::operator=(const RigidBodyWorldState& other) {
  if (this == &other) return *this;
  // The same spec means the same bodies in the same order: copying the state is enough.
  if (impl_ && other.impl_ && impl_->spec == other.impl_->spec) {
    impl_->CopyStateFrom(*other.impl_);
  } else {
    RigidBodyWorldState copy(other);
    std::swap(impl_, copy.impl_);
  }
  return *this;
}

RigidBodyWorldState::RigidBodyWorldState(RigidBodyWorldState&& other) noexcept = default;
RigidBodyWorldState& RigidBodyWorldState::operator=(RigidBodyWorldState&& other) noexcept = default;
RigidBodyWorldState::~RigidBodyWorldState() = default;

const RigidBodyWorldSpec& RigidBodyWorldState::spec() const { return *impl_->spec; }
int RigidBodyWorldState::num_bodies() const { return static_cast<int>(impl_->bodies.size()); }
long RigidBodyWorldState::steps() const { return impl_->steps; }

void RigidBodyWorldState::Step(const double* forces, const Eigen::Vector3d& gravity, double dt) {
  impl_->Step(forces, gravity, dt);
}

Pose RigidBodyWorldState::pose(int body) const {
  return bullet_internal::FromBt(impl_->bodies.at(body)->getCenterOfMassTransform());
}

Eigen::Vector3d RigidBodyWorldState::linear_velocity(int body) const {
  return FromBt(impl_->bodies.at(body)->getLinearVelocity());
}

Eigen::Vector3d RigidBodyWorldState::angular_velocity(int body) const {
  return FromBt(impl_->bodies.at(body)->getAngularVelocity());
}

void RigidBodyWorldState::SetBodyState(int body, const Pose& pose,
                                       const Eigen::Vector3d& linear_velocity,
                                       const Eigen::Vector3d& angular_velocity) {
  btRigidBody& b = *impl_->bodies.at(body);
  if (b.isStaticObject())
    throw DiagramError("RigidBodyWorldState: body '" + spec().bodies[body].name + "' is fixed");
  b.setLinearVelocity(ToBt(linear_velocity));
  b.setAngularVelocity(ToBt(angular_velocity));
  b.setCenterOfMassTransform(ToBt(pose));
}

Eigen::Matrix<double, 6, 1> RigidBodyWorldState::contact_wrench(int body) const {
  return impl_->contact.at(body);
}

BulletRigidBodyWorld::BulletRigidBodyWorld(RigidBodyWorldSpec spec) {
  ValidateRigidBodyWorldSpec(spec, "BulletRigidBodyWorld");
  spec_ = std::make_shared<const RigidBodyWorldSpec>(std::move(spec));
  const int n = num_bodies();
  DeclareVectorInputPort("forces", 6 * n);
  DeclareVectorOutputPort("poses", 7 * n, &BulletRigidBodyWorld::CalcPoses, DependsOn::NoInputs());
  DeclareVectorOutputPort("velocities", 6 * n, &BulletRigidBodyWorld::CalcVelocities,
                          DependsOn::NoInputs());
  DeclareVectorOutputPort("contact_wrenches", 6 * n, &BulletRigidBodyWorld::CalcContactWrenches,
                          DependsOn::NoInputs());
  gravity_ = DeclareNumericParameter(ParameterSpec{"gravity", Vector(spec_->gravity), "m/s^2", -1e3,
                                                   1e3, "gravitational acceleration"});
  world_ = DeclareAbstractState(RigidBodyWorldState(spec_));
  DeclarePeriodicUnrestrictedUpdateEvent(spec_->period, 0.0, &BulletRigidBodyWorld::Step);
}

const RigidBodyWorldState& BulletRigidBodyWorld::GetWorld(const Context& context) const {
  return context.get_abstract_state<RigidBodyWorldState>(world_);
}

RigidBodyWorldState& BulletRigidBodyWorld::GetMutableWorld(Context* context) const {
  return context->get_mutable_abstract_state<RigidBodyWorldState>(world_);
}

void BulletRigidBodyWorld::Step(const Context& context, State* state) const {
  const ConstVectorView forces = EvalVectorInput(context, InputPortIndex{0});
  const ConstVectorView g = context.get_numeric_parameter(gravity_);
  const Eigen::Vector3d gravity(g[0], g[1], g[2]);
  // The input view stays valid: taking the state for writing only marks the caches stale.
  state->get_mutable_abstract_state<RigidBodyWorldState>(world_).Step(forces.data(), gravity,
                                                                      spec_->period);
}

void BulletRigidBodyWorld::CalcPoses(const Context& context, VectorView y) const {
  const RigidBodyWorldState& world = GetWorld(context);
  for (int i = 0; i < num_bodies(); ++i) PoseToVector(world.pose(i), y.data() + 7 * i);
}

void BulletRigidBodyWorld::CalcVelocities(const Context& context, VectorView y) const {
  const RigidBodyWorldState& world = GetWorld(context);
  for (int i = 0; i < num_bodies(); ++i) {
    y.segment<3>(6 * i) = world.linear_velocity(i);
    y.segment<3>(6 * i + 3) = world.angular_velocity(i);
  }
}

void BulletRigidBodyWorld::CalcContactWrenches(const Context& context, VectorView y) const {
  const RigidBodyWorldState& world = GetWorld(context);
  for (int i = 0; i < num_bodies(); ++i) y.segment<6>(6 * i) = world.contact_wrench(i);
}

}  // namespace handsim
