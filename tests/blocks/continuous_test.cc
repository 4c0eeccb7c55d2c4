// Continuous blocks against closed forms: LinearSystem against the matrix exponential, transfer
// function step responses against their analytic expressions (and a third-order one against an
// independently built observable realisation), the filtered derivative of a ramp and a sine,
// and the Integrator on a sine input.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <memory>
#include <unsupported/Eigen/MatrixFunctions>

#include "blocks/continuous/derivative.h"
#include "blocks/continuous/integrator.h"
#include "blocks/continuous/linear_system.h"
#include "blocks/continuous/transfer_function.h"
#include "blocks/math/gain.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "time_signal.h"

using namespace handsim;

namespace {

using testing::TimeSignal;

SimulatorConfig Tight() {
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  return config;
}

// A root leaf with its input fixed to `u`, ready to simulate.
std::unique_ptr<Simulator> SimulateWithFixedInput(const System& system, const Vector& u) {
  auto context = system.CreateDefaultContext();
  context->FixInputPort(0, u);
  return std::make_unique<Simulator>(system, std::move(context), Tight());
}

Vector Scalar(double v) { return Vector::Constant(1, v); }

// x(t) of x' = A x + B u for constant u, from exp([A B u; 0 0] t) [x0; 1].
Vector ExactLinearState(const Matrix& A, const Matrix& B, const Vector& u, const Vector& x0,
                        double t) {
  const Eigen::Index n = A.rows();
  Matrix M = Matrix::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = A;
  M.topRightCorner(n, 1) = B * u;
  Vector z(n + 1);
  z << x0, 1.0;
  return ((M * t).exp() * z).head(n);
}

// Simulates a SISO transfer function under a unit step at t = 0 and compares with `exact`.
void CheckStepResponse(const TransferFunction& tf, const std::function<double(double)>& exact,
                       double tolerance) {
  auto sim = SimulateWithFixedInput(tf, Scalar(1.0));
  const OutputPort& y = tf.get_output_port(0);
  CHECK(y.Eval(sim->get_context())[0] == Approx(exact(0.0)).margin(tolerance));
  for (double t : {0.05, 0.2, 0.5, 1.0, 2.0, 5.0}) {
    sim->AdvanceTo(t);
    INFO("t = " << t);
    CHECK(y.Eval(sim->get_context())[0] == Approx(exact(t)).margin(tolerance));
  }
}

}  // namespace

TEST_CASE("LinearSystem follows the matrix exponential from an initial state under a step") {
  // A lightly damped oscillator with a second, slow real mode; D = 0.
  Matrix A(3, 3), B(3, 1), C(1, 3), D = Matrix::Zero(1, 1);
  A << 0, 1, 0,       //
      -9, -0.6, 0.5,  //
      0, 0, -0.3;
  B << 0, 1, 2;
  C << 1, 0, -0.5;
  const Vector x0 = Eigen::Vector3d(0.5, -1.0, 0.25);
  const Vector u = Scalar(1.5);
  LinearSystem sys(A, B, C, D, x0);
  auto sim = SimulateWithFixedInput(sys, u);
  for (double t : {0.1, 0.5, 1.0, 2.5, 6.0}) {
    sim->AdvanceTo(t);
    INFO("t = " << t);
    const Vector x = ExactLinearState(A, B, u, x0, t);
    CHECK((sim->get_context().get_continuous_state() - x).norm() < 1e-8);
    CHECK(sys.get_output_port(0).Eval(sim->get_context())[0] == Approx((C * x)(0)).margin(1e-8));
  }
}

TEST_CASE("a MIMO LinearSystem with feedthrough outputs C x + D u along the exact trajectory") {
  Matrix A(2, 2), B(2, 2), C(2, 2), D(2, 2);
  A << -1, 2, -2, -1;
  B << 1, 0, 0.5, 1;
  C << 1, 1, 0, 2;
  D << 0.5, 0, 0, -1;
  const Vector u = Eigen::Vector2d(1.0, -0.5);
  LinearSystem sys(A, B, C, D);  // x(0) = 0
  CHECK(sys.has_direct_feedthrough());
  auto sim = SimulateWithFixedInput(sys, u);
  // At t = 0 only the feedthrough is visible.
  CHECK((sys.get_output_port(0).Eval(sim->get_context()) - D * u).norm() < 1e-15);
  for (double t : {0.2, 1.0, 3.0}) {
    sim->AdvanceTo(t);
    INFO("t = " << t);
    const Vector y = C * ExactLinearState(A, B, u, Vector::Zero(2), t) + D * u;
    CHECK((sys.get_output_port(0).Eval(sim->get_context()) - y).norm() < 1e-8);
  }
}

TEST_CASE("LinearSystem parameters can be changed in the Context and take effect") {
  Matrix A(1, 1), B(1, 1), C(1, 1), D = Matrix::Zero(1, 1);
  A << -1;
  B << 1;
  C << 1;
  LinearSystem sys(A, B, C, D, Scalar(2.0));
  auto context = sys.CreateDefaultContext();
  context->FixInputPort(0, Scalar(0.0));
  context->SetNumericParameter(sys.a_index(), Matrix::Constant(1, 1, -3.0));
  context->SetNumericParameter(sys.c_index(), Matrix::Constant(1, 1, 4.0));
  Simulator sim(sys, std::move(context), Tight());
  sim.AdvanceTo(0.7);
  // y = 4 * 2 exp(-3 t)
  CHECK(sys.get_output_port(0).Eval(sim.get_context())[0] ==
        Approx(8 * std::exp(-3 * 0.7)).margin(1e-8));
}

TEST_CASE("LinearSystem with D = 0 declares no feedthrough and keeps D at zero") {
  Matrix A(1, 1), B(1, 1), C(1, 1);
  A << -2;
  B << 1;
  C << 1;
  LinearSystem strictly_proper(A, B, C, Matrix::Zero(1, 1));
  const DependsOn& deps = strictly_proper.get_output_port(0).depends_on();
  CHECK_FALSE(deps.all());
  CHECK(deps.names().empty());
  auto context = strictly_proper.CreateDefaultContext();
  CHECK_THROWS_AS(context->SetNumericParameter(strictly_proper.d_index(), 1.0), DiagramError);
  CHECK_NOTHROW(context->SetNumericParameter(strictly_proper.d_index(), 0.0));

  LinearSystem with_feedthrough(A, B, C, Matrix::Constant(1, 1, 0.5));
  CHECK(with_feedthrough.get_output_port(0).depends_on().all());
  auto context2 = with_feedthrough.CreateDefaultContext();
  CHECK_NOTHROW(context2->SetNumericParameter(with_feedthrough.d_index(), -3.0));

  // Without feedthrough the block closes a loop with a Gain without an algebraic loop:
  // x' = -2 x + (-k x) with y = x, from x(0) = 1.
  DiagramBuilder b;
  auto* plant = b.AddNamedSystem<LinearSystem>("plant", A, B, C, Matrix::Zero(1, 1), Scalar(1.0));
  auto* feedback = b.AddNamedSystem<Gain>("feedback", -3.0);
  b.Connect(*plant, *feedback);
  b.Connect(*feedback, *plant);
  auto diagram = b.Build();
  Simulator sim(*diagram, nullptr, Tight());
  sim.AdvanceTo(0.4);
  CHECK(plant->get_output_port(0).Eval(sim.get_context())[0] ==
        Approx(std::exp(-5 * 0.4)).margin(1e-8));
}

TEST_CASE("LinearSystem rejects matrices of inconsistent sizes, naming the matrix") {
  const Matrix A = Matrix::Identity(2, 2), B = Matrix::Ones(2, 1), C = Matrix::Ones(1, 2),
               D = Matrix::Zero(1, 1);
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(LinearSystem(Matrix::Ones(2, 3), B, C, D),
                    Contains("LinearSystem") && Contains("matrix A"));
  CHECK_THROWS_WITH(LinearSystem(A, Matrix::Ones(3, 1), C, D), Contains("matrix B"));
  CHECK_THROWS_WITH(LinearSystem(A, Matrix::Ones(2, 0), C, D), Contains("matrix B"));
  CHECK_THROWS_WITH(LinearSystem(A, B, Matrix::Ones(1, 3), D), Contains("matrix C"));
  CHECK_THROWS_WITH(LinearSystem(A, B, C, Matrix::Zero(2, 1)), Contains("matrix D"));
  CHECK_THROWS_WITH(LinearSystem(A, B, C, D, Vector::Zero(3)), Contains("initial_state"));
  Matrix bad = A;
  bad(0, 1) = std::nan("");
  CHECK_THROWS_WITH(LinearSystem(bad, B, C, D), Contains("matrix A"));
}

TEST_CASE("a first-order lag 1/(tau s + 1) has the step response 1 - exp(-t/tau)") {
  const double tau = 0.4;
  TransferFunction lag({1.0}, {tau, 1.0});
  CHECK(lag.order() == 1);
  CHECK_FALSE(lag.has_direct_feedthrough());
  CHECK_FALSE(lag.get_output_port(0).depends_on().all());
  CheckStepResponse(
      lag, [&](double t) { return 1 - std::exp(-t / tau); }, 1e-9);
}

TEST_CASE(
    "a second-order w^2/(s^2 + 2 zeta w s + w^2) has the analytic underdamped step response") {
  const double w = 6.0, zeta = 0.25;
  TransferFunction second({w * w}, {1.0, 2 * zeta * w, w * w});
  const double wd = w * std::sqrt(1 - zeta * zeta), phi = std::acos(zeta);
  CheckStepResponse(
      second,
      [&](double t) {
        return 1 - std::exp(-zeta * w * t) / std::sqrt(1 - zeta * zeta) * std::sin(wd * t + phi);
      },
      1e-8);
}

TEST_CASE("a biproper (s + 2)/(s + 1) has the step response 2 - exp(-t) and feedthrough 1") {
  TransferFunction lead({1.0, 2.0}, {1.0, 1.0});
  CHECK(lead.has_direct_feedthrough());
  CHECK(lead.get_output_port(0).depends_on().all());
  // (s + 2)/((s + 1) s) = 2/s - 1/(s + 1); y(0+) = 1, the high-frequency gain.
  CheckStepResponse(
      lead, [](double t) { return 2 - std::exp(-t); }, 1e-9);
}

TEST_CASE(
    "a third-order transfer function with a non-monic denominator matches an observable "
    "realisation") {
  // (4 s^2 + 6 s + 2)/(2 s^3 + 8 s^2 + 12 s + 8) = (2 s^2 + 3 s + 1)/(s^3 + 4 s^2 + 6 s + 4).
  TransferFunction tf({4.0, 6.0, 2.0}, {2.0, 8.0, 12.0, 8.0});
  CHECK(tf.order() == 3);
  CHECK_FALSE(tf.has_direct_feedthrough());
  // Observable canonical form of the monic version: a different realisation than the block's.
  Matrix A(3, 3), B(3, 1), C(1, 3);
  A << -4, 1, 0,  //
      -6, 0, 1,   //
      -4, 0, 0;
  B << 2, 3, 1;
  C << 1, 0, 0;
  CheckStepResponse(
      tf,
      [&](double t) { return (C * ExactLinearState(A, B, Scalar(1.0), Vector::Zero(3), t))(0); },
      1e-9);
}

TEST_CASE("TransferFunction ignores leading numerator zeros and rejects improper or bad input") {
  TransferFunction tf({0.0, 0.0, 3.0}, {1.0, 3.0});  // 3/(s + 3)
  CHECK_FALSE(tf.has_direct_feedthrough());
  CheckStepResponse(
      tf, [](double t) { return 1 - std::exp(-3 * t); }, 1e-9);
  TransferFunction gain({2.0}, {4.0});  // no state: y = u/2
  auto context = gain.CreateDefaultContext();
  context->FixInputPort(0, Scalar(3.0));
  CHECK(gain.get_output_port(0).Eval(*context)[0] == 1.5);
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(TransferFunction({1.0, 0.0, 0.0}, {1.0, 1.0}), Contains("proper"));
  CHECK_THROWS_WITH(TransferFunction({1.0}, {0.0, 1.0}), Contains("leading denominator"));
  CHECK_THROWS_WITH(TransferFunction({}, {1.0}), Contains("TransferFunction"));
}

TEST_CASE("the filtered derivative of a ramp a t is a (1 - exp(-t/tau)) and converges to a") {
  const double a = 3.0, tau = 0.01;
  DiagramBuilder b;
  auto* ramp = b.AddNamedSystem<TimeSignal>("ramp", [a](double t) { return a * t; });
  auto* derivative = b.AddNamedSystem<Derivative>("derivative", tau);
  b.Connect(*ramp, *derivative);
  auto diagram = b.Build();
  Simulator sim(*diagram, nullptr, Tight());
  const OutputPort& y = derivative->get_output_port(0);
  for (double t : {0.005, 0.01, 0.03, 0.1, 0.3}) {
    sim.AdvanceTo(t);
    INFO("t = " << t);
    CHECK(y.Eval(sim.get_context())[0] == Approx(a * (1 - std::exp(-t / tau))).margin(1e-8));
  }
  CHECK(y.Eval(sim.get_context())[0] == Approx(a).epsilon(1e-9));
}

TEST_CASE("the filtered derivative of sin(w t) is the exact filtered response, near w cos(w t)") {
  const double w = 2.0, tau = 1e-3;
  DiagramBuilder b;
  auto* sine = b.AddNamedSystem<TimeSignal>("sine", [w](double t) { return std::sin(w * t); });
  auto* derivative = b.AddNamedSystem<Derivative>("derivative", tau);
  b.Connect(*sine, *derivative);
  auto diagram = b.Build();
  Simulator sim(*diagram, nullptr, Tight());
  // s/(tau s + 1) * w/(s^2 + w^2): steady state [w cos + w^2 tau sin]/(1 + w^2 tau^2) and the
  // transient -w/(1 + w^2 tau^2) exp(-t/tau) that makes y(0) = 0.
  const double k = w / (1 + w * w * tau * tau);
  auto exact = [&](double t) {
    return k * (std::cos(w * t) + w * tau * std::sin(w * t) - std::exp(-t / tau));
  };
  const OutputPort& y = derivative->get_output_port(0);
  for (double t : {0.0005, 0.002, 0.1, 0.8, 1.6, 3.0}) {
    sim.AdvanceTo(t);
    INFO("t = " << t);
    const double measured = y.Eval(sim.get_context())[0];
    CHECK(measured == Approx(exact(t)).margin(1e-7));
    // Past the transient it is the true derivative up to the filter's error of about w^2 tau.
    if (t > 20 * tau) CHECK(std::abs(measured - w * std::cos(w * t)) < 1.2 * w * w * tau);
  }
}

TEST_CASE("Derivative refuses a non-positive time constant, at construction and as a parameter") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(Derivative(0.0), Contains("Derivative") && Contains("tau"));
  CHECK_THROWS_WITH(Derivative(-1.0), Contains("tau"));
  CHECK_THROWS_WITH(Derivative(0.1, 0), Contains("size"));
  Derivative d(0.1, 2);
  auto context = d.CreateDefaultContext();
  CHECK_THROWS_AS(context->SetNumericParameter(d.tau_index(), 0.0), DiagramError);
  CHECK_NOTHROW(context->SetNumericParameter(d.tau_index(), 0.05));
  // Vector input, element by element: y = (u - x)/tau with x = 0.
  context->FixInputPort(0, Eigen::Vector2d(1.0, -2.0));
  const auto y = d.get_output_port(0).Eval(*context);
  CHECK(y[0] == Approx(20.0));
  CHECK(y[1] == Approx(-40.0));
}

TEST_CASE("the Integrator of sin(t) started at -1 is -cos(t)") {
  DiagramBuilder b;
  auto* sine = b.AddNamedSystem<TimeSignal>("sine", [](double t) { return std::sin(t); });
  auto* integrator = b.AddNamedSystem<Integrator>("integrator", Scalar(-1.0));
  b.Connect(*sine, *integrator);
  auto diagram = b.Build();
  Simulator sim(*diagram, nullptr, Tight());
  for (double t : {0.3, 1.0, 2.0, 4.0, 7.0}) {
    sim.AdvanceTo(t);
    INFO("t = " << t);
    CHECK(integrator->get_output_port(0).Eval(sim.get_context())[0] ==
          Approx(-std::cos(t)).margin(1e-8));
  }
}

TEST_CASE("the Integrator of a fixed vector input grows linearly from its initial value") {
  Integrator integrator(Eigen::Vector2d(1.0, -2.0));
  CHECK_FALSE(integrator.get_output_port(0).depends_on().all());
  auto sim = SimulateWithFixedInput(integrator, Eigen::Vector2d(0.5, 3.0));
  sim->AdvanceTo(2.0);
  const auto y = integrator.get_output_port(0).Eval(sim->get_context());
  CHECK(y[0] == Approx(2.0).epsilon(1e-10));
  CHECK(y[1] == Approx(4.0).epsilon(1e-10));
}
