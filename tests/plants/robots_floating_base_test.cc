// RigidBodyTreePlant with a floating base (RobotModel::EvaluateFloatingBase) against conservation
// laws and Newton's second law, each computed link by link from the plant's frame outputs and the
// links' masses and inertias as the URDF below gives them -- not from the model's mass matrix:
//  - no gravity, no torques: linear momentum, angular momentum and kinetic energy are constant;
//  - joint torques only (internal forces): both momenta stay constant, the energy does not;
//  - gravity: the total momentum grows by m g t, the centre of mass falls on a parabola;
//  - a force on a link: the momentum grows by F t;
//  - the kinetic energy 1/2 u^T M u of the model's floating_mass equals the sum over links.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/robots/rigid_body_tree_plant.h"

using namespace handsim;

namespace {

// A three-body chain whose root ("torso") floats: centres of mass off the joints' axes, products
// of inertia, and joint axes that are neither parallel nor through the centres of mass, so that
// every coupling term of the floating-base dynamics is exercised.
struct Link {
  std::string name;
  double mass;
  Eigen::Vector3d com;      // in the link frame [m]
  Eigen::Matrix3d inertia;  // about the centre of mass, link axes [kg*m^2]
};

std::vector<Link> Links() {
  auto tensor = [](double xx, double yy, double zz, double xy, double xz, double yz) {
    Eigen::Matrix3d I;
    I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    return I;
  };
  return {{"torso", 3.0, {0.02, -0.01, 0.05}, tensor(0.05, 0.04, 0.03, 0.002, -0.001, 0.003)},
          {"upper", 1.2, {0.15, 0.01, 0.0}, tensor(0.002, 0.012, 0.011, 0.0005, 0, -0.0003)},
          {"lower", 0.7, {0.12, 0.0, 0.02}, tensor(0.0015, 0.006, 0.0055, 0, 0.0002, 0)}};
}

std::string Urdf() {
  std::string u = "<robot name='floater'>";
  for (const Link& l : Links()) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "<link name='%s'><inertial><origin xyz='%.17g %.17g %.17g'/><mass "
                  "value='%.17g'/><inertia ixx='%.17g' iyy='%.17g' izz='%.17g' ixy='%.17g' "
                  "ixz='%.17g' iyz='%.17g'/></inertial></link>",
                  l.name.c_str(), l.com.x(), l.com.y(), l.com.z(), l.mass, l.inertia(0, 0),
                  l.inertia(1, 1), l.inertia(2, 2), l.inertia(0, 1), l.inertia(0, 2),
                  l.inertia(1, 2));
    u += text;
  }
  u += "<joint name='shoulder' type='continuous'><parent link='torso'/><child link='upper'/>"
       "<origin xyz='0.1 0.05 0.2' rpy='0.3 0 0.2'/><axis xyz='0 0.6 0.8'/></joint>"
       "<joint name='elbow' type='continuous'><parent link='upper'/><child link='lower'/>"
       "<origin xyz='0.3 0 0'/><axis xyz='1 0 0'/></joint></robot>";
  return u;
}

std::shared_ptr<const RobotModel> Model() {
  static const auto m =
      std::make_shared<const RobotModel>(RobotModel::FromUrdfString(Urdf(), "floater"));
  return m;
}

struct Totals {
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();          // [kg*m/s]
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  // about the world origin
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();    // [m]
  double kinetic_energy = 0;                                   // [J]
};

// Sums over the links from the frame outputs [p; R; v; w; ...] (world axes).
Totals LinkByLink(const RigidBodyTreePlant& plant, const Context& context) {
  Totals t;
  double mass = 0;
  for (const Link& l : Links()) {
    const Vector y = plant.get_output_port(l.name).Eval(context);
    const Eigen::Vector3d p = y.segment<3>(0);
    Eigen::Matrix3d R;
    for (int c = 0; c < 3; ++c) R.col(c) = y.segment<3>(3 + 3 * c);
    const Eigen::Vector3d v = y.segment<3>(12), w = y.segment<3>(15);
    const Eigen::Vector3d c = p + R * l.com;
    const Eigen::Vector3d vc = v + w.cross(R * l.com);
    const Eigen::Matrix3d I = R * l.inertia * R.transpose();
    t.momentum += l.mass * vc;
    t.angular_momentum += c.cross(l.mass * vc) + I * w;
    t.centre_of_mass += l.mass * c;
    t.kinetic_energy += 0.5 * l.mass * vc.squaredNorm() + 0.5 * w.dot(I * w);
    mass += l.mass;
  }
  t.centre_of_mass /= mass;
  return t;
}

double TotalMass() {
  double m = 0;
  for (const Link& l : Links()) m += l.mass;
  return m;
}

RigidBodyTreeOptions Floating(const Eigen::Vector3d& gravity) {
  RigidBodyTreeOptions o;
  o.floating_base = true;
  o.frames = {"torso", "upper", "lower"};
  o.wrench_frames = {"lower"};
  o.gravity = gravity;
  o.q0 = Vector(2);
  o.q0 << 0.4, -0.9;
  o.qd0 = Vector(2);
  o.qd0 << 1.5, -2.0;
  o.base_pose0 = Vector(7);
  o.base_pose0 << 0.3, -0.2, 1.0, std::cos(0.35), 0.2 * std::sin(0.35), 0.6 * std::sin(0.35),
      -0.3 * std::sin(0.35);  // normalised by the plant
  o.base_twist0 = Vector(6);
  o.base_twist0 << 0.2, -0.1, 0.3, 0.8, -0.5, 1.1;
  return o;
}

SimulatorConfig Accurate() {
  SimulatorConfig c;
  c.integrator = "cvode-adams";
  c.rtol = 1e-12;
  c.atol = 1e-13;
  return c;
}

struct Run {
  std::unique_ptr<Diagram> diagram;
  const RigidBodyTreePlant* plant;
};

Run Build(const RigidBodyTreeOptions& o, const Vector& torque, const Vector& wrench) {
  DiagramBuilder b;
  auto* plant = b.AddNamedSystem<RigidBodyTreePlant>("floater", Model(), o);
  auto* tau = b.AddNamedSystem<Constant>("torque", torque, "N*m");
  auto* w = b.AddNamedSystem<Constant>("wrench", wrench, "N");
  b.Connect(*tau, "y", *plant, "torque");
  b.Connect(*w, "y", *plant, "wrench_lower");
  return {b.Build("floating"), plant};
}

const Context& PlantContext(const Simulator& sim, const Run& r) {
  return sim.get_context().GetSubsystemContext(*r.plant);
}

}  // namespace

TEST_CASE("a floating robot without gravity or torques keeps its momenta and its energy") {
  const Run r = Build(Floating(Eigen::Vector3d::Zero()), Vector::Zero(2), Vector::Zero(6));
  Simulator sim(*r.diagram, nullptr, Accurate());
  const Totals start = LinkByLink(*r.plant, PlantContext(sim, r));
  REQUIRE(start.angular_momentum.norm() > 0.1);
  REQUIRE(start.kinetic_energy > 0.5);
  for (const double t : {0.5, 1.5, 3.0}) {
    sim.AdvanceTo(t);
    const Totals now = LinkByLink(*r.plant, PlantContext(sim, r));
    INFO("t = " << t << " s");
    CHECK((now.momentum - start.momentum).norm() < 1e-8 * (1 + start.momentum.norm()));
    CHECK((now.angular_momentum - start.angular_momentum).norm() <
          1e-8 * start.angular_momentum.norm());
    CHECK(now.kinetic_energy == Approx(start.kinetic_energy).epsilon(1e-8));
    // The centre of mass coasts at P / m.
    CHECK((now.centre_of_mass - start.centre_of_mass - start.momentum / TotalMass() * t).norm() <
          1e-8);
  }
  // The joints did move relative to each other (the test exercised the coupling).
  const Vector q = r.plant->get_output_port("q").Eval(PlantContext(sim, r));
  CHECK(std::abs(q[0] - 0.4) > 0.5);
  // The quaternion stays a unit quaternion (the output normalises; the state drifts little).
  const double* x = PlantContext(sim, r).get_continuous_state().data();
  CHECK(Eigen::Map<const Eigen::Vector4d>(x + 7).norm() == Approx(1).epsilon(1e-8));
}

TEST_CASE("joint torques are internal forces: a floating robot's momenta stay constant") {
  Vector torque(2);
  torque << 0.8, -0.5;
  const Run r = Build(Floating(Eigen::Vector3d::Zero()), torque, Vector::Zero(6));
  Simulator sim(*r.diagram, nullptr, Accurate());
  const Totals start = LinkByLink(*r.plant, PlantContext(sim, r));
  sim.AdvanceTo(2.0);
  const Totals now = LinkByLink(*r.plant, PlantContext(sim, r));
  CHECK((now.momentum - start.momentum).norm() < 1e-8 * (1 + start.momentum.norm()));
  CHECK((now.angular_momentum - start.angular_momentum).norm() <
        1e-8 * start.angular_momentum.norm());
  CHECK(std::abs(now.kinetic_energy - start.kinetic_energy) > 0.01);  // the torques did work
}

TEST_CASE("a floating robot in gravity: momentum grows by m g t, the centre of mass falls") {
  const Eigen::Vector3d g(0.5, -1.0, -9.81);
  const Run r = Build(Floating(g), Vector::Zero(2), Vector::Zero(6));
  Simulator sim(*r.diagram, nullptr, Accurate());
  const Totals start = LinkByLink(*r.plant, PlantContext(sim, r));
  const double m = TotalMass(), t = 1.2;
  sim.AdvanceTo(t);
  const Totals now = LinkByLink(*r.plant, PlantContext(sim, r));
  CHECK((now.momentum - (start.momentum + m * g * t)).norm() < 1e-8 * m * g.norm() * t);
  const Eigen::Vector3d parabola = start.centre_of_mass + start.momentum / m * t + 0.5 * g * t * t;
  CHECK((now.centre_of_mass - parabola).norm() < 1e-8);
  // Gravity exerts no moment about the centre of mass: H_c = H - c x P stays constant.
  const Eigen::Vector3d hc0 = start.angular_momentum - start.centre_of_mass.cross(start.momentum);
  const Eigen::Vector3d hc = now.angular_momentum - now.centre_of_mass.cross(now.momentum);
  CHECK((hc - hc0).norm() < 1e-8 * hc0.norm());
}

TEST_CASE("a force on a floating robot's link changes its momentum by F t") {
  Vector wrench = Vector::Zero(6);
  wrench << 1.5, -0.7, 2.0, 0.0, 0.1, -0.2;  // force [N] at the link's origin, and a couple
  const Run r = Build(Floating(Eigen::Vector3d::Zero()), Vector::Zero(2), wrench);
  Simulator sim(*r.diagram, nullptr, Accurate());
  const Totals start = LinkByLink(*r.plant, PlantContext(sim, r));
  const double t = 0.8;
  sim.AdvanceTo(t);
  const Totals now = LinkByLink(*r.plant, PlantContext(sim, r));
  CHECK((now.momentum - start.momentum - wrench.head<3>() * t).norm() < 1e-8);
}

TEST_CASE("the floating-base mass matrix gives the kinetic energy summed link by link") {
  const RobotModel& model = *Model();
  RobotEvaluation e = model.MakeEvaluation(
      {model.FrameIndex("torso"), model.FrameIndex("upper"), model.FrameIndex("lower")}, true);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector2d q = Eigen::Vector2d::Random() * 2.0;
    const Eigen::Matrix<double, 8, 1> u = Eigen::Matrix<double, 8, 1>::Random();  // [twist; qd]
    model.EvaluateFloatingBase(q.data(), u.data() + 6, u.data(), Eigen::Vector3d::Zero(), &e);
    // Link by link in the root's axes (the root at the world origin, unrotated).
    double energy = 0;
    const std::vector<Link> links = Links();
    for (std::size_t k = 0; k < links.size(); ++k) {
      const RobotEvaluation::FrameState& f = e.frames[k];
      const Eigen::Vector3d rc = f.rotation * links[k].com;
      const Eigen::Vector3d vc = f.velocity.head<3>() + f.velocity.tail<3>().cross(rc);
      const Eigen::Vector3d w = f.velocity.tail<3>();
      energy += 0.5 * links[k].mass * vc.squaredNorm() +
                0.5 * w.dot(f.rotation * links[k].inertia * f.rotation.transpose() * w);
    }
    CHECK(0.5 * u.dot(e.floating_mass * u) == Approx(energy).epsilon(1e-12));
    CHECK((e.floating_mass - e.floating_mass.transpose()).norm() < 1e-14);
    CHECK(e.floating_mass(0, 0) == Approx(TotalMass()));
  }
  CHECK(model.total_mass_with_root() == Approx(TotalMass()));
}

TEST_CASE("the floating-base evaluation's g(q) is the joints' holding torque summed link by link") {
  const RobotModel& model = *Model();
  RobotEvaluation e = model.MakeEvaluation(
      {model.FrameIndex("torso"), model.FrameIndex("upper"), model.FrameIndex("lower")}, true);
  const Eigen::Vector3d gravity(0.5, -1.0, -9.81);  // in the root's axes
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector2d q = Eigen::Vector2d::Random() * 2.0;
    const Eigen::Matrix<double, 8, 1> u = Eigen::Matrix<double, 8, 1>::Random();
    model.EvaluateFloatingBase(q.data(), u.data() + 6, u.data(), gravity, &e);
    // Holding link k still against m_k g takes -m_k g . dc_k/dq_j at each joint j; the centre
    // of mass's Jacobian column is the origin's plus the joint's angular column x (R c_k).
    Eigen::Vector2d holding = Eigen::Vector2d::Zero();
    const std::vector<Link> links = Links();
    for (std::size_t k = 0; k < links.size(); ++k) {
      const RobotEvaluation::FrameState& f = e.frames[k];
      const Eigen::Vector3d rc = f.rotation * links[k].com;
      for (int j = 0; j < 2; ++j) {
        const Eigen::Vector3d dc =
            f.jacobian.col(j).head<3>() + f.jacobian.col(j).tail<3>().cross(rc);
        holding[j] -= links[k].mass * gravity.dot(dc);
      }
    }
    CHECK((e.gravity - holding).norm() < 1e-12 * TotalMass() * gravity.norm());
  }
}
