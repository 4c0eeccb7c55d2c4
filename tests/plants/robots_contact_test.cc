// Fingertip contact (plants/robots FingertipContact over plants/bullet) and the free object
// (FreeBody) against statics and closed forms: a sphere pressed on a plane carries the load;
// friction holds below the cone and slips above it at the mu the parameter says; a free body
// falls with g and, spinning freely, keeps its angular momentum and energy.
#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/robots/fingertip_contact.h"
#include "plants/robots/free_body.h"
#include "plants/robots/rigid_body_tree_plant.h"

using namespace handsim;

namespace {

// A 0.1 kg sphere carrier on three prismatic joints x, y, z (a Cartesian "finger").
std::string CartesianFingerUrdf() {
  auto slide = [](const std::string& name, const std::string& parent, const std::string& child,
                  const std::string& axis) {
    return "<joint name='" + name + "' type='prismatic'><parent link='" + parent +
           "'/><child link='" + child + "'/><axis xyz='" + axis +
           "'/><limit lower='-1' upper='1' effort='100' velocity='10'/></joint>";
  };
  auto link = [](const std::string& name, double m) {
    return "<link name='" + name + "'><inertial><mass value='" + std::to_string(m) +
           "'/><inertia ixx='1e-5' iyy='1e-5' izz='1e-5' ixy='0' ixz='0' iyz='0'/></inertial>"
           "</link>";
  };
  return "<robot name='cartesian'><link name='base'/>" + link("carriage_x", 0.03) +
         link("carriage_y", 0.03) + link("tip", 0.04) + slide("x", "base", "carriage_x", "1 0 0") +
         slide("y", "carriage_x", "carriage_y", "0 1 0") + slide("z", "carriage_y", "tip", "0 0 1") +
         "</robot>";
}

struct PressResult {
  double normal_force, vx1, vx2;
};

// The finger pressed on a fixed box top (z = 0) with `load` [N] down and `push` [N] along x;
// the x rates at 0.3 s and 0.6 s.
PressResult Press(double load, double push, double mu) {
  auto model = std::make_shared<const RobotModel>(
      RobotModel::FromUrdfString(CartesianFingerUrdf(), "cartesian"));
  DiagramBuilder b;
  RigidBodyTreeOptions o;
  o.gravity.setZero();
  o.frames = {"tip"};
  o.wrench_frames = {"tip"};
  const double r = 0.012;
  o.q0 = Eigen::Vector3d(0, 0, r);
  o.damping = Eigen::Vector3d(0, 0, 2.0);  // settle the normal direction; none along the slip
  auto* finger = b.AddNamedSystem<RigidBodyTreePlant>("finger", model, o);
  FingertipContactOptions c;
  c.fingertips = {"tip"};
  c.tip_radius = r;
  c.object = Shape::Box(Eigen::Vector3d(0.5, 0.5, 0.05));
  c.law.friction = mu;
  auto* contact = b.AddNamedSystem<FingertipContact>("contact", c);
  Vector pose = Vector::Zero(7);
  pose[2] = -0.05;  // the box's top face at z = 0
  pose[3] = 1;
  auto* object_pose = b.AddNamedSystem<Constant>("object_pose", pose, "m");
  auto* object_velocity = b.AddNamedSystem<Constant>("object_velocity", Vector::Zero(6), "m/s");
  auto* torque = b.AddNamedSystem<Constant>("force", Vector(Eigen::Vector3d(push, 0, -load)), "N");
  b.Connect(*finger, "tip_position", *contact, "tip_position");
  b.Connect(*finger, "tip_velocity", *contact, "tip_velocity");
  b.Connect(*object_pose, "y", *contact, "object_pose");
  b.Connect(*object_velocity, "y", *contact, "object_velocity");
  b.Connect(*contact, "wrench_tip", *finger, "wrench_tip");
  b.Connect(*torque, "y", *finger, "torque");
  auto diagram = b.Build("press");
  SimulatorConfig config;
  config.rtol = 1e-8;
  config.atol = 1e-10;
  Simulator sim(*diagram, nullptr, config);
  PressResult result;
  sim.AdvanceTo(0.3);
  const Context& fc = sim.get_context().GetSubsystemContext(*finger);
  result.vx1 = fc.get_continuous_state()[3];
  sim.AdvanceTo(0.6);
  result.vx2 = fc.get_continuous_state()[3];
  result.normal_force = contact->get_output_port("normal_force_tip")
                            .Eval(sim.get_context().GetSubsystemContext(*contact))[0];
  return result;
}

}  // namespace

TEST_CASE("a fingertip pressed on a plane carries the load, and friction holds or slips at mu") {
  const double load = 2.0, mu = 0.4, tip_mass = 0.04 + 0.03 + 0.03;  // x moves all three
  SECTION("below the friction cone the tip sticks") {
    const PressResult r = Press(load, 0.5 * mu * load, mu);
    CHECK(r.normal_force == Approx(load).epsilon(1e-6));
    // Regularised stick: a creep below the slip speed (1e-4 m/s), not a slide.
    CHECK(std::abs(r.vx2) < 1e-4);
  }
  SECTION("above the cone it slides, accelerated by the push less mu times the load") {
    const double push = 1.2 * mu * load;  // slides 0.06 m by t = 0.6 s: still on the box
    const PressResult r = Press(load, push, mu);
    CHECK(r.normal_force == Approx(load).epsilon(1e-6));
    CHECK(r.vx2 - r.vx1 == Approx(0.3 * (push - mu * load) / tip_mass).epsilon(1e-3));
  }
}

TEST_CASE("a free body falls with g and spins keeping its angular momentum and energy") {
  FreeBodyOptions o;
  o.mass = 0.3;
  o.inertia = Eigen::Vector3d(2e-4, 3e-4, 4e-4);
  o.position = Eigen::Vector3d(0.1, 0, 1);
  FreeBody body(o);
  auto context = body.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(6));
  context->FixInputPort(1, Vector::Zero(6));
  Vector x = context->get_continuous_state();
  x.segment(10, 3) << 3.0, 0.2, -1.0;  // a tumbling spin, world axes
  context->SetContinuousState(x);
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(body, std::move(context), config);
  auto momentum = [&](const Context& c) {
    const ConstVectorView s = c.get_continuous_state();
    const Eigen::Matrix3d R = Eigen::Quaterniond(s[3], s[4], s[5], s[6]).normalized().toRotationMatrix();
    const Eigen::Matrix3d I = R * o.inertia.asDiagonal() * R.transpose();
    const Eigen::Vector3d w = s.segment<3>(10);
    return std::make_pair(Eigen::Vector3d(I * w), 0.5 * w.dot(I * w));
  };
  const auto [L0, E0] = momentum(sim.get_context());
  sim.AdvanceTo(1.5);
  const auto [L1, E1] = momentum(sim.get_context());
  CHECK((L1 - L0).norm() < 1e-8 * L0.norm());
  CHECK(E1 == Approx(E0).epsilon(1e-8));
  const ConstVectorView s = sim.get_context().get_continuous_state();
  CHECK(s[2] == Approx(1.0 - 0.5 * 9.81 * 1.5 * 1.5).epsilon(1e-9));
  CHECK(s[0] == Approx(0.1).epsilon(1e-12));
}
