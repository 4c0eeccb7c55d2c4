// Context: parameters with units and ranges, fixed inputs, subsystem views, deep copies.
#include <catch2/catch.hpp>
#include <cmath>
#include <type_traits>

#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "test_systems.h"

using namespace handsim;
using Catch::Contains;

namespace {
class Motor final : public LeafSystem {
 public:
  Motor() {
    kt_ = DeclareNumericParameter("Kt", 0.05, "N*m/A", 0.0, 10.0, "torque constant");
    DeclareNumericParameter(
        {"inertia", Matrix::Identity(2, 2) * 1e-5, "kg*m^2", 0.0, 1.0, "rotor inertia matrix"});
    DeclareVectorInputPort("current", 1);
    DeclareVectorOutputPort("torque", 1, &Motor::Calc);
  }

 private:
  void Calc(const Context& c, VectorView y) const {
    y[0] = c.get_numeric_parameter_scalar(kt_) * EvalVectorInput(c, InputPortIndex{0})[0];
  }
  ParameterIndex kt_;
};
}  // namespace

TEST_CASE("a parameter out of range is refused with its name, unit and range") {
  Motor m;
  m.set_name("motor");
  auto ctx = m.CreateDefaultContext();
  CHECK_THROWS_WITH(ctx->SetNumericParameter(ParameterIndex{0}, -1.0),
                    Contains("motor.Kt") && Contains("N*m/A") && Contains("[0, 10]"));
  CHECK_THROWS_WITH(ctx->SetNumericParameter(ParameterIndex{0}, std::nan("")),
                    Contains("motor.Kt"));
  CHECK_THROWS_WITH(ctx->SetNumericParameter(ParameterIndex{1}, Matrix::Identity(3, 3)),
                    Contains("inertia") && Contains("2x2") && Contains("3x3"));
  CHECK(ctx->get_numeric_parameter_scalar(ParameterIndex{0}) ==
        0.05);  // unchanged by the refused values
  ctx->SetNumericParameter(ParameterIndex{0}, 0.1);
  ctx->FixInputPort(0, Vector::Constant(1, 2.0));
  CHECK(m.get_output_port(0).Eval(*ctx)[0] == Approx(0.2));
  CHECK(ctx->get_numeric_parameter_matrix(ParameterIndex{1})(1, 1) == 1e-5);
  CHECK(m.GetParameterIndex("inertia") == ParameterIndex{1});
  CHECK_THROWS_WITH(m.GetParameterIndex("Ke"), Contains("Kt, inertia"));
}

TEST_CASE("a root input without a value is an error that says how to give it one") {
  Gain g(2.0);
  g.set_name("g");
  auto ctx = g.CreateDefaultContext();
  CHECK_THROWS_WITH(g.get_output_port(0).Eval(*ctx), Contains("g.u") && Contains("FixInputPort"));
  CHECK_THROWS_WITH(ctx->FixInputPort(0, Vector::Ones(2)), Contains("vector[1]"));
  ctx->FixInputPort(0, Vector::Constant(1, 4.0));
  CHECK(g.get_output_port(0).Eval(*ctx)[0] == 8.0);
  // The port's FixValue takes an Eigen expression as a vector value, not as an abstract one.
  g.get_input_port().FixValue(ctx.get(), Vector::Constant(1, 1.5));
  CHECK(g.get_output_port(0).Eval(*ctx)[0] == 3.0);
}

TEST_CASE("a cloned context is independent and resumes to the same result") {
  testing::HarmonicOscillator osc(3.0);
  Simulator a(osc);
  a.AdvanceTo(0.5);
  auto copy = a.get_context().Clone();
  Simulator b(osc, std::move(copy));
  a.AdvanceTo(1.0);
  b.AdvanceTo(1.0);
  const auto xa = a.get_context().get_continuous_state();
  const auto xb = b.get_context().get_continuous_state();
  CHECK(xa[0] == Approx(std::cos(3.0)).epsilon(1e-4));
  CHECK(xb[0] == Approx(std::cos(3.0)).epsilon(1e-4));
  b.get_mutable_context().SetContinuousState(Eigen::Vector2d(7, 7));
  CHECK(a.get_context().get_continuous_state()[0] != 7);
}

TEST_CASE("subsystem contexts are views of one storage") {
  DiagramBuilder b;
  auto* c = b.AddNamedSystem<Constant>("c", 1.0);
  auto* i1 = b.AddNamedSystem<Integrator>("i1", Vector::Constant(1, 3.0));
  auto* i2 = b.AddNamedSystem<Integrator>("i2", Vector::Constant(2, 4.0));
  b.Connect(*c, *i1);
  auto* c2 = b.AddNamedSystem<Constant>("c2", Vector::Ones(2));
  b.Connect(*c2, *i2);
  CHECK(i1->get_output_port(0).size() == 1);
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  CHECK(ctx->num_continuous_states() == 3);
  CHECK(ctx->get_continuous_state() == Eigen::Vector3d(3, 4, 4));
  ctx->GetMutableSubsystemContext(*i2).SetContinuousState(Eigen::Vector2d(5, 6));
  CHECK(ctx->get_continuous_state() == Eigen::Vector3d(3, 5, 6));
  Gain stranger(1.0);
  stranger.set_name("stranger");
  CHECK_THROWS_WITH(ctx->GetSubsystemContext(stranger),
                    Contains("stranger") && Contains("not part of"));
}

namespace {
class Filter final : public LeafSystem {
 public:
  Filter() { DeclarePositiveParameter("tau", 0.1, "s", "time constant"); }
};
}  // namespace

TEST_CASE("a positive parameter refuses zero and says its range is open") {
  Filter f;
  f.set_name("filter");
  auto ctx = f.CreateDefaultContext();
  CHECK_THROWS_WITH(ctx->SetNumericParameter(ParameterIndex{0}, 0.0),
                    Contains("filter.tau") && Contains("(0, inf)"));
  ctx->SetNumericParameter(ParameterIndex{0}, 1e-300);
  CHECK(ctx->get_numeric_parameter_scalar(ParameterIndex{0}) == 1e-300);
}

// Mixing index kinds must not compile: each of these would be a silent bug with bare ints.
static_assert(!std::is_convertible_v<int, ParameterIndex>);
static_assert(!std::is_convertible_v<ParameterIndex, int>);
static_assert(!std::is_constructible_v<ParameterIndex, InputPortIndex>);
static_assert(!std::is_constructible_v<InputPortIndex, OutputPortIndex>);
static_assert(!std::is_constructible_v<DiscreteStateIndex, AbstractStateIndex>);
static_assert(!std::is_constructible_v<RecordIndex, AbstractStateIndex>);
static_assert(!std::is_convertible_v<OutputPortIndex, InputPortIndex>);
static_assert(std::is_trivially_copyable_v<InputPortIndex>);  // passed in a register, as an int
static_assert(!std::is_invocable_v<decltype(&Context::get_numeric_parameter), const Context&,
                                   InputPortIndex>);
static_assert(
    !std::is_invocable_v<decltype(&Context::EvalVectorInput), const Context&, ParameterIndex>);
static_assert(
    std::is_invocable_v<decltype(&Context::EvalVectorInput), const Context&, InputPortIndex>);

TEST_CASE("typed indices: a declared index is valid, a default one is not, and ports give theirs") {
  Motor m;
  CHECK_FALSE(ParameterIndex().is_valid());
  CHECK(m.GetParameterIndex("Kt").is_valid());
  CHECK(m.GetParameterIndex("Kt").value() == 0);
  CHECK(m.GetParameterIndex("Kt") < m.GetParameterIndex("inertia"));
  CHECK(m.get_input_port("current").index() == InputPortIndex{0});
  CHECK(&m.get_output_port(m.get_output_port("torque").index()) == &m.get_output_port(0));
}
