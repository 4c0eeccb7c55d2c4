// RigidBodyTreePlant (plants/robots) against independent truths: a pendulum's small-angle period,
// energy conserved without damping (closed-form potential of the two-link arm; kinetic energy of
// the LWR and the hand on the arm without gravity), the exponential decay of a damped joint, the
// static deflection of a joint-limit spring, the saturated actuator, the wrench input's lever arm,
// and gravity compensation holding every robot still.
#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/control/joint_pd_controller.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/robots/gravity_compensation.h"
#include "plants/robots/rigid_body_tree_plant.h"
#include "plants/robots/variable_stiffness_joints.h"
#include "robots_test_models.h"

using namespace handsim;
using handsim_test::TwoLinkArm;

namespace {

std::shared_ptr<const RobotModel> Shared(const std::string& file) {
  return std::make_shared<const RobotModel>(RobotModel::FromUrdfFile(RobotModelPath(file)));
}

SimulatorConfig Accurate() {
  SimulatorConfig c;
  c.integrator = "cvode-adams";
  c.rtol = 1e-11;
  c.atol = 1e-12;
  return c;
}

}  // namespace

TEST_CASE("a URDF pendulum swings with its small-angle period") {
  const double m = 0.8, l = 0.35, I = 2e-4, g0 = 9.81;
  auto model = std::make_shared<const RobotModel>(
      RobotModel::FromUrdfString(handsim_test::PendulumUrdf(m, l, I), "pendulum"));
  RigidBodyTreeOptions o;
  o.gravity = Eigen::Vector3d(0, -g0, 0);
  const double amplitude = 0.01;  // rad: the period's amplitude error is amplitude^2/16 ~ 6e-6
  o.q0 = Vector::Constant(1, -M_PI / 2 + amplitude);
  RigidBodyTreePlant plant(model, o);
  auto context = plant.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(1));
  Simulator sim(plant, std::move(context), Accurate());
  // Upward zero crossings of q + pi/2, located by bisection on the dense steps.
  std::vector<double> crossings;
  double t = 0, prev = amplitude;
  const double dt = 1e-3;
  while (crossings.size() < 4) {
    t += dt;
    sim.AdvanceTo(t);
    const double now = sim.get_context().get_continuous_state()[0] + M_PI / 2;
    if (prev < 0 && now >= 0) crossings.push_back(t - dt * now / (now - prev));  // linear
    prev = now;
  }
  const double period = (crossings[3] - crossings[0]) / 3;
  const double expected = 2 * M_PI * std::sqrt((I + m * l * l) / (m * g0 * l));
  CHECK(period == Approx(expected).epsilon(1e-4));
}

// reset_period (repeated tries): every 0.3 s the pendulum starts again from q0 at rest, so its
// state at t and at t + 0.3 s agree (between resets it swings freely: not constant).
TEST_CASE("a plant with reset_period returns to its start state at each period") {
  auto model = std::make_shared<const RobotModel>(
      RobotModel::FromUrdfString(handsim_test::PendulumUrdf(0.8, 0.35, 2e-4), "pendulum"));
  RigidBodyTreeOptions o;
  o.gravity = Eigen::Vector3d(0, -9.81, 0);
  o.q0 = Vector::Constant(1, -M_PI / 2 + 0.3);
  o.reset_period = 0.3;
  RigidBodyTreePlant plant(model, o);
  auto context = plant.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(1));
  Simulator sim(plant, std::move(context), Accurate());
  sim.AdvanceTo(0.2);
  const Vector first = sim.get_context().get_continuous_state();
  sim.AdvanceTo(0.5);
  const Vector second = sim.get_context().get_continuous_state();
  CHECK(std::abs(first[0] - o.q0[0]) > 0.05);  // it swung
  CHECK(second[0] == Approx(first[0]).margin(1e-6));
  CHECK(second[1] == Approx(first[1]).margin(1e-5));
  o.reset_period = -1;
  CHECK_THROWS_WITH(RigidBodyTreePlant(model, o), Catch::Contains("reset_period"));
}

TEST_CASE("without damping the two-link arm conserves its energy") {
  const TwoLinkArm arm;
  auto model = std::make_shared<const RobotModel>(RobotModel::FromUrdfString(arm.Urdf(), "arm"));
  const double g0 = 9.81;
  RigidBodyTreeOptions o;
  o.gravity = Eigen::Vector3d(0, -g0, 0);
  o.q0 = Eigen::Vector2d(0.3, -0.4);
  o.qd0 = Eigen::Vector2d(1.5, -2.0);
  RigidBodyTreePlant plant(model, o);
  auto context = plant.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(2));
  Simulator sim(plant, std::move(context), Accurate());
  // Energy from the closed forms, not from the plant.
  auto energy = [&](const Context& c) {
    const ConstVectorView x = c.get_continuous_state();
    const Eigen::Vector2d qd(x[2], x[3]);
    return 0.5 * qd.dot(arm.M(x[1]) * qd) + arm.Potential(x[0], x[1], g0);
  };
  const double e0 = energy(sim.get_context());
  double worst = 0;
  for (double t = 0.5; t <= 5.0; t += 0.5) {
    sim.AdvanceTo(t);
    worst = std::max(worst, std::abs(energy(sim.get_context()) - e0));
  }
  CHECK(worst < 1e-7 * std::abs(e0));
  // And it did move through large angles (a test that cannot fail otherwise).
  CHECK(sim.get_context().get_continuous_state().head(2).norm() > 0.5);
}

TEST_CASE("without gravity and damping the LWR and the hand on it keep their kinetic energy") {
  auto lwr = Shared("kuka_lwr4.urdf");
  auto allegro = Shared("allegro_hand_right.urdf");
  auto both = std::make_shared<const RobotModel>(lwr->WithMounted(*allegro, "lwr_flange"));
  for (const auto& model : {lwr, both}) {
    INFO(model->name());
    const int n = model->num_joints();
    RigidBodyTreeOptions o;
    o.gravity.setZero();
    o.q0 = Vector::LinSpaced(n, -0.3, 0.4);
    o.qd0 = Vector::LinSpaced(n, 0.6, -0.5);
    o.limit_stiffness = 0;  // free joints: the energy of the limit springs is not counted
    o.limit_damping = 0;
    RigidBodyTreePlant plant(model, o);
    auto context = plant.CreateDefaultContext();
    context->FixInputPort(0, Vector::Zero(n));
    Simulator sim(plant, std::move(context), Accurate());
    // Kinetic energy 1/2 qd^T M qd with M from the composite-body algorithm; its conservation
    // checks that the Newton-Euler C qd is consistent with it (dM/dt = C + C^T).
    auto kinetic = [&](const Context& c) {
      const ConstVectorView x = c.get_continuous_state();
      const Vector q = x.head(n), qd = x.tail(n);
      return 0.5 * qd.dot(model->MassMatrix(q) * qd);
    };
    const double e0 = kinetic(sim.get_context());
    sim.AdvanceTo(2.0);
    CHECK(kinetic(sim.get_context()) == Approx(e0).epsilon(1e-7));
  }
}

TEST_CASE("joint damping, limit springs, saturation and wrenches act as their parameters say") {
  // A horizontal pendulum (no gravity): I_pivot = I + m l^2.
  const double m = 0.5, l = 0.2, I = 1e-3, Ip = I + m * l * l;
  auto model = std::make_shared<const RobotModel>(RobotModel::FromUrdfString(
      handsim_test::PendulumUrdf(m, l, I,
                                 "<limit lower='-1' upper='1' effort='0.3' velocity='10'/>"),
      "pendulum"));
  RigidBodyTreeOptions o;
  o.gravity.setZero();
  o.frames = {"bob"};
  o.wrench_frames = {"bob"};
  SECTION("viscous damping: qd = qd0 exp(-b t / I_pivot)") {
    o.qd0 = Vector::Constant(1, 0.5);
    RigidBodyTreePlant plant(model, o);
    auto context = plant.CreateDefaultContext();
    context->SetNumericParameter(plant.GetParameterIndex("damping"), 0.02);
    context->FixInputPort(0, Vector::Zero(1));
    context->FixInputPort(1, Vector::Zero(6));
    Simulator sim(plant, std::move(context), Accurate());
    sim.AdvanceTo(1.0);
    CHECK(sim.get_context().get_continuous_state()[1] ==
          Approx(0.5 * std::exp(-0.02 / Ip)).epsilon(1e-8));
  }
  SECTION("a torque held against the upper limit deflects its spring by tau / k") {
    RigidBodyTreePlant plant(model, o);
    auto context = plant.CreateDefaultContext();
    context->SetNumericParameter(plant.GetParameterIndex("limit_stiffness"), 50.0);
    context->SetNumericParameter(plant.GetParameterIndex("damping"), 0.05);
    context->FixInputPort(0, Vector::Constant(1, 0.25));
    context->FixInputPort(1, Vector::Zero(6));
    Simulator sim(plant, std::move(context), Accurate());
    sim.AdvanceTo(20.0);
    CHECK(sim.get_context().get_continuous_state()[0] == Approx(1.0 + 0.25 / 50.0).epsilon(1e-6));
  }
  SECTION("a torque above the effort limit accelerates by effort / I_pivot only") {
    RigidBodyTreePlant plant(model, o);
    auto context = plant.CreateDefaultContext();
    context->FixInputPort(0, Vector::Constant(1, 5.0));
    context->FixInputPort(1, Vector::Zero(6));
    Vector xdot(2);
    plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 2));
    CHECK(xdot[1] == Approx(0.3 / Ip).epsilon(1e-12));
    context->SetNumericParameter(plant.GetParameterIndex("effort_limits"), 10.0);
    plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 2));
    CHECK(xdot[1] == Approx(5.0 / Ip).epsilon(1e-12));
  }
  SECTION("a force at the bob turns the pendulum by its lever arm, a torque directly") {
    o.q0 = Vector::Constant(1, 0.4);
    RigidBodyTreePlant plant(model, o);
    auto context = plant.CreateDefaultContext();
    context->FixInputPort(0, Vector::Zero(1));
    Vector w = Vector::Zero(6);
    w[0] = -1.5;  // along -x, at the bob (l cos q, l sin q): moment about z is l sin(q) * 1.5
    w[5] = 0.02;  // a pure torque about z
    context->FixInputPort(1, w);
    Vector xdot(2);
    plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 2));
    CHECK(xdot[1] == Approx((l * std::sin(0.4) * 1.5 + 0.02) / Ip).epsilon(1e-12));
    // The exported frame: position by trigonometry, velocity zero at rest.
    const ConstVectorView p = plant.get_output_port("bob_position").Eval(*context);
    CHECK(p[0] == Approx(l * std::cos(0.4)));
    CHECK(p[1] == Approx(l * std::sin(0.4)));
  }
}

TEST_CASE("gravity compensation holds every robot still") {
  auto lwr = Shared("kuka_lwr4.urdf");
  auto allegro = Shared("allegro_hand_right.urdf");
  Eigen::Matrix4d offset = Eigen::Matrix4d::Identity();
  offset(2, 3) = 0.02;
  const TwoLinkArm arm;
  auto clash = Shared("clash_like_hand.urdf");
  std::vector<std::shared_ptr<const RobotModel>> robots = {
      std::make_shared<const RobotModel>(RobotModel::FromUrdfString(arm.Urdf("revolute"), "arm")),
      lwr,
      allegro,
      std::make_shared<const RobotModel>(lwr->WithMounted(*allegro, "lwr_flange", offset)),
      Shared("barrett_wam7.urdf"),
      clash,
      std::make_shared<const RobotModel>(lwr->WithMounted(*clash, "lwr_flange"))};
  for (const auto& robot : robots) {
    INFO(robot->name());
    const int n = robot->num_joints();
    // A pose inside the limits, away from zero.
    Vector q0(n);
    for (int i = 0; i < n; ++i) {
      const double lo = std::max(robot->lower_limits()[i], -2.0);
      const double hi = std::min(robot->upper_limits()[i], 2.0);
      q0[i] = lo + (hi - lo) * (0.3 + 0.4 * ((i * 7) % 5) / 4.0);
    }
    DiagramBuilder b;
    RigidBodyTreeOptions o;
    o.q0 = q0;
    // The planar arm moves in the x-y plane: gravity along -y for it.
    const Eigen::Vector3d gravity =
        robot->name() == "two_link" ? Eigen::Vector3d(0, -9.81, 0) : Eigen::Vector3d(0, 0, -9.81);
    o.gravity = gravity;
    // Its own copy of the model: the compensator does not share the plant's.
    auto* plant = b.AddNamedSystem<RigidBodyTreePlant>("plant", robot, o);
    auto* comp = b.AddNamedSystem<GravityCompensation>(
        "gravity_compensation", std::make_shared<const RobotModel>(*robot), gravity);
    b.Connect(*plant, "q", *comp, "q");
    b.Connect(*comp, "torque", *plant, "torque");
    auto diagram = b.Build("hold");
    SimulatorConfig config;
    config.rtol = 1e-10;
    config.atol = 1e-12;
    Simulator sim(*diagram, nullptr, config);
    sim.AdvanceTo(10.0);
    const Context& c = sim.get_context().GetSubsystemContext(*plant);
    CHECK((c.get_continuous_state().head(n) - q0).cwiseAbs().maxCoeff() < 1e-6);
    // Without the compensation it would fall: the test can fail.
    const Vector g = robot->GravityTorque(q0, gravity);
    CHECK(g.cwiseAbs().maxCoeff() > 1e-3);
  }
}

TEST_CASE("a variable-stiffness joint deflects by tau / K(s), K interpolated from its table") {
  // A horizontal pendulum on a series-elastic joint (motor held at theta = 0), a constant torque
  // of 0.3 N*m at the bob: it settles where K(s) q = 0.3.
  const double m = 0.2, l = 0.1, I = 1e-4;
  auto model = std::make_shared<const RobotModel>(
      RobotModel::FromUrdfString(handsim_test::PendulumUrdf(m, l, I), "pendulum"));
  Matrix table(1, 3);
  table << 10, 30, 100;  // at s = 0, 0.5, 1
  for (const auto& [s, k] : std::vector<std::pair<double, double>>{{0.25, 20.0}, {0.8, 72.0}}) {
    INFO("s = " << s);
    DiagramBuilder b;
    RigidBodyTreeOptions o;
    o.gravity.setZero();
    o.wrench_frames = {"bob"};
    auto* plant = b.AddNamedSystem<RigidBodyTreePlant>("plant", model, o);
    VariableStiffnessOptions vo;
    vo.stiffness_table = table;
    vo.group = {0};
    vo.damping = Vector::Constant(1, 0.02);
    auto* joints = b.AddNamedSystem<VariableStiffnessJoints>("vsa", vo);
    auto* theta = b.AddNamedSystem<Constant>("theta", 0.0, "rad");
    auto* setting = b.AddNamedSystem<Constant>("s", s, "1");
    Vector w = Vector::Zero(6);
    w[5] = 0.3;
    auto* load = b.AddNamedSystem<Constant>("load", w, "N*m");
    b.Connect(*plant, "q", *joints, "q");
    b.Connect(*plant, "qd", *joints, "qd");
    b.Connect(*theta, "y", *joints, "theta");
    b.Connect(*setting, "y", *joints, "s");
    b.Connect(*joints, "torque", *plant, "torque");
    b.Connect(*load, "y", *plant, "wrench_bob");
    auto diagram = b.Build("vsa");
    Simulator sim(*diagram, nullptr, Accurate());
    sim.AdvanceTo(10.0);
    const Context& c = sim.get_context().GetSubsystemContext(*plant);
    CHECK(c.get_continuous_state()[0] == Approx(0.3 / k).epsilon(1e-6));
    CHECK(joints->get_output_port("stiffness")
              .Eval(sim.get_context().GetSubsystemContext(*joints))[0] == Approx(k));
    // The stiffness alone (stiffness_only): the same K(s), and no torque path to set.
    vo.damping = Vector();
    vo.stiffness_only = true;
    const VariableStiffnessJoints only(vo);
    CHECK(only.num_input_ports() == 1);
    CHECK_FALSE(only.has_output_port("torque"));
    CHECK(only.num_parameters() == 1);  // the table
    auto context = only.CreateDefaultContext();
    context->FixInputPort(0, Vector::Constant(1, s));
    CHECK(only.get_output_port("stiffness").Eval(*context)[0] == Approx(k));
  }
}

TEST_CASE("a URDF joint under PD control with gains as inputs follows the second-order response") {
  // A horizontal pendulum (no gravity): I_pivot q'' + kd q' + kp q = kp q_d.
  const double m = 0.4, l = 0.15, I = 5e-4, Ip = I + m * l * l, q_d = 0.5;
  auto model = std::make_shared<const RobotModel>(
      RobotModel::FromUrdfString(handsim_test::PendulumUrdf(m, l, I), "pendulum"));
  for (const auto& [kp, kd] : std::vector<std::pair<double, double>>{{2.0, 0.05}, {8.0, 0.2}}) {
    INFO("kp " << kp << " kd " << kd);
    DiagramBuilder b;
    RigidBodyTreeOptions o;
    o.gravity.setZero();
    auto* plant = b.AddNamedSystem<RigidBodyTreePlant>("plant", model, o);
    auto* pd = b.AddNamedSystem<JointPdController>("pd", 1);
    auto* target = b.AddNamedSystem<Constant>("q_d", q_d, "rad");
    auto* rate = b.AddNamedSystem<Constant>("qd_d", 0.0, "rad/s");
    auto* gain_p = b.AddNamedSystem<Constant>("kp", kp, "N*m/rad");
    auto* gain_d = b.AddNamedSystem<Constant>("kd", kd, "N*m*s/rad");
    auto* ff = b.AddNamedSystem<Constant>("ff", 0.0, "N*m");
    b.Connect(*plant, "q", *pd, "q");
    b.Connect(*plant, "qd", *pd, "qd");
    b.Connect(*target, "y", *pd, "q_d");
    b.Connect(*rate, "y", *pd, "qd_d");
    b.Connect(*gain_p, "y", *pd, "kp");
    b.Connect(*gain_d, "y", *pd, "kd");
    b.Connect(*ff, "y", *pd, "feedforward");
    b.Connect(*pd, "torque", *plant, "torque");
    auto diagram = b.Build("pd");
    Simulator sim(*diagram, nullptr, Accurate());
    const double wn = std::sqrt(kp / Ip), zeta = kd / (2 * std::sqrt(kp * Ip));
    const double wd = wn * std::sqrt(1 - zeta * zeta);
    for (const double t : {0.1, 0.4, 1.0}) {
      sim.AdvanceTo(t);
      const double expected =
          q_d *
          (1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t)));
      CHECK(sim.get_context().GetSubsystemContext(*plant).get_continuous_state()[0] ==
            Approx(expected).margin(1e-7));
    }
  }
}
