// The discrete-time Bullet rigid-body world: free fall against the exact sum of its
// semi-implicit Euler steps, momentum through a collision of two free bodies, a resting box's
// contact force against m g, bit-identical continuation of a cloned context, and refused specs.
#include <catch2/catch.hpp>
#include <cmath>

#include "framework/simulator.h"
#include "plants/bullet/rigid_body_world.h"

using namespace handsim;

namespace {

RigidBodySpec Ground() {
  RigidBodySpec ground;
  ground.name = "ground";
  ground.shape = Shape::Box(Eigen::Vector3d(2, 2, 0.5));
  ground.mass = 0;
  ground.pose.position = Eigen::Vector3d(0, 0, -0.5);  // top face at z = 0
  return ground;
}

RigidBodySpec Body(std::string name, Shape shape, double mass, const Eigen::Vector3d& position,
                   const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero()) {
  RigidBodySpec body;
  body.name = std::move(name);
  body.shape = std::move(shape);
  body.mass = mass;
  body.pose.position = position;
  body.linear_velocity = velocity;
  return body;
}

Vector Outputs(const BulletRigidBodyWorld& world, const Context& context) {
  const Vector poses = world.get_output_port("poses").Eval(context);
  const Vector velocities = world.get_output_port("velocities").Eval(context);
  const Vector contacts = world.get_output_port("contact_wrenches").Eval(context);
  Vector all(poses.size() + velocities.size() + contacts.size());
  all << poses, velocities, contacts;
  return all;
}

}  // namespace

TEST_CASE("a falling sphere follows the exact sum of its semi-implicit Euler steps") {
  RigidBodyWorldSpec spec;
  spec.bodies = {Ground(), Body("ball", Shape::Sphere(0.1), 2.0, Eigen::Vector3d(0, 0, 1.0))};
  spec.period = 1e-3;
  BulletRigidBodyWorld world(spec);
  auto context = world.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(12));
  Simulator sim(world, std::move(context));
  sim.AdvanceTo(0.2);  // 200 steps, at t = 0, 1 ms, ..., 199 ms
  // v_n = -g n dt, z_n = z_0 - g dt^2 n (n + 1) / 2.
  const double g = 9.81, dt = 1e-3, n = 200;
  const ConstVectorView poses = world.get_output_port("poses").Eval(sim.get_context());
  const ConstVectorView velocities = world.get_output_port("velocities").Eval(sim.get_context());
  CHECK(world.GetWorld(sim.get_context()).steps() == 200);
  CHECK(poses[7 + 2] == Approx(1.0 - g * dt * dt * n * (n + 1) / 2).epsilon(1e-12));
  CHECK(velocities[6 + 2] == Approx(-g * dt * n).epsilon(1e-12));
  CHECK(poses[2] == -0.5);  // the ground stays
}

TEST_CASE("a free two-body collision conserves linear and angular momentum") {
  RigidBodyWorldSpec spec;
  spec.gravity = Eigen::Vector3d::Zero();
  spec.bodies = {
      Body("a", Shape::Sphere(0.1), 1.0, Eigen::Vector3d(-0.5, 0.03, 0), Eigen::Vector3d(2, 0, 0)),
      Body("b", Shape::Box(Eigen::Vector3d(0.1, 0.15, 0.1)), 3.0, Eigen::Vector3d(0.5, 0, 0.02),
           Eigen::Vector3d(-0.5, 0.1, 0))};
  spec.bodies[0].restitution = 0.8;
  spec.bodies[1].restitution = 0.8;
  spec.bodies[1].angular_velocity = Eigen::Vector3d(0, 0, 1);
  BulletRigidBodyWorld world(spec);
  auto context = world.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(12));
  Simulator sim(world, std::move(context));
  const auto momentum = [&](Eigen::Vector3d* linear, Eigen::Vector3d* angular) {
    const RigidBodyWorldState& w = world.GetWorld(sim.get_context());
    linear->setZero();
    angular->setZero();
    for (int i = 0; i < 2; ++i) {
      const double m = spec.bodies[i].mass;
      const Pose p = w.pose(i);
      *linear += m * w.linear_velocity(i);
      // Spin part I_world w, with the principal inertia of the sphere and the box.
      Eigen::Vector3d inertia_body;
      if (i == 0) {
        inertia_body.setConstant(0.4 * m * 0.01);
      } else {
        const Eigen::Vector3d h(0.1, 0.15, 0.1);
        inertia_body << m / 3 * (h.y() * h.y() + h.z() * h.z()),
            m / 3 * (h.x() * h.x() + h.z() * h.z()), m / 3 * (h.x() * h.x() + h.y() * h.y());
      }
      const Eigen::Matrix3d R = p.orientation.toRotationMatrix();
      *angular += p.position.cross(m * w.linear_velocity(i)) +
                  R * inertia_body.asDiagonal() * R.transpose() * w.angular_velocity(i);
    }
  };
  Eigen::Vector3d p0, l0, p1, l1;
  momentum(&p0, &l0);
  sim.AdvanceTo(0.6);
  momentum(&p1, &l1);
  const RigidBodyWorldState& w = world.GetWorld(sim.get_context());
  // They did collide: the sphere now moves much slower than 2 m/s along x.
  CHECK(w.linear_velocity(0).x() < 1.0);
  CHECK(w.linear_velocity(1).x() > 0);
  CHECK((p1 - p0).norm() < 1e-12 * p0.norm());
  // Angular momentum about the origin only approximately (measured: 0.5 %): Bullet's split-impulse
  // penetration correction moves the bodies apart without changing their momenta, which changes
  // r x p, its friction acts at points on A and on B that differ by the penetration, and the
  // box's spin goes through an implicit gyroscopic step.
  CHECK((l1 - l0).norm() < 2e-2 * l0.norm());
}

TEST_CASE("a box resting on the ground feels a contact force m g") {
  RigidBodyWorldSpec spec;
  spec.bodies = {Ground(), Body("box", Shape::Box(Eigen::Vector3d(0.1, 0.1, 0.05)), 4.0,
                                Eigen::Vector3d(0.3, 0.2, 0.05))};
  BulletRigidBodyWorld world(spec);
  auto context = world.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(12));
  Simulator sim(world, std::move(context));
  sim.AdvanceTo(0.5);
  const ConstVectorView contact = world.get_output_port("contact_wrenches").Eval(sim.get_context());
  const ConstVectorView poses = world.get_output_port("poses").Eval(sim.get_context());
  CHECK(contact[6 + 2] == Approx(4.0 * 9.81).epsilon(1e-12));
  CHECK(std::abs(contact[6 + 0]) < 1e-9);
  CHECK(contact.segment<3>(9).norm() < 1e-9);               // the support is centred
  CHECK(contact[2] == Approx(-4.0 * 9.81).epsilon(1e-12));  // and the ground feels the reaction
  CHECK(std::abs(poses[7 + 2] - 0.05) < 1e-6);
  // Pushing sideways with less than mu m g keeps it in place.
  Context& c = sim.get_mutable_context();
  Vector forces = Vector::Zero(12);
  forces[6] = 0.5 * 0.25 * 4.0 * 9.81;  // mu = 0.5 * 0.5 (Bullet multiplies the coefficients)
  c.FixInputPort(0, forces);
  const double x0 = poses[7];
  sim.AdvanceTo(0.7);
  CHECK(std::abs(world.get_output_port("poses").Eval(sim.get_context())[7] - x0) < 1e-9);
}

TEST_CASE("cloning a context and advancing both copies gives bit-identical results") {
  RigidBodyWorldSpec spec;
  spec.bodies = {Ground(),
                 Body("box", Shape::Box(Eigen::Vector3d(0.05, 0.04, 0.03)), 1.0,
                      Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d(0.3, 0, 0)),
                 Body("ball", Shape::Sphere(0.04), 0.5, Eigen::Vector3d(0.02, 0.01, 0.4)),
                 Body("can", Shape::Cylinder(0.03, 0.05), 0.7, Eigen::Vector3d(-0.1, 0.05, 0.3))};
  spec.bodies[1].angular_velocity = Eigen::Vector3d(1, 2, 0.5);
  spec.bodies[2].restitution = 0.5;
  BulletRigidBodyWorld world(spec);
  auto context = world.CreateDefaultContext();
  Vector forces = Vector::Zero(24);
  forces[6 * 3 + 0] = 1.0;   // a push on the can
  forces[6 * 1 + 5] = 0.02;  // a twist on the box
  context->FixInputPort(0, forces);
  Simulator original(world, std::move(context));
  original.AdvanceTo(0.25);  // falling, colliding, sliding
  Simulator copy(world, original.get_context().Clone());
  CHECK(Outputs(world, copy.get_context()) == Outputs(world, original.get_context()));
  CHECK(world.GetWorld(copy.get_context()).steps() == 250);
  original.AdvanceTo(0.5);
  copy.AdvanceTo(0.5);
  const Vector a = Outputs(world, original.get_context());
  const Vector b = Outputs(world, copy.get_context());
  CHECK(a == b);  // bit for bit, contact forces included
  // Something did happen after the clone: the bodies touched the ground and moved.
  CHECK(a.segment(24 + 6 * 4, 24).norm() > 1.0);
  // And a world that never was cloned agrees too: cloning does not disturb the original.
  auto fresh = world.CreateDefaultContext();
  fresh->FixInputPort(0, forces);
  Simulator straight(world, std::move(fresh));
  straight.AdvanceTo(0.5);
  CHECK(Outputs(world, straight.get_context()) == a);
}

TEST_CASE("a bad rigid-body world spec is refused with a message") {
  RigidBodyWorldSpec spec;
  CHECK_THROWS_WITH(BulletRigidBodyWorld(spec), Catch::Contains("no bodies"));
  spec.bodies = {Body("a", Shape::Sphere(0.1), 1, Eigen::Vector3d::Zero()),
                 Body("a", Shape::Sphere(0.1), 1, Eigen::Vector3d(1, 0, 0))};
  CHECK_THROWS_WITH(BulletRigidBodyWorld(spec), Catch::Contains("two bodies are called 'a'"));
  spec.bodies[1].name = "b";
  spec.bodies[1].mass = -1;
  CHECK_THROWS_WITH(BulletRigidBodyWorld(spec), Catch::Contains("mass"));
  spec.bodies[1].mass = 1;
  spec.bodies[1].shape = Shape::Box(Eigen::Vector3d(0.1, 0, 0.1));
  CHECK_THROWS_WITH(BulletRigidBodyWorld(spec), Catch::Contains("half_extents"));
  spec.bodies[1].shape = Shape::Sphere(0.1);
  spec.period = 0;
  CHECK_THROWS_WITH(BulletRigidBodyWorld(spec), Catch::Contains("period"));
}
