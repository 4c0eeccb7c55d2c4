// Events against analytic answers: witness-located impacts of a bouncing ball, periodic updates
// at exactly k*T, a 1 kHz discrete controller on a continuous plant against the exact
// discretisation, and integrator restarts only when an event changed something.
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "blocks/continuous/integrator.h"
#include "blocks/discrete/zero_order_hold.h"
#include "blocks/math/gain.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "test_systems.h"

using namespace handsim;

TEST_CASE("bouncing ball: ten impact times match the analytic ones within 1e-6 s") {
  const double h0 = 1.0, e = 0.8, g = 9.81;
  testing::BouncingBall ball(h0, e, g);
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  for (const std::string name : {"cvode-bdf", "arkode-erk"}) {
    INFO(name);
    config.integrator = name;
    Simulator sim(ball, nullptr, config);
    // Flight k lasts 2 e^k v1 / g after the first fall of sqrt(2 h0 / g).
    const double t1 = std::sqrt(2 * h0 / g);
    const double v1 = g * t1;
    std::vector<double> expected{t1};
    for (int k = 1; k < 10; ++k) expected.push_back(expected.back() + 2 * std::pow(e, k) * v1 / g);
    sim.AdvanceTo(expected.back() + 0.01);
    const auto& impacts = ball.impacts(sim.get_context());
    REQUIRE(impacts.size() >= 10);
    for (int k = 0; k < 10; ++k) CHECK(std::abs(impacts[k] - expected[k]) < 1e-6);
    CHECK(sim.statistics().witness_triggers >= 10);
  }
}

namespace {
// Counts its periodic updates and records the largest |t - k T| it saw.
class Ticker final : public LeafSystem {
 public:
  explicit Ticker(double period) : period_(period) {
    DeclareDiscreteState(Eigen::Vector2d(0, 0));  // (count, max deviation)
    DeclarePeriodicDiscreteUpdateEvent(period, 0.0, &Ticker::Tick);
  }
  double period_;

 private:
  void Tick(const Context& c, DiscreteValues* next) const {
    const auto x = c.get_discrete_state();
    const double expected = x[0] * period_;
    VectorView n = next->get_mutable_vector();
    n[0] = x[0] + 1;
    n[1] = std::max(x[1], std::abs(c.get_time() - expected));
  }
};
}  // namespace

TEST_CASE(
    "periodic updates happen at exactly k*T over 1e5 periods, with and without an integrator") {
  const double T = 1e-3;
  for (bool with_plant : {false, true}) {
    INFO("with continuous plant: " << with_plant);
    DiagramBuilder b;
    auto* ticker = b.AddNamedSystem<Ticker>("ticker", T);
    if (with_plant) {
      auto* c = b.AddNamedSystem<Constant>("one", 1.0);
      auto* integ = b.AddNamedSystem<Integrator>("integ", 1);
      b.Connect(*c, *integ);
    }
    auto d = b.Build();
    Simulator sim(*d);
    sim.AdvanceTo(1e5 * T);
    const auto x = sim.get_context().GetSubsystemContext(*ticker).get_discrete_state();
    // Updates at 0, T, ..., (1e5 - 1) T; the one at 1e5 T runs at the start of the next advance.
    CHECK(x[0] == 1e5);
    CHECK(x[1] == 0.0);  // bitwise k*T: nothing accumulated
    CHECK(sim.has_integrator() == with_plant);
    if (with_plant) {
      const auto& ic = sim.get_context().GetSubsystemContext(d->GetSubsystemByName("integ"));
      CHECK(ic.get_continuous_state()[0] == Approx(100.0).epsilon(1e-9));
      // A constant input: the Ticker's updates change nothing the derivatives read.
      CHECK(sim.statistics().integrator_restarts == 0);
    }
  }
}

namespace {
// Plant x' = A x + B u, u read from an input; output x.
class LinearPlant final : public LeafSystem {
 public:
  LinearPlant(Matrix A, Matrix B) : A_(std::move(A)), B_(std::move(B)) {
    DeclareVectorInputPort("u", static_cast<int>(B_.cols()));
    DeclareContinuousState(Eigen::Vector2d(1.0, 0.0));
    DeclareVectorOutputPort("x", 2, &LinearPlant::CalcX, DependsOn::NoInputs());
  }
  void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
    d.noalias() = A_ * c.get_continuous_state() + B_ * EvalVectorInput(c, InputPortIndex{0});
  }

 private:
  void CalcX(const Context& c, VectorView y) const { y = c.get_continuous_state(); }
  Matrix A_, B_;
};
}  // namespace

TEST_CASE("a 1 kHz discrete controller on a continuous plant matches the exact discretisation") {
  // Mass-spring-damper (m = 1 kg, k = 40 N/m, c = 0.5 N s/m) under u_k = -K x_k held for T.
  const double T = 1e-3;
  Matrix A(2, 2), B(2, 1), K(1, 2);
  A << 0, 1, -40, -0.5;
  B << 0, 1;
  K << 25, 3;
  DiagramBuilder b;
  auto* plant = b.AddNamedSystem<LinearPlant>("plant", A, B);
  auto* zoh = b.AddNamedSystem<ZeroOrderHold>("zoh", T, 2);
  auto* gain = b.AddNamedSystem<Gain>("controller", Matrix(-K));
  b.Connect(*plant, *zoh);
  b.Connect(*zoh, *gain);
  b.Connect(*gain, *plant);
  auto d = b.Build();
  SimulatorConfig config;
  config.rtol = 1e-12;
  config.atol = 1e-14;
  Simulator sim(*d, nullptr, config);
  // Exact discretisation from the block matrix exponential exp([A B; 0 0] T).
  Matrix M = Matrix::Zero(3, 3);
  M.topLeftCorner(2, 2) = A;
  M.topRightCorner(2, 1) = B;
  const Matrix E = (M * T).exp();
  const Matrix Phi = E.topLeftCorner(2, 2), Gamma = E.topRightCorner(2, 1);
  Eigen::Vector2d x(1.0, 0.0);
  double worst = 0;
  for (int k = 1; k <= 500; ++k) {
    x = (Phi - Gamma * K) * x;  // the controller latched x_{k-1} at t = (k-1) T
    sim.AdvanceTo(k * T);
    const auto xs = sim.get_context().GetSubsystemContext(*plant).get_continuous_state();
    worst = std::max(worst, (xs - x).norm());
  }
  CHECK(worst < 1e-8);
  // The held value changes every period, so the integrator restarts about once per period.
  CHECK(sim.statistics().integrator_restarts >= 499);
  CHECK(sim.statistics().integrator_restarts <= 501);
}

TEST_CASE("a diagram with no continuous state simulates without an integrator") {
  DiagramBuilder b;
  auto* c = b.AddNamedSystem<Constant>("c", 2.0);
  auto* zoh = b.AddNamedSystem<ZeroOrderHold>("zoh", 0.1);
  b.Connect(*c, *zoh);
  auto d = b.Build();
  Simulator sim(*d);
  sim.AdvanceTo(1.0);
  CHECK_FALSE(sim.has_integrator());
  CHECK(zoh->get_output_port(0).Eval(sim.get_context())[0] == 2.0);
  CHECK(sim.statistics().steps == 0);
  CHECK(sim.statistics().discrete_updates == 10);
}

namespace {
// A witness of time alone, with no continuous state of its own.
class Alarm final : public LeafSystem {
 public:
  Alarm() {
    DeclareDiscreteState(1);
    DeclareWitnessFunction("alarm", WitnessDirection::kRising, &Alarm::Guard, &Alarm::Ring);
  }

 private:
  double Guard(const Context& c) const { return c.get_time() - 0.5; }
  void Ring(const Context& /*c*/, State* state) const {
    state->get_mutable_discrete_state()[0] = 1;
  }
};
}  // namespace

TEST_CASE("a witness in a diagram with no continuous state is refused, naming it") {
  // Only the integrator's root finder locates witnesses: without continuous state the alarm
  // would never ring, so the simulator says so instead of running.
  DiagramBuilder b;
  b.AddNamedSystem<Alarm>("alarm_clock");
  auto d = b.Build();
  auto run = [&] {
    Simulator sim(*d);
    sim.AdvanceTo(1.0);
  };
  CHECK_THROWS_WITH(run(), Catch::Contains("'alarm_clock'") && Catch::Contains("'alarm'") &&
                               Catch::Contains("no continuous state"));
  // With a clock the integrator finds the crossing.
  DiagramBuilder with_clock;
  auto* alarm = with_clock.AddNamedSystem<Alarm>("alarm_clock");
  auto* one = with_clock.AddNamedSystem<Constant>("one", 1.0);
  auto* clock = with_clock.AddNamedSystem<Integrator>("clock", 1);
  with_clock.Connect(*one, *clock);
  auto d2 = with_clock.Build();
  Simulator sim(*d2);
  sim.AdvanceTo(0.4);
  CHECK(sim.get_context().GetSubsystemContext(*alarm).get_discrete_state()[0] == 0);
  sim.AdvanceTo(0.6);
  CHECK(sim.get_context().GetSubsystemContext(*alarm).get_discrete_state()[0] == 1);
}

TEST_CASE("a diagram with no state at all simulates") {
  DiagramBuilder b;
  auto* c = b.AddNamedSystem<Constant>("c", 2.0);
  auto* g = b.AddNamedSystem<Gain>("g", 3.0);
  b.Connect(*c, *g);
  auto d = b.Build();
  Simulator sim(*d);
  sim.AdvanceTo(5.0);
  CHECK(sim.get_context().get_time() == 5.0);
  CHECK(g->get_output_port(0).Eval(sim.get_context())[0] == 6.0);
}

TEST_CASE("changing the state between AdvanceTo calls restarts the integrator from it") {
  testing::HarmonicOscillator osc(1.0);
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(osc, nullptr, config);
  sim.AdvanceTo(1.0);
  sim.get_mutable_context().SetContinuousState(Eigen::Vector2d(0.0, 1.0));  // x = sin(t - 1)
  sim.AdvanceTo(2.0);
  CHECK(sim.get_context().get_continuous_state()[0] == Approx(std::sin(1.0)).epsilon(1e-8));
  CHECK(sim.statistics().integrator_restarts == 1);
}

TEST_CASE("a monitor ends AdvanceTo at the event that makes it true and keeps the state there") {
  const double h0 = 1.0, e = 0.8, g = 9.81;
  testing::BouncingBall ball(h0, e, g);
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(ball, nullptr, config);
  // Stop at the third impact: t3 = t1 + 2 e v1/g + 2 e^2 v1/g.
  sim.set_monitor([&](const Context& c) { return ball.impacts(c).size() >= 3; });
  sim.AdvanceTo(100.0);
  const double t1 = std::sqrt(2 * h0 / g), v1 = g * t1;
  const double t3 = t1 + 2 * e * v1 / g + 2 * e * e * v1 / g;
  CHECK(sim.reached_termination());
  CHECK(sim.get_context().get_time() == Approx(t3).margin(1e-6));
  CHECK(ball.impacts(sim.get_context()).size() == 3);
  // While it still says stop, a later call returns at once.
  sim.AdvanceTo(200.0);
  CHECK(sim.get_context().get_time() == Approx(t3).margin(1e-6));
  // Without it the run goes on to the requested time.
  sim.set_monitor({});
  sim.AdvanceTo(3.0);
  CHECK_FALSE(sim.reached_termination());
  CHECK(sim.get_context().get_time() == 3.0);
}

TEST_CASE("a monitor stops a discrete system right after the update that satisfies it") {
  // A 0.1 s zero-order hold of t (an integrated constant): its held value first reaches 0.25
  // at the sample t = 0.3 (values 0, 0.1, 0.2, 0.3), between integrator steps of 0.01 s.
  DiagramBuilder b;
  auto* ramp = b.AddSystem<Integrator>(1);
  auto* one = b.AddSystem<Constant>(1.0);
  auto* hold = b.AddSystem<ZeroOrderHold>(0.1, 1);
  b.Connect(*one, *ramp);
  b.Connect(*ramp, *hold);
  b.ExportOutput(hold->get_output_port(0), "held");
  auto diagram = b.Build();
  SimulatorConfig config;
  config.integrator = "rk4";
  config.fixed_step = 0.01;
  Simulator sim(*diagram, nullptr, config);
  sim.set_monitor([&](const Context& c) { return diagram->get_output_port(0).Eval(c)[0] >= 0.25; });
  sim.AdvanceTo(1.0);
  CHECK(sim.reached_termination());
  CHECK(sim.get_context().get_time() == Approx(0.3).margin(1e-12));
  CHECK(diagram->get_output_port(0).Eval(sim.get_context())[0] == Approx(0.3).margin(1e-12));
}

namespace {

// Doubles its input and counts its calculations (a test-only counter, shared by all contexts).
class CountingDoubler final : public LeafSystem {
 public:
  explicit CountingDoubler(bool sampled) {
    DeclareVectorInputPort("u", 1);
    DeclareVectorOutputPort("y", 1, &CountingDoubler::Calc,
                            sampled ? DependsOn::AllInputs().Sampled() : DependsOn::AllInputs());
  }
  static inline std::atomic<long> calls{0};

 private:
  void Calc(const Context& c, VectorView y) const {
    ++calls;
    y[0] = 2 * EvalVectorInput(c, InputPortIndex{0})[0];
  }
};

}  // namespace

TEST_CASE("a sampled output is computed once per event, not at every derivative evaluation") {
  // t -> ZOH (0.1 s) -> doubler -> integrator: x(1) = sum over the ten holds of 0.1 * 2 * 0.1 k
  // = 0.02 * (0 + 1 + ... + 9) = 0.9, exact for any step that lands on the samples.
  for (const bool sampled : {true, false}) {
    INFO("sampled " << sampled);
    DiagramBuilder b;
    auto* clock = b.AddSystem<Integrator>(1);
    auto* one = b.AddSystem<Constant>(1.0);
    auto* hold = b.AddSystem<ZeroOrderHold>(0.1, 1);
    auto* doubler = b.AddSystem<CountingDoubler>(sampled);
    auto* area = b.AddSystem<Integrator>(1);
    b.Connect(*one, *clock);
    b.Connect(*clock, *hold);
    b.Connect(*hold, *doubler);
    b.Connect(*doubler, *area);
    b.ExportOutput(area->get_output_port(0), "area");
    auto diagram = b.Build();
    SimulatorConfig config;
    config.integrator = "rk4";
    config.fixed_step = 1e-3;
    config.check_sampled_outputs = false;  // the check recomputes what this test counts
    Simulator sim(*diagram, nullptr, config);
    CountingDoubler::calls = 0;
    sim.AdvanceTo(1.0);
    CHECK(diagram->get_output_port(0).Eval(sim.get_context())[0] == Approx(0.9).margin(1e-12));
    const long rhs = sim.statistics().rhs_evaluations;
    REQUIRE(rhs >= 4000);  // four stages per 1 ms step
    if (sampled)
      CHECK(CountingDoubler::calls <= 12);  // once per hold sample (and at the start)
    else
      CHECK(CountingDoubler::calls >= rhs);
  }
}

TEST_CASE("an output that cannot see the discrete state is computed once per state") {
  // t -> doubler (stateless) -> ZOH (0.1 s) and -> integrator. rk4 with 10 ms steps takes 100
  // steps of 4 stages to t = 1. Each of the ten samples reads the doubler at (t_k, x_k); the
  // discrete update that follows does not change what the doubler sees, so the next step's first
  // stage, at the same time and state, reuses the sampled value: 400 calculations in all, not
  // 410. x(1) = integral of 2 t = 1 and the last sample holds 2 * 0.9.
  DiagramBuilder b;
  auto* one = b.AddSystem<Constant>(1.0);
  auto* clock = b.AddSystem<Integrator>(1);
  auto* doubler = b.AddSystem<CountingDoubler>(false);
  auto* hold = b.AddSystem<ZeroOrderHold>(0.1, 1);
  auto* area = b.AddSystem<Integrator>(1);
  b.Connect(*one, *clock);
  b.Connect(*clock, *doubler);
  b.Connect(*doubler, *hold);
  b.Connect(*doubler, *area);
  b.ExportOutput(area->get_output_port(0), "area");
  b.ExportOutput(hold->get_output_port(0), "held");
  auto diagram = b.Build();
  SimulatorConfig config;
  config.integrator = "rk4";
  config.fixed_step = 0.01;
  Simulator sim(*diagram, nullptr, config);
  CountingDoubler::calls = 0;
  sim.AdvanceTo(1.0);
  CHECK(diagram->get_output_port(0).Eval(sim.get_context())[0] == Approx(1.0).margin(1e-12));
  CHECK(diagram->get_output_port(1).Eval(sim.get_context())[0] == Approx(1.8).margin(1e-12));
  CHECK(sim.statistics().rhs_evaluations == 400);
  CHECK(CountingDoubler::calls == 400);
}

TEST_CASE("every integrator sees a stateless block fresh at every state it evaluates") {
  // x' = -2 x through the doubler: x(1) = exp(-2), and the doubler is computed at least once
  // per RHS evaluation. CVODE evaluates the RHS in the Context's own vector, changed in place
  // between calls: a cache kept across those calls would be reused stale.
  for (const std::string name : {"cvode-bdf", "cvode-adams", "arkode-erk", "rk4"}) {
    INFO(name);
    DiagramBuilder b;
    auto* x = b.AddSystem<Integrator>(Vector::Constant(1, 1.0));
    auto* doubler = b.AddSystem<CountingDoubler>(false);
    auto* negate = b.AddSystem<Gain>(-1.0);
    b.Connect(*x, *doubler);
    b.Connect(*doubler, *negate);
    b.Connect(*negate, *x);
    b.ExportOutput(x->get_output_port(0), "x");
    auto diagram = b.Build();
    SimulatorConfig config;
    config.integrator = name;
    config.rtol = 1e-8;
    config.atol = 1e-10;
    config.fixed_step = 1e-3;
    Simulator sim(*diagram, nullptr, config);
    CountingDoubler::calls = 0;
    sim.AdvanceTo(1.0);
    CHECK(diagram->get_output_port(0).Eval(sim.get_context())[0] ==
          Approx(std::exp(-2.0)).epsilon(1e-5));
    CHECK(CountingDoubler::calls >= sim.statistics().rhs_evaluations);
  }
}

namespace {
// y = t, counting its calculations: a leaf without state or inputs.
class CountingClock final : public LeafSystem {
 public:
  CountingClock() { DeclareVectorOutputPort("t", 1, &CountingClock::Calc, DependsOn::NoInputs()); }
  static inline std::atomic<long> calls{0};

 private:
  void Calc(const Context& c, VectorView y) const {
    ++calls;
    y[0] = c.get_time();
  }
};
}  // namespace

TEST_CASE("an output that sees no state is computed once per time") {
  // clock -> integrator: x(1) = 1/2 (exact for rk4). The four stages of a step are at t,
  // t + h/2 (twice, at two states) and t + h, which the next step starts from: two new times
  // per step, so 100 steps need about 200 calculations of the clock, not 400.
  DiagramBuilder b;
  auto* clock = b.AddSystem<CountingClock>();
  auto* area = b.AddSystem<Integrator>(1);
  b.Connect(*clock, *area);
  b.ExportOutput(area->get_output_port(0), "area");
  auto diagram = b.Build();
  SimulatorConfig config;
  config.integrator = "rk4";
  config.fixed_step = 0.01;
  Simulator sim(*diagram, nullptr, config);
  CountingClock::calls = 0;
  sim.AdvanceTo(1.0);
  CHECK(diagram->get_output_port(0).Eval(sim.get_context())[0] == Approx(0.5).margin(1e-12));
  CHECK(sim.statistics().rhs_evaluations == 400);
  CHECK(CountingClock::calls >= 200);
  CHECK(CountingClock::calls <= 202);
}

TEST_CASE("a parameter change reaches a sampled output at once") {
  // Constant -> Gain (both sampled) -> Integrator: the slope changes with the gain.
  DiagramBuilder b;
  auto* one = b.AddSystem<Constant>(1.0);
  auto* gain = b.AddSystem<Gain>(3.0);
  auto* x = b.AddSystem<Integrator>(1);
  b.Connect(*one, *gain);
  b.Connect(*gain, *x);
  b.ExportOutput(x->get_output_port(0), "x");
  auto diagram = b.Build();
  Simulator sim(*diagram);
  sim.AdvanceTo(1.0);
  CHECK(diagram->get_output_port(0).Eval(sim.get_context())[0] == Approx(3.0).epsilon(1e-9));
  Context& gain_context = sim.get_mutable_context().GetMutableSubsystemContext(*gain);
  gain_context.SetNumericParameter(ParameterIndex{0}, -1.0);
  sim.AdvanceTo(2.0);
  CHECK(diagram->get_output_port(0).Eval(sim.get_context())[0] == Approx(2.0).epsilon(1e-9));
}
