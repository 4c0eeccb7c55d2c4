// Each integrator against closed-form solutions: the harmonic oscillator, Robertson's stiff
// problem (mass conservation and reference values), and first-order convergence of Euler.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "framework/simulator.h"
#include "test_systems.h"

using namespace handsim;
using handsim::testing::HarmonicOscillator;
using handsim::testing::Robertson;

namespace {
double OscillatorError(const std::string& integrator, double rtol, double fixed_step) {
  const double omega = 2 * M_PI;  // period 1 s
  HarmonicOscillator osc(omega);
  SimulatorConfig config;
  config.integrator = integrator;
  config.rtol = rtol;
  config.atol = rtol * 1e-2;
  config.fixed_step = fixed_step;
  Simulator sim(osc, nullptr, config);
  sim.AdvanceTo(10.0);  // ten periods
  const auto x = sim.get_context().get_continuous_state();
  // Exact: x = cos(omega t), v = -omega sin(omega t); at t = 10 s: (1, 0).
  return std::max(std::abs(x[0] - std::cos(omega * 10.0)),
                  std::abs(x[1] + omega * std::sin(omega * 10.0)) / omega);
}
}  // namespace

TEST_CASE(
    "harmonic oscillator: adaptive integrators at rtol 1e-8 stay within 1e-6 over 10 periods") {
  for (const std::string name : {"cvode-adams", "arkode-erk"}) {
    INFO(name);
    CHECK(OscillatorError(name, 1e-8, 0) < 1e-6);
  }
  // BDF's phase error on an undamped oscillator is larger: 1.2e-6 at rtol 1e-8 (measured), so
  // it is held to 1e-6 at rtol 1e-9 and to a tenfold looser bound at 1e-8.
  CHECK(OscillatorError("cvode-bdf", 1e-9, 0) < 1e-6);
  CHECK(OscillatorError("cvode-bdf", 1e-8, 0) < 1e-5);
}

TEST_CASE("harmonic oscillator: rk4 with 1 ms steps stays within 1e-6 over 10 periods") {
  // RK4's global error is O(h^4): (2 pi 1e-3)^4 * 10 periods is far below 1e-6.
  CHECK(OscillatorError("rk4", 0, 1e-3) < 1e-6);
}

TEST_CASE("euler converges at first order: halving the step halves the error") {
  const double e1 = OscillatorError("euler", 0, 1e-4);
  const double e2 = OscillatorError("euler", 0, 5e-5);
  CHECK(e1 / e2 == Approx(2.0).epsilon(0.05));
}

TEST_CASE("rk2 (Heun) converges at second order with two RHS per step") {
  const double e1 = OscillatorError("rk2", 0, 2e-3);
  const double e2 = OscillatorError("rk2", 0, 1e-3);
  CHECK(e1 / e2 == Approx(4.0).epsilon(0.05));
  // On x'' = -w^2 x a second-order step multiplies by 1 + z + z^2 / 2 (z = i w h): amplitude
  // error (w h)^4 / 8 per step, over 10 s at 1 ms with w = 2 pi 1e4 * (2 pi 1e-3)^4 / 8 =
  // 1.9e-6; phase error (w h)^3 / 6 per step, 1e4 * 4.1e-8 = 4.1e-4 rad: |x - cos| about 4e-4.
  CHECK(e2 < 6e-4);
  CHECK(e2 > 2e-4);
  HarmonicOscillator osc(2 * M_PI);
  SimulatorConfig config;
  config.integrator = "rk2";
  config.fixed_step = 1e-3;
  Simulator sim(osc, nullptr, config);
  sim.AdvanceTo(1.0);
  CHECK(sim.statistics().rhs_evaluations <= 2 * sim.statistics().steps + 2);
}

namespace {
// x' = -x + u with u = x / 2 sampled every millisecond and held.
class SampledDecay final : public LeafSystem {
 public:
  SampledDecay() {
    DeclareContinuousState(Vector::Ones(1));
    DeclareDiscreteState(Vector::Zero(1));
    DeclarePeriodicDiscreteUpdateEvent(1e-3, 0, &SampledDecay::Sample);
  }
  void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
    d[0] = -c.get_continuous_state()[0] + c.get_discrete_state()[0];
  }

 private:
  void Sample(const Context& c, DiscreteValues* next) const {
    next->get_mutable_vector()[0] = 0.5 * c.get_continuous_state()[0];
  }
};
}  // namespace

TEST_CASE("rk2 costs two RHS evaluations per step also when a periodic update restarts it") {
  // A 1 ms update restarts the integrator before every step: nothing of the last step may be
  // evaluated for a next step that will not use it.
  SampledDecay system;
  SimulatorConfig config;
  config.integrator = "rk2";
  config.fixed_step = 1e-3;
  Simulator sim(system, nullptr, config);
  sim.AdvanceTo(0.1);
  INFO(sim.statistics().rhs_evaluations << " RHS evaluations in " << sim.statistics().steps
                                        << " steps");
  CHECK(sim.statistics().steps == 100);
  CHECK(sim.statistics().rhs_evaluations <= 2 * sim.statistics().steps + 2);
  // Exact for the sampled loop: between samples x' = -x + u with u held, so each 1 ms step maps
  // x to u + (x - u) e^-h; rk2 matches that to O(h^3) per step.
  double x = 1, u = 0;
  for (int k = 0; k < 100; ++k) {
    u = 0.5 * x;
    x = u + (x - u) * std::exp(-1e-3);
  }
  CHECK(sim.get_context().get_continuous_state()[0] == Approx(x).epsilon(1e-6));
}

TEST_CASE("rk4 converges at fourth order") {
  const double e1 = OscillatorError("rk4", 0, 2e-2);
  const double e2 = OscillatorError("rk4", 0, 1e-2);
  CHECK(e1 / e2 == Approx(16.0).epsilon(0.1));
}

namespace {
// x'' = -omega^2 x, optionally with a witness that never fires (it switches the rk4 solver to
// its root-finding form).
class WatchedOscillator final : public LeafSystem {
 public:
  WatchedOscillator(double omega, bool watched) : omega_(omega) {
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0));
    if (watched)
      DeclareWitnessFunction("never", WitnessDirection::kCrossing, &WatchedOscillator::Guard);
  }
  void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
    const auto x = c.get_continuous_state();
    d[0] = x[1];
    d[1] = -omega_ * omega_ * x[0];
  }

 private:
  double Guard(const Context& c) const { return 10.0 + c.get_continuous_state()[0]; }
  double omega_;
};
}  // namespace

namespace {
// x'' = -9 x (x' = A x) for 100 steps of h = 0.01 with a fixed-step method whose one step is
// x -> R x: the state must be R^100 x0, and the method must cost `stages` RHS evaluations per
// step (one more in all with a witness: the weightless last stage f(t + h, y_new), reused as the
// next first stage).
void CheckExactFixedStep(const std::string& integrator, int stages,
                         const std::function<Eigen::Matrix2d(const Eigen::Matrix2d&)>& step) {
  const double omega = 3.0, h = 0.01;
  Eigen::Matrix2d A;
  A << 0, 1, -omega * omega, 0;
  const Eigen::Matrix2d R = step(h * A);
  Eigen::Vector2d expected(1.0, 0.0);
  for (int k = 0; k < 100; ++k) expected = R * expected;
  for (const bool watched : {false, true}) {
    INFO(integrator << " with a witness: " << watched);
    WatchedOscillator osc(omega, watched);
    SimulatorConfig config;
    config.integrator = integrator;
    config.fixed_step = h;
    Simulator sim(osc, nullptr, config);
    sim.AdvanceTo(100 * h);
    const auto x = sim.get_context().get_continuous_state();
    CHECK(x[0] == Approx(expected[0]).margin(1e-13));
    CHECK(x[1] == Approx(expected[1]).margin(1e-12));
    CHECK(sim.statistics().steps == 100);
    CHECK(sim.statistics().rhs_evaluations == 100 * stages + (watched ? 1 : 0));
  }
}
}  // namespace

TEST_CASE("rk4 is the classical method exactly, at four RHS evaluations per step") {
  // R = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24. Any other 4th-order table, or a stale first
  // stage, gives a different matrix.
  CheckExactFixedStep("rk4", 4, [](const Eigen::Matrix2d& hA) {
    return Eigen::Matrix2d(Eigen::Matrix2d::Identity() + hA + hA * hA / 2 + hA * hA * hA / 6 +
                           hA * hA * hA * hA / 24);
  });
}

TEST_CASE("rk2 is Heun's method exactly, at two RHS evaluations per step") {
  CheckExactFixedStep("rk2", 2, [](const Eigen::Matrix2d& hA) {
    return Eigen::Matrix2d(Eigen::Matrix2d::Identity() + hA + hA * hA / 2);
  });
}

TEST_CASE("Robertson: cvode-bdf solves the stiff problem in few steps and conserves mass") {
  for (bool analytic : {false, true}) {
    INFO("analytic Jacobian: " << analytic);
    Robertson rob(analytic);
    SimulatorConfig config;
    config.integrator = "cvode-bdf";
    config.rtol = 1e-6;
    config.atol = 1e-12;
    Simulator sim(rob, nullptr, config);
    sim.AdvanceTo(40.0);
    const auto y = sim.get_context().get_continuous_state();
    // Reference values at t = 40 (Hairer & Wanner, Solving ODEs II).
    CHECK(y[0] == Approx(0.7158270687).epsilon(1e-4));
    CHECK(y[1] == Approx(9.185534764e-6).epsilon(1e-3));
    CHECK(y[2] == Approx(0.2841637457).epsilon(1e-4));
    CHECK(y.sum() == Approx(1.0).epsilon(1e-9));
    const SimulatorStatistics& st = sim.statistics();
    CHECK(st.steps < 400);
    CHECK(st.jacobian_evaluations > 0);
    if (analytic) CHECK(st.jacobian_rhs_evaluations == 0);
    if (!analytic) CHECK(st.jacobian_rhs_evaluations > 0);
  }
}

TEST_CASE("Robertson: an explicit method needs far more steps than cvode-bdf") {
  Robertson a(false), b(false);
  SimulatorConfig stiff;
  stiff.rtol = 1e-6;
  stiff.atol = 1e-12;
  SimulatorConfig explicit_config = stiff;
  explicit_config.integrator = "arkode-erk";
  Simulator s1(a, nullptr, stiff), s2(b, nullptr, explicit_config);
  s1.AdvanceTo(100.0);
  s2.AdvanceTo(100.0);
  CHECK(s2.statistics().steps > 20 * s1.statistics().steps);
}

TEST_CASE("an unknown integrator name is refused with the list of names") {
  HarmonicOscillator osc(1.0);
  SimulatorConfig config;
  config.integrator = "cvode-bdff";
  Simulator sim(osc, nullptr, config);
  CHECK_THROWS_WITH(sim.Initialize(), Catch::Contains("unknown integrator 'cvode-bdff'") &&
                                          Catch::Contains("cvode-bdf, cvode-adams, arkode-erk"));
}

namespace {
// x' = x^2 from x(0) = 1: x = 1 / (1 - t) blows up at t = 1.
class FiniteTimeBlowUp final : public LeafSystem {
 public:
  FiniteTimeBlowUp() { DeclareContinuousState(Vector::Constant(1, 1.0)); }
  void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
    d[0] = c.get_continuous_state()[0] * c.get_continuous_state()[0];
  }
};
}  // namespace

TEST_CASE("a solver failure says when, and the state of every block") {
  FiniteTimeBlowUp blow_up;
  blow_up.set_name("runaway");
  Simulator sim(blow_up);
  try {
    sim.AdvanceTo(2.0);
    FAIL("the integration past t = 1 succeeded");
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("runaway") != std::string::npos);
    CHECK(m.find("t = 0.9") != std::string::npos);  // it fails just before the blow-up
  }
  CHECK(sim.get_context().get_time() < 1.0);
}

namespace {
// x' = -1e6 sign(x): a relay the error control cannot step across.
class Chatter final : public LeafSystem {
 public:
  Chatter() { DeclareContinuousState(Vector::Constant(1, 1e-3)); }
  void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
    d[0] = c.get_continuous_state()[0] > 0 ? -1e6 : 1e6;
  }
};
}  // namespace

TEST_CASE("a simulation that grinds stops at max_steps with the time and every block's state") {
  Chatter chatter;
  chatter.set_name("relay");
  SimulatorConfig config;
  config.integrator = "cvode-adams";
  config.rtol = 1e-10;
  config.atol = 1e-14;
  config.max_steps = 20000;  // CVODE alone would grind on with ever smaller steps
  Simulator sim(chatter, nullptr, config);
  try {
    sim.AdvanceTo(1.0);
    FAIL("the relay integrated without complaint");
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("integrator 'cvode-adams' failed at t = ") != std::string::npos);
    CHECK(m.find("relay = [") != std::string::npos);
    CHECK(m.find("max_steps = 20000") != std::string::npos);
  }
}
