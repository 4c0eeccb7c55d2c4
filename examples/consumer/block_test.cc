// A user's own block, unit-tested with the installed handsim::testing and Catch2 as a user's
// project would: a first-order lag x' = (u - x) / tau against its closed-form step response, its
// declared Jacobian against finite differences, its declared dependencies against perturbation.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
#include <cmath>

#include "framework/leaf_system.h"
#include "testing/declaration_checks.h"
#include "testing/leaf_harness.h"

namespace {

using namespace handsim;

class FirstOrderLag final : public LeafSystem {
 public:
  explicit FirstOrderLag(double tau) {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(1);
    tau_ = DeclareNumericParameter("tau", tau, "s", 1e-6, 1e6, "time constant");
    DeclareVectorOutputPort("y", 1, &FirstOrderLag::CalcY, DependsOn::NoInputs());
    DeclareTimeDerivativesJacobian(&FirstOrderLag::CalcJacobian);
  }

 private:
  double Tau(const Context& c) const { return c.get_numeric_parameter_scalar(tau_); }
  void DoCalcTimeDerivatives(const Context& c, VectorView xdot) const override {
    xdot[0] = (EvalVectorInput(c, InputPortIndex{0})[0] - c.get_continuous_state()[0]) / Tau(c);
  }
  void CalcJacobian(const Context& c, Eigen::Ref<Matrix> j) const { j(0, 0) = -1.0 / Tau(c); }
  void CalcY(const Context& c, VectorView y) const { y[0] = c.get_continuous_state()[0]; }
  ParameterIndex tau_;
};

}  // namespace

TEST_CASE("the lag's step response is 1 - exp(-t / tau)") {
  const double tau = 0.2;
  auto harness = handsim::testing::LeafHarness::Make<FirstOrderLag>(tau);
  harness.SetInput("u", Vector::Ones(1));
  SimulatorConfig config = handsim::testing::LeafHarness::WithSampledCheck();
  config.rtol = 1e-10;
  config.atol = 1e-12;
  const SignalLog log = harness.Run(1.0, 0.01, config);
  CHECK(handsim::testing::MaxDeviation(
            log, "y", [tau](double t) { return 1.0 - std::exp(-t / tau); }) < 1e-8);
}

TEST_CASE("the lag's Jacobian and dependency declarations are true") {
  FirstOrderLag lag(0.2);
  auto context = lag.CreateDefaultContext();
  lag.get_input_port("u").FixValue(context.get(), Vector::Constant(1, 0.7));
  context->SetContinuousState(Vector::Constant(1, 0.1));
  CHECK(handsim::testing::CompareJacobianWithFiniteDifferences(lag, *context).max_error < 1e-6);
  CHECK(handsim::testing::FindBrokenDependencyDeclarations(lag, *context).empty());
}
