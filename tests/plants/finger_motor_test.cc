// FingerMotor and FingerJointServo against closed forms: the no-load speed and current from the
// steady state of the motor equations, the stall torque and the current's first-order rise with
// time constant L / R at locked rotor, a step response against the matrix exponential, the static
// stiffness of the servoed joint under external torques (exact at equilibrium; the simulated
// residual bounded by the closed loop's matrix exponential), stiffness switched during a run, and
// the voltage saturation.
#include "plants/assembly/finger_motor.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "blocks/math/gain.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
using namespace handsim::assembly;
using Catch::Contains;

namespace {

// Unequal K_t and K_e, an inefficient gearbox: every parameter shows in the formulas.
FingerMotorParameters OddMotor() {
  FingerMotorParameters p;
  p.resistance = 2.0;
  p.inductance = 5e-4;
  p.torque_constant = 0.01;
  p.back_emf_constant = 0.012;
  p.rotor_inertia = 2e-7;
  p.motor_damping = 3e-7;
  p.gear_ratio = 50;
  p.gear_efficiency = 0.7;
  p.load_inertia = 1e-4;
  p.load_damping = 5e-4;
  return p;
}

double ReflectedInertia(const FingerMotorParameters& p) {
  return p.load_inertia + p.gear_ratio * p.gear_ratio * p.rotor_inertia;
}
double ReflectedDamping(const FingerMotorParameters& p) {
  return p.load_damping + p.gear_ratio * p.gear_ratio * p.motor_damping;
}
// eta N K_t: joint torque per ampere.
double TorquePerAmpere(const FingerMotorParameters& p) {
  return p.gear_efficiency * p.gear_ratio * p.torque_constant;
}

SimulatorConfig Precise() {
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  return config;
}

// The motor's state x = (i, theta, omega) from its continuous state in a simulation.
Eigen::Vector3d MotorState(const Simulator& sim, const FingerMotor& motor) {
  return sim.get_context().GetSubsystemContext(motor).get_continuous_state();
}

// d/dt (i, theta, omega) = A x + B (V, tau_ext), written out from the model equations.
Eigen::Matrix3d MotorA(const FingerMotorParameters& p) {
  const double J = ReflectedInertia(p), b = ReflectedDamping(p);
  Eigen::Matrix3d A;
  A << -p.resistance / p.inductance, 0, -p.back_emf_constant * p.gear_ratio / p.inductance,  //
      0, 0, 1,                                                                               //
      TorquePerAmpere(p) / J, 0, -b / J;
  return A;
}

Eigen::Matrix<double, 3, 2> MotorB(const FingerMotorParameters& p) {
  Eigen::Matrix<double, 3, 2> B;
  B << 1 / p.inductance, 0, 0, 0, 0, 1 / ReflectedInertia(p);
  return B;
}

// The servoed joint, x' = A_cl x + c, with V = R tau_d / (eta N K_t) + K_e N omega substituted:
// L di/dt = R tau_d / (eta N K_t) - R i, tau_d = tau_c + K (theta_c - theta) - D omega.
Eigen::Matrix3d ClosedLoopA(const FingerMotorParameters& p, double stiffness, double damping) {
  Eigen::Matrix3d A = MotorA(p);
  const double per_torque = p.resistance / (TorquePerAmpere(p) * p.inductance);
  A(0, 1) = -per_torque * stiffness;
  A(0, 2) = -per_torque * damping;
  return A;
}

}  // namespace

TEST_CASE("at a constant voltage the free joint settles at the no-load speed of the closed form") {
  // Steady state: i = (V - K_e N w) / R and eta N K_t i = b w with b = b_load + N^2 b_m, so
  // w = eta N K_t V / (R b + eta N^2 K_t K_e).
  for (const FingerMotorParameters& p : {FingerMotorParameters{}, OddMotor()}) {
    const double V = 6.0, N = p.gear_ratio;
    const double b = ReflectedDamping(p);
    const double speed =
        p.gear_efficiency * N * p.torque_constant * V /
        (p.resistance * b + p.gear_efficiency * N * N * p.torque_constant * p.back_emf_constant);
    const double current = (V - p.back_emf_constant * N * speed) / p.resistance;
    INFO("N = " << N << ", w = " << speed << " rad/s");

    DiagramBuilder builder;
    auto* motor = builder.AddNamedSystem<FingerMotor>("motor", p);
    auto* voltage = builder.AddNamedSystem<Constant>("V", V, "V");
    auto* load = builder.AddNamedSystem<Constant>("tau_ext", 0.0, "N*m");
    builder.Connect(*voltage, "y", *motor, "voltage");
    builder.Connect(*load, "y", *motor, "external_torque");
    auto diagram = builder.Build();
    Simulator sim(*diagram, nullptr, Precise());
    // The slowest pole is about -1 / (6 ms); 0.4 s is more than 60 time constants.
    sim.AdvanceTo(0.4);
    const Eigen::Vector3d x = MotorState(sim, *motor);
    CHECK(x[2] == Approx(speed).epsilon(1e-8));
    CHECK(x[0] == Approx(current).epsilon(1e-7));
    const auto& mc = sim.get_context().GetSubsystemContext(*motor);
    CHECK(motor->get_output_port("speed").Eval(mc)[0] == x[2]);
    CHECK(motor->get_output_port("torque").Eval(mc)[0] ==
          Approx(p.gear_efficiency * N * p.torque_constant * current).epsilon(1e-7));

    // The closed form is an exact equilibrium: the derivatives there vanish to rounding.
    FingerMotor alone(p);
    auto context = alone.CreateDefaultContext();
    context->SetContinuousState(Eigen::Vector3d(current, 1.0, speed));
    context->FixInputPort(0, Vector::Constant(1, V));
    context->FixInputPort(1, Vector::Zero(1));
    Vector xdot(3);
    alone.CalcTimeDerivatives(*context, VectorView(xdot.data(), 3));
    CHECK(std::abs(xdot[0]) < 1e-12 * V / p.inductance);
    CHECK(xdot[1] == speed);
    CHECK(std::abs(xdot[2]) < 1e-12 * TorquePerAmpere(p) * current / ReflectedInertia(p));
  }
}

TEST_CASE("at locked rotor the current rises with time constant L / R to the stall torque") {
  // The joint is held by an external torque equal and opposite to the motor's: omega' = 0, so
  // L di/dt = V - R i and i(t) = V / R (1 - exp(-t R / L)).
  for (const FingerMotorParameters& p : {FingerMotorParameters{}, OddMotor()}) {
    const double V = 12.0, tau = p.inductance / p.resistance;
    DiagramBuilder builder;
    auto* motor = builder.AddNamedSystem<FingerMotor>("motor", p);
    auto* voltage = builder.AddNamedSystem<Constant>("V", V, "V");
    auto* hold = builder.AddNamedSystem<Gain>("hold", -1.0);
    builder.Connect(*voltage, "y", *motor, "voltage");
    builder.Connect(motor->get_output_port("torque"), hold->get_input_port(0));
    builder.Connect(hold->get_output_port(0), motor->get_input_port("external_torque"));
    auto diagram = builder.Build();
    Simulator sim(*diagram, nullptr, Precise());
    for (double k : {0.5, 1.0, 2.0, 5.0}) {
      sim.AdvanceTo(k * tau);
      const Eigen::Vector3d x = MotorState(sim, *motor);
      INFO("t = " << k << " L/R");
      CHECK(x[0] == Approx(V / p.resistance * (1 - std::exp(-k))).epsilon(1e-8));
      CHECK(x[2] == 0.0);
      CHECK(x[1] == 0.0);
    }
    // One time constant reaches 1 - 1/e of the final current.
    sim.AdvanceTo(40 * tau);
    const auto& mc = sim.get_context().GetSubsystemContext(*motor);
    const double stall_torque =
        p.gear_efficiency * p.gear_ratio * p.torque_constant * V / p.resistance;
    CHECK(motor->get_output_port("torque").Eval(mc)[0] == Approx(stall_torque).epsilon(1e-9));
    CHECK(motor->get_output_port("current").Eval(mc)[0] == Approx(V / p.resistance).epsilon(1e-9));
  }
  // The defaults: 2.4 N*m at 12 V, as the header says.
  CHECK(TorquePerAmpere(FingerMotorParameters{}) * 12.0 / 4.0 == Approx(2.4).epsilon(1e-14));
}

TEST_CASE("a voltage step with a load torque follows the matrix exponential of the motor") {
  const FingerMotorParameters p = OddMotor();
  const Eigen::Vector2d u(3.0, -0.05);  // V, tau_ext
  // x(t) from the augmented system [x; 1]' = [[A, B u], [0, 0]] [x; 1], started at rest.
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M.topLeftCorner<3, 3>() = MotorA(p);
  M.topRightCorner<3, 1>() = MotorB(p) * u;
  DiagramBuilder builder;
  auto* motor = builder.AddNamedSystem<FingerMotor>("motor", p);
  auto* voltage = builder.AddNamedSystem<Constant>("V", u[0], "V");
  auto* load = builder.AddNamedSystem<Constant>("tau_ext", u[1], "N*m");
  builder.Connect(*voltage, "y", *motor, "voltage");
  builder.Connect(*load, "y", *motor, "external_torque");
  auto diagram = builder.Build();
  Simulator sim(*diagram, nullptr, Precise());
  for (double t : {2e-4, 1e-3, 5e-3, 2e-2}) {
    sim.AdvanceTo(t);
    const Eigen::Vector4d exact = (M * t).exp() * Eigen::Vector4d(0, 0, 0, 1);
    const Eigen::Vector3d x = MotorState(sim, *motor);
    INFO("t = " << t);
    for (int k = 0; k < 3; ++k) CHECK(x[k] == Approx(exact[k]).epsilon(1e-7).margin(1e-11));
  }
}

namespace {

struct ServoedJoint {
  std::unique_ptr<Diagram> diagram;
  FingerMotor* motor;
  FingerJointServo* servo;
  Constant* stiffness;
  Constant* load;
};

ServoedJoint MakeServoedJoint(const FingerMotorParameters& p, const FingerJointServoOptions& o,
                              double angle_command, double torque_command, double stiffness,
                              double external_torque) {
  DiagramBuilder builder;
  ServoedJoint j;
  j.motor = builder.AddNamedSystem<FingerMotor>("motor", p);
  j.servo = builder.AddNamedSystem<FingerJointServo>("servo", p, o);
  auto* theta_c = builder.AddNamedSystem<Constant>("theta_c", angle_command, "rad");
  auto* tau_c = builder.AddNamedSystem<Constant>("tau_c", torque_command, "N*m");
  j.stiffness = builder.AddNamedSystem<Constant>("K", stiffness, "N*m/rad");
  j.load = builder.AddNamedSystem<Constant>("tau_ext", external_torque, "N*m");
  builder.Connect(*theta_c, "y", *j.servo, "angle_command");
  builder.Connect(*tau_c, "y", *j.servo, "torque_command");
  builder.Connect(*j.stiffness, "y", *j.servo, "stiffness");
  builder.Connect(*j.motor, "angle", *j.servo, "angle");
  builder.Connect(*j.motor, "speed", *j.servo, "speed");
  builder.Connect(*j.servo, "voltage", *j.motor, "voltage");
  builder.Connect(*j.load, "y", *j.motor, "external_torque");
  j.diagram = builder.Build();
  return j;
}

// The equilibrium of the servoed joint: at rest, eta N K_t i = tau_d = -tau_ext, so
// theta = theta_c + (tau_c + tau_ext) / K.
Eigen::Vector3d Equilibrium(const FingerMotorParameters& p, double angle_command,
                            double torque_command, double stiffness, double external_torque) {
  return Eigen::Vector3d(-external_torque / TorquePerAmpere(p),
                         angle_command + (torque_command + external_torque) / stiffness, 0.0);
}

// A bound on |x(T) - x_eq| for the unsaturated linear closed loop started at x0: the 2-norm of
// exp(A_cl T) times |x0 - x_eq|, plus what the integrator's tolerances leave.
double ResidualBound(const FingerMotorParameters& p, double stiffness, double damping, double T,
                     const Eigen::Vector3d& x0, const Eigen::Vector3d& x_eq) {
  const Eigen::Matrix3d decay = (ClosedLoopA(p, stiffness, damping) * T).exp();
  const double norm = decay.jacobiSvd().singularValues()[0];
  return norm * (x0 - x_eq).norm() + 1e-8;
}

}  // namespace

TEST_CASE("the servoed joint is a spring of the commanded stiffness about the commanded angle") {
  for (const FingerMotorParameters& p : {FingerMotorParameters{}, OddMotor()}) {
    FingerJointServoOptions o;
    o.damping = 0.05;
    const double theta_c = 0.2, tau_c = 0.1, K = 2.0, T = 1.5;
    double theta[2];
    const double loads[2] = {0.3, -0.2};
    for (int run = 0; run < 2; ++run) {
      const Eigen::Vector3d eq = Equilibrium(p, theta_c, tau_c, K, loads[run]);
      // Exact: at the equilibrium the servo's voltage leaves every derivative at 0.
      FingerJointServo servo(p, o);
      auto sc = servo.CreateDefaultContext();
      sc->FixInputPort(0, Vector::Constant(1, theta_c));
      sc->FixInputPort(1, Vector::Constant(1, tau_c));
      sc->FixInputPort(2, Vector::Constant(1, K));
      sc->FixInputPort(3, Vector::Constant(1, eq[1]));
      sc->FixInputPort(4, Vector::Zero(1));
      const double V = servo.get_output_port("voltage").Eval(*sc)[0];
      CHECK(V == Approx(p.resistance * eq[0]).epsilon(1e-14));
      FingerMotor motor(p);
      auto mc = motor.CreateDefaultContext();
      mc->SetContinuousState(eq);
      mc->FixInputPort(0, Vector::Constant(1, V));
      mc->FixInputPort(1, Vector::Constant(1, loads[run]));
      Vector xdot(3);
      motor.CalcTimeDerivatives(*mc, VectorView(xdot.data(), 3));
      CHECK(std::abs(xdot[0]) < 1e-12 * std::abs(V) / p.inductance);
      CHECK(std::abs(xdot[2]) < 1e-12);

      // Simulated from rest at 0: the residual after T is within the closed loop's bound.
      auto joint = MakeServoedJoint(p, o, theta_c, tau_c, K, loads[run]);
      Simulator sim(*joint.diagram, nullptr, Precise());
      // Half way through the settling the state still agrees with the linear closed loop, which
      // shows the voltage never saturated (0.5 N*m at most needs 2.5 V of 12).
      const double t_mid = 0.02;
      sim.AdvanceTo(t_mid);
      const Eigen::Matrix3d A = ClosedLoopA(p, K, o.damping);
      const Eigen::Vector3d mid = eq + (A * t_mid).exp() * (Eigen::Vector3d::Zero() - eq);
      const Eigen::Vector3d x_mid = MotorState(sim, *joint.motor);
      CHECK((x_mid - mid).norm() < 1e-7);
      sim.AdvanceTo(T);
      const Eigen::Vector3d x = MotorState(sim, *joint.motor);
      const double bound = ResidualBound(p, K, o.damping, T, Eigen::Vector3d::Zero(), eq);
      INFO("bound " << bound);
      CHECK(bound < 1e-7);
      CHECK(std::abs(x[1] - eq[1]) < bound);
      theta[run] = x[1];
    }
    // The measured stiffness: the change of external torque over the change of angle.
    const double measured = (loads[0] - loads[1]) / (theta[0] - theta[1]);
    CHECK(measured == Approx(K).epsilon(1e-6));
  }
}

TEST_CASE("switching the stiffness input moves the joint to the deflection of the new spring") {
  const FingerMotorParameters p;
  const FingerJointServoOptions o;
  const double theta_c = -0.1, tau_c = 0.0, load = 0.25;
  auto joint = MakeServoedJoint(p, o, theta_c, tau_c, 2.0, load);
  Simulator sim(*joint.diagram, nullptr, Precise());
  sim.AdvanceTo(1.5);
  const Eigen::Vector3d first = Equilibrium(p, theta_c, tau_c, 2.0, load);
  CHECK(MotorState(sim, *joint.motor)[1] == Approx(first[1]).epsilon(1e-7));
  // A softer spring: 0.25 / 0.5 = 0.5 rad of deflection instead of 0.125.
  auto& kc = sim.get_mutable_context().GetMutableSubsystemContext(*joint.stiffness);
  kc.SetNumericParameter(joint.stiffness->GetParameterIndex("value"), 0.5);
  const double T = 3.0;
  sim.AdvanceTo(1.5 + T);
  const Eigen::Vector3d second = Equilibrium(p, theta_c, tau_c, 0.5, load);
  CHECK(second[1] == Approx(0.4).epsilon(1e-14));
  const double bound = ResidualBound(p, 0.5, o.damping, T, first, second);
  CHECK(bound < 1e-7);
  CHECK(std::abs(MotorState(sim, *joint.motor)[1] - second[1]) < bound);
}

TEST_CASE("the servo's voltage is the hand-computed law, clipped to the supply voltage") {
  const FingerMotorParameters p;  // R = 4 ohm, K_t = K_e = 8e-3, N = 100, eta = 1
  FingerJointServoOptions o;
  o.damping = 0.05;
  o.supply_voltage = 12.0;
  FingerJointServo servo(p, o);
  auto c = servo.CreateDefaultContext();
  const auto set = [&](double theta_c, double tau_c, double K, double theta, double omega) {
    c->FixInputPort(0, Vector::Constant(1, theta_c));
    c->FixInputPort(1, Vector::Constant(1, tau_c));
    c->FixInputPort(2, Vector::Constant(1, K));
    c->FixInputPort(3, Vector::Constant(1, theta));
    c->FixInputPort(4, Vector::Constant(1, omega));
  };
  const auto voltage = [&] { return servo.get_output_port("voltage").Eval(*c)[0]; };
  const auto demand = [&] { return servo.get_output_port("torque_demand").Eval(*c)[0]; };
  // tau_d = 0.1 + 2 (0.2 - 0.1) - 0.05 * 0.5 = 0.275 N*m; V = 4 * 0.275 / 0.8 + 0.8 * 0.5.
  set(0.2, 0.1, 2.0, 0.1, 0.5);
  CHECK(demand() == Approx(0.275).epsilon(1e-14));
  CHECK(voltage() == Approx(1.375 + 0.4).epsilon(1e-14));
  // tau_d = 10 N*m would need 50 V: clipped to +12 V, and -12 V the other way.
  set(1.0, 0.0, 10.0, 0.0, 0.0);
  CHECK(voltage() == 12.0);
  set(-1.0, 0.0, 10.0, 0.0, 0.0);
  CHECK(voltage() == -12.0);
  // The supply is a parameter: 6 V.
  c->SetNumericParameter(servo.GetParameterIndex("supply_voltage"), 6.0);
  CHECK(voltage() == -6.0);
  // A negative stiffness is taken as 0: only tau_c = 0.1 N*m, V = 0.5 V.
  set(1.0, 0.1, -3.0, 0.0, 0.0);
  CHECK(demand() == Approx(0.1).epsilon(1e-14));
  CHECK(voltage() == Approx(0.5).epsilon(1e-14));
}

TEST_CASE("a saturated servo drives the joint no faster than the supply voltage allows") {
  // A huge step: the voltage sits at +V_s, so the joint cannot exceed the no-load speed at V_s.
  const FingerMotorParameters p;
  FingerJointServoOptions o;
  o.supply_voltage = 12.0;
  auto joint = MakeServoedJoint(p, o, 50.0, 0.0, 10.0, 0.0);
  Simulator sim(*joint.diagram, nullptr, Precise());
  sim.AdvanceTo(0.3);
  const double N = p.gear_ratio, b = ReflectedDamping(p);
  const double no_load = N * p.torque_constant * 12.0 /
                         (p.resistance * b + N * N * p.torque_constant * p.back_emf_constant);
  const Eigen::Vector3d x = MotorState(sim, *joint.motor);
  // Still far from 50 rad, so still saturated: running at the no-load speed of 12 V.
  CHECK(x[1] < 50.0);
  CHECK(x[2] == Approx(no_load).epsilon(1e-6));
  const auto& sc = sim.get_context().GetSubsystemContext(*joint.servo);
  CHECK(joint.servo->get_output_port("voltage").Eval(sc)[0] == 12.0);
}

TEST_CASE("the motor and servo reject parameters outside their ranges") {
  FingerMotorParameters p;
  p.resistance = 0;
  CHECK_THROWS_WITH(FingerMotor(p), Contains("FingerMotor") && Contains("resistance"));
  p = {};
  p.gear_efficiency = 1.5;
  CHECK_THROWS_WITH(FingerMotor(p), Contains("gear_efficiency"));
  p = {};
  p.rotor_inertia = 0;
  p.load_inertia = 0;
  CHECK_THROWS_WITH(FingerMotor(p), Contains("load_inertia"));
  FingerJointServoOptions o;
  o.supply_voltage = -1;
  CHECK_THROWS_WITH(FingerJointServo(FingerMotorParameters{}, o),
                    Contains("FingerJointServo") && Contains("supply_voltage"));
  FingerMotor motor;
  CHECK(motor.get_parameter_spec(motor.GetParameterIndex("torque_constant")).unit == "N*m/A");
  CHECK(motor.get_output_port("torque").size() == 1);
  CHECK(motor.get_input_port("external_torque").size() == 1);
}
