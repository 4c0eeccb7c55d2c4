// Builds against an installed handsim, as a user's project would: exponential decay
// x' = -x / tau from x(0) = 1, simulated to t = 1 s and checked against exp(-1 / tau).
#include <cmath>
#include <cstdio>

#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

int main() {
  using namespace handsim;
  const double tau = 0.25;
  DiagramBuilder builder;
  auto* state = builder.AddNamedSystem<Integrator>("state", Vector::Constant(1, 1.0));
  auto* decay = builder.AddNamedSystem<Gain>("decay", -1.0 / tau);
  builder.Connect(*state, *decay);
  builder.Connect(*decay, *state);
  auto diagram = builder.Build("decay");

  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator simulator(*diagram, nullptr, config);
  simulator.AdvanceTo(1.0);
  const double x = state->get_output_port(0).Eval(simulator.get_context())[0];
  const double exact = std::exp(-1.0 / tau);
  std::printf("handsim consumer: x(1) = %.10f, exact %.10f\n", x, exact);
  return std::abs(x - exact) < 1e-8 ? 0 : 1;
}
