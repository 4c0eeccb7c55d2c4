// handsim::testing against closed forms and deliberately broken blocks: the harness reproduces
// an integrator's exact response to a scripted input and fails a run whose sampled output reads
// the time; the Jacobian comparison finds a Jacobian that is wrong by a known amount where it
// is wrong; the dependency check finds each false declaration and passes the block library's.
#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/continuous/integrator.h"
#include "blocks/control/discrete_pid_controller.h"
#include "blocks/control/pid_controller.h"
#include "blocks/discrete/zero_order_hold.h"
#include "blocks/math/gain.h"
#include "blocks/math/saturation.h"
#include "blocks/math/sum.h"
#include "plants/assembly/finger_motor.h"
#include "testing/declaration_checks.h"
#include "testing/leaf_harness.h"

using namespace handsim;
using namespace handsim::testing;
using Catch::Contains;
using handsim::assembly::FingerMotor;

namespace {

// y = u, but declared NoInputs: a false declaration.
class HiddenFeedthrough final : public LeafSystem {
 public:
  HiddenFeedthrough() {
    DeclareVectorInputPort("u", 1);
    DeclareVectorOutputPort("y", 1, &HiddenFeedthrough::Calc, DependsOn::NoInputs());
  }

 private:
  void Calc(const Context& c, VectorView y) const {
    y[0] = EvalVectorInput(c, InputPortIndex{0})[0];
  }
};

// A 10 Hz counter whose output adds the time: declared Sampled(), which it is not.
class TimedCounter final : public LeafSystem {
 public:
  TimedCounter() {
    DeclareDiscreteState(Vector::Zero(1));
    DeclarePeriodicDiscreteUpdateEvent(0.1, 0.0, &TimedCounter::Count);
    DeclareVectorOutputPort("y", 1, &TimedCounter::Calc, DependsOn::NoInputs().Sampled());
  }

 private:
  void Count(const Context& c, DiscreteValues* next) const {
    next->get_mutable_vector()[0] = c.get_discrete_state()[0] + 1;
  }
  void Calc(const Context& c, VectorView y) const {
    y[0] = c.get_discrete_state()[0] + c.get_time();
  }
};

// x' = -a x^2 with the Jacobian declared as -a x: half the true -2 a x.
class WrongJacobian final : public LeafSystem {
 public:
  explicit WrongJacobian(double a) : a_(a) {
    DeclareContinuousState(Vector::Constant(1, 3.0));
    DeclareTimeDerivativesJacobian(&WrongJacobian::Jacobian);
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorView d) const override {
    const double x = c.get_continuous_state()[0];
    d[0] = -a_ * x * x;
  }
  void Jacobian(const Context& c, Eigen::Ref<Matrix> j) const {
    j(0, 0) = -a_ * c.get_continuous_state()[0];
  }
  double a_;
};

SimulatorConfig Tight() {
  SimulatorConfig config = LeafHarness::WithSampledCheck();
  config.rtol = 1e-10;
  config.atol = 1e-12;
  return config;
}

}  // namespace

TEST_CASE("LeafHarness: an integrator driven by cos t outputs sin t") {
  LeafHarness harness = LeafHarness::Make<Integrator>(1);
  harness.SetInputScript("u", [](double t) { return Vector::Constant(1, std::cos(t)); });
  const SignalLog log = harness.Run(2.0, 0.01, Tight());
  CHECK(log.rows() == 201);
  CHECK(MaxDeviation(log, "y", [](double t) { return std::sin(t); }) < 1e-8);
  // A second run starts again from the default context: the same log.
  CHECK(harness.Run(2.0, 0.01, Tight()).values == log.values);
}

TEST_CASE("LeafHarness: a discrete PID on a ramp error matches its hand-computed output") {
  // P only, sampled every 0.1 s: u_k = kp e(t_k) with e(t) = 2 t, held between samples.
  LeafHarness harness = LeafHarness::Make<DiscretePidController>(PidGains{.kp = 3.0, .tf = 0}, 0.1);
  const LeafSystem& pid = harness.leaf();
  REQUIRE(pid.num_input_ports() >= 1);
  for (int j = 0; j < pid.num_input_ports(); ++j)
    harness.SetInputScript(pid.get_input_port(j).name(),
                           [j](double t) { return Vector::Constant(1, j == 0 ? 2.0 * t : 0.0); });
  const SignalLog log = harness.Run(1.0, 0.05, Tight());
  const std::string column = pid.get_output_port(0).name();
  // Between samples the output holds the sample of t_k = 0.1 floor(t / 0.1); at a sample time
  // itself a periodic log shows the value before that time's update, so those rows are skipped.
  int checked = 0;
  for (int r = 0; r < log.rows(); ++r) {
    const double t = log.times[r];
    const double k = t / 0.1;
    if (std::abs(k - std::round(k)) < 1e-6) continue;
    const double held = std::floor(k) * 0.1;
    ++checked;
    INFO("t = " << t);
    CHECK(log.value(r, log.ColumnIndex(column)) == Approx(3.0 * 2.0 * held).margin(1e-12));
  }
  CHECK(checked == 10);
}

TEST_CASE("LeafHarness: a sampled output that reads the time fails the run, naming it") {
  LeafHarness harness = LeafHarness::Make<TimedCounter>();
  CHECK_THROWS_WITH(harness.Run(1.0, 0.01), Contains(".y'") && Contains("Sampled()"));
  // Without the check the run passes (and logs the stale sums): the check is what finds it.
  SimulatorConfig unchecked;
  unchecked.check_sampled_outputs = false;
  CHECK_NOTHROW(LeafHarness::Make<TimedCounter>().Run(1.0, 0.01, unchecked));
}

TEST_CASE("LeafHarness: a missing or wrong input is refused, naming the port") {
  CHECK_THROWS_WITH(LeafHarness::Make<Integrator>(2).Run(1.0, 0.1),
                    Contains("input") && Contains(".u'") && Contains("SetInput"));
  LeafHarness harness = LeafHarness::Make<Integrator>(2);
  CHECK_THROWS_WITH(harness.SetInput("u", Vector(Vector::Zero(3))), Contains("size 2"));
  CHECK_THROWS_WITH(harness.SetInput("v", Vector(Vector::Zero(2))), Contains("v"));
  harness.SetInputScript("u",
                         [](double) { return Vector(Vector::Zero(3)); });  // wrong size at run time
  CHECK_THROWS_WITH(harness.Run(1.0, 0.1), Contains("returned 3 values"));
}

TEST_CASE("CompareJacobianWithFiniteDifferences finds a Jacobian wrong by a known amount") {
  // At x = 3, a = 0.5: the true d/dx(-a x^2) = -2 a x = -3; the declared -a x = -1.5.
  WrongJacobian wrong(0.5);
  auto context = wrong.CreateDefaultContext();
  const JacobianComparison c = CompareJacobianWithFiniteDifferences(wrong, *context);
  CHECK(c.finite_difference(0, 0) == Approx(-3.0).epsilon(1e-9));
  CHECK(c.max_error == Approx(1.5).epsilon(1e-8));
  CHECK(c.row == 0);
  CHECK(c.col == 0);
}

TEST_CASE("FingerMotor's analytic Jacobian agrees with finite differences") {
  FingerMotor motor;
  auto context = motor.CreateDefaultContext();
  motor.get_input_port("voltage").FixValue(context.get(), Vector::Constant(1, 4.0));
  motor.get_input_port("external_torque").FixValue(context.get(), Vector::Constant(1, -0.2));
  context->SetContinuousState(Eigen::Vector3d(0.3, 0.5, -2.0));
  const JacobianComparison c = CompareJacobianWithFiniteDifferences(motor, *context);
  // The dynamics are linear: central differences are exact up to rounding.
  CHECK(c.max_error <= 1e-7 * std::max(1.0, c.declared.cwiseAbs().maxCoeff()));
}

TEST_CASE("FindBrokenDependencyDeclarations finds each false declaration") {
  HiddenFeedthrough hidden;
  auto hidden_context = hidden.CreateDefaultContext();
  hidden.get_input_port(0).FixValue(hidden_context.get(), Vector::Constant(1, 1.0));
  const auto broken = FindBrokenDependencyDeclarations(hidden, *hidden_context);
  REQUIRE(broken.size() == 1);
  CHECK_THAT(broken[0], Contains("'y'") && Contains("input 'u'") && Contains("1 -> 1.1"));

  TimedCounter counter;
  auto counter_context = counter.CreateDefaultContext();
  const auto timed = FindBrokenDependencyDeclarations(counter, *counter_context);
  REQUIRE(timed.size() == 1);
  CHECK_THAT(timed[0], Contains("Sampled()") && Contains("time moved"));
}

TEST_CASE("the block library's dependency declarations hold") {
  std::vector<std::unique_ptr<LeafSystem>> blocks;
  blocks.push_back(std::make_unique<Gain>(2.0));
  blocks.push_back(std::make_unique<Sum>("+-", 2));
  blocks.push_back(std::make_unique<Saturation>(-1.0, 1.0));
  blocks.push_back(std::make_unique<Integrator>(2));
  blocks.push_back(std::make_unique<ZeroOrderHold>(0.1, 2));
  blocks.push_back(std::make_unique<PidController>(PidGains{.kp = 2, .ki = 1, .kd = 0.5}));
  blocks.push_back(
      std::make_unique<DiscretePidController>(PidGains{.kp = 2, .ki = 1, .kd = 0.5}, 0.01));
  blocks.push_back(std::make_unique<FingerMotor>());
  for (const auto& block : blocks) {
    INFO(block->GetSystemType());
    auto context = block->CreateDefaultContext();
    for (int j = 0; j < block->num_input_ports(); ++j)
      block->get_input_port(j).FixValue(
          context.get(), Vector::Constant(block->get_input_port(j).size(), 0.3 + 0.2 * j));
    if (block->num_continuous_states() > 0)
      context->SetContinuousState(Vector::LinSpaced(block->num_continuous_states(), 0.2, 0.9));
    CHECK(FindBrokenDependencyDeclarations(*block, *context).empty());
  }
}
