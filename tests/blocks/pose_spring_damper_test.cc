// PoseSpringDamper (blocks/control) holding a FreeBody (plants/robots): the statics of each axis
// of the spring against F / k and the rotation law's closed form, and the free decay of one axis
// against the damped oscillator's solution.
#include "blocks/control/pose_spring_damper.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/robots/free_body.h"

using namespace handsim;

namespace {

struct Held {
  std::unique_ptr<Diagram> diagram;
};

Held Build(const PoseSpringDamperOptions& spring, const FreeBodyOptions& body, const Vector& push) {
  DiagramBuilder b;
  auto* object = b.AddNamedSystem<FreeBody>("object", body);
  auto* grasp = b.AddNamedSystem<PoseSpringDamper>("grasp", spring);
  auto* external = b.AddNamedSystem<Constant>("push", push, "N");
  b.Connect(*object, "pose", *grasp, "pose");
  b.Connect(*object, "velocity", *grasp, "velocity");
  b.Connect(*grasp, "wrench", *object, "contact_wrench");
  b.Connect(*external, "y", *object, "external_wrench");
  b.ExportOutput(object->get_output_port("pose"), "pose");
  return {b.Build("held")};
}

SimulatorConfig Accurate() {
  SimulatorConfig c;
  c.integrator = "cvode-bdf";
  c.rtol = 1e-10;
  c.atol = 1e-12;
  return c;
}

}  // namespace

TEST_CASE("a body held by the pose spring yields by F / k along each of the reference's axes") {
  // Independent truth: at rest the spring balances the push; in the reference's axes each
  // displacement is (R_r^T F)_i / k_i. The reference is turned 30 degrees about z so that the
  // axes differ from the world's.
  PoseSpringDamperOptions spring;
  spring.stiffness << 20, 240, 30, 0.07, 0.34, 0.07;
  spring.damping << 2, 7, 2.5, 0.003, 0.006, 0.003;
  const double half = M_PI / 12;  // half of 30 degrees
  spring.reference << 0.1, -0.2, 0.3, std::cos(half), 0, 0, std::sin(half);
  FreeBodyOptions body;
  body.mass = 0.2;
  body.inertia = Eigen::Vector3d(2e-4, 2e-4, 1e-4);
  body.position = Eigen::Vector3d(0.1, -0.2, 0.3);
  body.orientation = Eigen::Quaterniond(std::cos(half), 0, 0, std::sin(half));
  body.gravity.setZero();
  Vector push = Vector::Zero(6);
  push << 0.5, -0.3, 0.8, 0, 0, 0;
  const Held h = Build(spring, body, push);
  Simulator sim(*h.diagram, nullptr, Accurate());
  sim.AdvanceTo(30.0);
  const Vector pose = h.diagram->get_output_port("pose").Eval(sim.get_context());
  const Eigen::Matrix3d R_r = body.orientation.toRotationMatrix();
  const Eigen::Vector3d d = R_r.transpose() * (pose.head<3>() - spring.reference.head<3>());
  const Eigen::Vector3d f = R_r.transpose() * push.head<3>();
  for (int i = 0; i < 3; ++i) CHECK(d[i] == Approx(f[i] / spring.stiffness[i]).epsilon(1e-6));
}

TEST_CASE("a torque turns the held body until k_r 2 sin(theta / 2) balances it") {
  // The rotation law's closed form: about one axis the restoring torque is k 2 sin(theta / 2),
  // so a torque tau holds the body at theta = 2 asin(tau / (2 k)) -- 1.2 rad here, where the
  // small-angle tau / k (1.13 rad) would be 6 % off.
  PoseSpringDamperOptions spring;
  spring.stiffness << 100, 100, 100, 0.05, 0.05, 0.05;
  spring.damping << 5, 5, 5, 0.004, 0.004, 0.004;
  FreeBodyOptions body;
  body.inertia = Eigen::Vector3d(2e-4, 2e-4, 1e-4);
  body.gravity.setZero();
  const double tau = 2 * 0.05 * std::sin(0.6);  // holds theta = 1.2 rad
  Vector push = Vector::Zero(6);
  push[3] = tau;
  const Held h = Build(spring, body, push);
  Simulator sim(*h.diagram, nullptr, Accurate());
  sim.AdvanceTo(40.0);
  const Vector pose = h.diagram->get_output_port("pose").Eval(sim.get_context());
  const double theta = 2 * std::atan2(pose.segment<3>(4).norm(), pose[3]);
  CHECK(theta == Approx(2 * std::asin(tau / (2 * 0.05))).epsilon(1e-6));
  CHECK(std::abs(pose[5]) < 1e-9);
  CHECK(std::abs(pose[6]) < 1e-9);
}

TEST_CASE("one axis of the held body decays as a damped oscillator") {
  // m x'' + d x' + k x = 0 from x0 at rest: x = x0 e^(-s t) (cos(w t) + s / w sin(w t)),
  // s = d / (2 m), w = sqrt(k / m - s^2).
  const double m = 0.2, k = 30, d = 0.8, x0 = 0.01;
  PoseSpringDamperOptions spring;
  spring.stiffness << k, 100, 100, 0.05, 0.05, 0.05;
  spring.damping << d, 5, 5, 0.004, 0.004, 0.004;
  FreeBodyOptions body;
  body.mass = m;
  body.position = Eigen::Vector3d(x0, 0, 0);
  body.gravity.setZero();
  const Held h = Build(spring, body, Vector::Zero(6));
  Simulator sim(*h.diagram, nullptr, Accurate());
  const double s = d / (2 * m), w = std::sqrt(k / m - s * s);
  for (const double t : {0.13, 0.7, 1.9}) {
    sim.AdvanceTo(t);
    const double x = h.diagram->get_output_port("pose").Eval(sim.get_context())[0];
    CHECK(x ==
          Approx(x0 * std::exp(-s * t) * (std::cos(w * t) + s / w * std::sin(w * t))).margin(1e-9));
  }
}
