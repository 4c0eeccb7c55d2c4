// Math blocks against hand computation: Gain (scalar and matrix), Sum, Product, Saturation, Mux and
// Demux on fixed inputs, and a Sum in a feedback loop against the closed-form first-order response.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "blocks/continuous/integrator.h"
#include "blocks/math/demux.h"
#include "blocks/math/gain.h"
#include "blocks/math/mux.h"
#include "blocks/math/product.h"
#include "blocks/math/saturation.h"
#include "blocks/math/sum.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
using Catch::Contains;

namespace {

Vector Vec(std::initializer_list<double> values) {
  Vector v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// Output `port` of a leaf whose inputs are fixed to `inputs`, in order.
Vector Evaluate(const System& block, const std::vector<Vector>& inputs, int port = 0) {
  auto ctx = block.CreateDefaultContext();
  for (std::size_t i = 0; i < inputs.size(); ++i) ctx->FixInputPort(static_cast<int>(i), inputs[i]);
  return block.get_output_port(port).Eval(*ctx);
}

}  // namespace

TEST_CASE("a scalar gain scales every element") {
  Gain gain(-1.5, 3);
  CHECK(gain.get_input_port("u").size() == 3);
  CHECK(gain.get_output_port("y").size() == 3);
  CHECK(Evaluate(gain, {Vec({1, 2, -4})}) == Vec({-1.5, -3, 6}));
  auto ctx = gain.CreateDefaultContext();
  ctx->FixInputPort(0, Vec({1, 2, -4}));
  ctx->SetNumericParameter(gain.GetParameterIndex("K"), 2.0);
  CHECK(gain.get_output_port(0).Eval(*ctx) == Vec({2, 4, -8}));
}

TEST_CASE("a matrix gain multiplies its input by the matrix") {
  Matrix k(2, 3);
  k << 1, 2, 3, 4, 5, 6;
  Gain gain(k);
  CHECK(gain.get_input_port(0).size() == 3);
  CHECK(gain.get_output_port(0).size() == 2);
  // [1 2 3; 4 5 6] [1 -1 2]' = [1 - 2 + 6, 4 - 5 + 12]'
  CHECK(Evaluate(gain, {Vec({1, -1, 2})}) == Vec({5, 11}));
  auto ctx = gain.CreateDefaultContext();
  ctx->FixInputPort(0, Vec({1, -1, 2}));
  Matrix k2(2, 3);
  k2 << 0, 0, 1, -1, 0, 0;
  ctx->SetNumericParameter(gain.GetParameterIndex("K"), k2);
  CHECK(gain.get_output_port(0).Eval(*ctx) == Vec({2, -1}));
}

TEST_CASE("a sum adds and subtracts its inputs by their signs") {
  Sum sum("+-+", 2);
  REQUIRE(sum.num_input_ports() == 3);
  CHECK(sum.get_input_port(2).name() == "u2");
  CHECK(sum.get_output_port(0).name() == "y");
  CHECK(sum.sign(1) == -1);
  // [1 2] - [10 20] + [100 200]
  CHECK(Evaluate(sum, {Vec({1, 2}), Vec({10, 20}), Vec({100, 200})}) == Vec({91, 182}));
  Sum negated_total(std::vector<int>{-1, -1});
  CHECK(Evaluate(negated_total, {Vec({3}), Vec({4.5})}) == Vec({-7.5}));
  Sum single("-", 3);
  CHECK(Evaluate(single, {Vec({1, -2, 0})}) == Vec({-1, 2, 0}));
}

TEST_CASE("a sum refuses signs other than + and -, and no inputs") {
  CHECK_THROWS_AS(Sum("+x"), DiagramError);
  CHECK_THROWS_WITH(Sum("+x"), Contains("Sum") && Contains("'+' and '-'"));
  CHECK_THROWS_WITH(Sum(std::vector<int>{1, 2}), Contains("+1 or -1"));
  CHECK_THROWS_WITH(Sum(""), Contains("at least one"));
  CHECK_THROWS_WITH(Sum("++", 0), Contains("size"));
}

TEST_CASE("a product multiplies and divides its inputs elementwise") {
  Product product("*/*", 2);
  REQUIRE(product.num_input_ports() == 3);
  CHECK(product.divides(1));
  // [2 3] / [4 -6] * [5 1]
  CHECK(Evaluate(product, {Vec({2, 3}), Vec({4, -6}), Vec({5, 1})}) == Vec({2.5, -0.5}));
  Product reciprocal("/", 2);
  CHECK(Evaluate(reciprocal, {Vec({4, -0.5})}) == Vec({0.25, -2}));
  Product three(3);
  CHECK(Evaluate(three, {Vec({2}), Vec({-3}), Vec({0.5})}) == Vec({-3}));
  // A division by zero makes an infinite output, which the framework refuses by name.
  Product ratio("*/");
  ratio.set_name("ratio");
  CHECK_THROWS_AS(Evaluate(ratio, {Vec({1}), Vec({0})}), SimulationError);
  CHECK_THROWS_WITH(Evaluate(ratio, {Vec({1}), Vec({0})}), Contains("ratio.y") && Contains("inf"));
  CHECK_THROWS_WITH(Product("*+"), Contains("Product") && Contains("'*' and '/'"));
  CHECK_THROWS_WITH(Product(0), Contains("at least one"));
}

TEST_CASE("a saturation clips below, passes inside and clips above its limits") {
  Saturation sat(-1.0, 2.0, 5, "N");
  CHECK(Evaluate(sat, {Vec({-3, -1, 0.5, 2, 7})}) == Vec({-1, -1, 0.5, 2, 2}));
  CHECK(sat.get_parameter_spec(sat.GetParameterIndex("lower")).unit == "N");
  CHECK(sat.get_parameter_spec(sat.GetParameterIndex("upper")).unit == "N");
  // Per-element limits, one of them one-sided.
  Saturation per_element(Vec({0, -kInfinity}), Vec({1, 10}));
  CHECK(Evaluate(per_element, {Vec({-0.5, -1e9})}) == Vec({0, -1e9}));
  CHECK(Evaluate(per_element, {Vec({0.25, 11})}) == Vec({0.25, 10}));
  CHECK(Evaluate(per_element, {Vec({3, 5})}) == Vec({1, 5}));
  // Limits changed per run.
  auto ctx = sat.CreateDefaultContext();
  ctx->FixInputPort(0, Vec({-3, -1, 0.5, 2, 7}));
  ctx->SetNumericParameter(sat.GetParameterIndex("upper"), 0.0);
  CHECK(sat.get_output_port(0).Eval(*ctx) == Vec({-1, -1, 0, 0, 0}));
}

TEST_CASE("a saturation requires lower <= upper, when built and per run") {
  CHECK_THROWS_AS(Saturation(1.0, -1.0), DiagramError);
  CHECK_THROWS_WITH(Saturation(1.0, -1.0), Contains("Saturation") && Contains("lower"));
  CHECK_THROWS_WITH(Saturation(Vec({0, 3}), Vec({1, 2})), Contains("element 1"));
  CHECK_THROWS_WITH(Saturation(Vec({0, 1}), Vec({1})), Contains("same size"));
  CHECK_NOTHROW(Saturation(2.0, 2.0));
  Saturation sat(-1.0, 1.0);
  sat.set_name("limiter");
  auto ctx = sat.CreateDefaultContext();
  ctx->FixInputPort(0, Vec({0.5}));
  ctx->SetNumericParameter(sat.GetParameterIndex("lower"), 3.0);
  CHECK_THROWS_WITH(sat.get_output_port(0).Eval(*ctx), Contains("limiter") && Contains("upper"));
}

TEST_CASE("a mux concatenates its inputs in order") {
  Mux mux({2, 1, 3});
  REQUIRE(mux.num_input_ports() == 3);
  CHECK(mux.get_input_port("u1").size() == 1);
  CHECK(mux.get_output_port("y").size() == 6);
  CHECK(Evaluate(mux, {Vec({1, 2}), Vec({3}), Vec({4, 5, 6})}) == Vec({1, 2, 3, 4, 5, 6}));
  CHECK_THROWS_WITH(Mux({2, 0}), Contains("Mux") && Contains(">= 1"));
  CHECK_THROWS_WITH(Mux(std::vector<int>{}), Contains("at least one"));
}

TEST_CASE("a demux splits its input into consecutive pieces") {
  Demux demux({1, 3, 2});
  CHECK(demux.get_input_port("u").size() == 6);
  REQUIRE(demux.num_output_ports() == 3);
  CHECK(demux.get_output_port("y1").size() == 3);
  const Vector u = Vec({1, 2, 3, 4, 5, 6});
  CHECK(Evaluate(demux, {u}, 0) == Vec({1}));
  CHECK(Evaluate(demux, {u}, 1) == Vec({2, 3, 4}));
  CHECK(Evaluate(demux, {u}, 2) == Vec({5, 6}));
  CHECK_THROWS_WITH(Demux({-1}), Contains("Demux") && Contains(">= 1"));
}

TEST_CASE("a mux followed by a demux returns the pieces in a diagram") {
  DiagramBuilder b;
  auto* a = b.AddNamedSystem<Constant>("a", Vec({1, 2}));
  auto* c = b.AddNamedSystem<Constant>("c", Vec({3, 4, 5}));
  auto* mux = b.AddNamedSystem<Mux>("mux", std::vector<int>{2, 3});
  auto* demux = b.AddNamedSystem<Demux>("demux", std::vector<int>{4, 1});
  b.Connect(*a, "y", *mux, "u0");
  b.Connect(*c, "y", *mux, "u1");
  b.Connect(*mux, *demux);
  b.ExportOutput(demux->get_output_port("y0"), "first");
  b.ExportOutput(demux->get_output_port("y1"), "last");
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  CHECK(d->get_output_port("first").Eval(*ctx) == Vec({1, 2, 3, 4}));
  CHECK(d->get_output_port("last").Eval(*ctx) == Vec({5}));
}

TEST_CASE("a sum closing a feedback loop gives the first-order step response") {
  // x' = k (r - x), x(0) = 0: x(t) = r (1 - exp(-k t)).
  const double r = 2.0, k = 3.0, horizon = 1.2;
  DiagramBuilder b;
  auto* reference = b.AddNamedSystem<Constant>("reference", r);
  auto* error = b.AddNamedSystem<Sum>("error", "+-");
  auto* gain = b.AddNamedSystem<Gain>("gain", k);
  auto* integrator = b.AddNamedSystem<Integrator>("integrator", 1);
  b.Connect(*reference, "y", *error, "u0");
  b.Connect(*integrator, "y", *error, "u1");
  b.Connect(*error, *gain);
  b.Connect(*gain, *integrator);
  auto d = b.Build();
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*d, nullptr, config);
  sim.AdvanceTo(horizon);
  const double x = sim.get_context().GetSubsystemContext(*integrator).get_continuous_state()[0];
  CHECK(x == Approx(r * (1 - std::exp(-k * horizon))).epsilon(1e-7));
}
