// The sampled-output check (SimulatorConfig::check_sampled_outputs): an output declared
// DependsOn::Sampled() whose calculation reads the time is caught at the first derivative
// evaluation that reuses it, naming its port; honest sampled outputs pass, the check changes no
// result, and without it the broken promise gives the wrong integral computed by hand below.
#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/continuous/integrator.h"
#include "blocks/discrete/zero_order_hold.h"
#include "blocks/math/gain.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
using Catch::Contains;

namespace {

// y = t, declared sampled: a broken promise (it reads the time).
class SampledClock final : public LeafSystem {
 public:
  SampledClock() {
    DeclareVectorOutputPort("y", 1, &SampledClock::Calc, DependsOn::NoInputs().Sampled());
  }

 private:
  void Calc(const Context& c, VectorView y) const { y[0] = c.get_time(); }
};

// A 10 Hz zero-order hold of the time (an integrator of 1), so that the discrete state changes
// every 0.1 s: the engine keeps sampled outputs between those changes.
struct ClockDiagram {
  std::unique_ptr<Diagram> diagram;
};

ClockDiagram BuildClockIntoIntegrator() {
  DiagramBuilder b;
  auto* clock = b.AddNamedSystem<SampledClock>("clock");
  auto* area = b.AddNamedSystem<Integrator>("area", 1);
  auto* one = b.AddNamedSystem<Constant>("one", 1.0);
  auto* time = b.AddNamedSystem<Integrator>("time", 1);
  auto* hold = b.AddNamedSystem<ZeroOrderHold>("hold", 0.1, 1);
  b.Connect(*clock, *area);
  b.Connect(*one, *time);
  b.Connect(*time, *hold);
  b.ExportOutput(area->get_output_port(0), "area");
  return {b.Build()};
}

SimulatorConfig Config(const std::string& integrator, bool check) {
  SimulatorConfig config;
  config.integrator = integrator;
  config.fixed_step = 1e-3;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  config.check_sampled_outputs = check;
  return config;
}

}  // namespace

TEST_CASE("a sampled output that reads the time is caught, naming its port") {
  for (const std::string integrator : {"cvode-bdf", "cvode-adams", "arkode-erk", "rk4"}) {
    INFO(integrator);
    const ClockDiagram d = BuildClockIntoIntegrator();
    Simulator sim(*d.diagram, nullptr, Config(integrator, true));
    CHECK_THROWS_WITH(sim.AdvanceTo(1.0), Contains("'clock.y'") &&
                                              Contains("declared DependsOn::Sampled()") &&
                                              Contains("remove .Sampled()"));
    // Caught in the first interval between updates, not at the end of the run.
    CHECK(sim.get_context().get_time() < 0.1);
  }
}

TEST_CASE("without the check the broken promise integrates the held value") {
  // Kept from each 10 Hz update, y is t_k on [t_k, t_k + 0.1): the area over [0, 1] is the left
  // Riemann sum 0.1 * 0.1 * (0 + 1 + ... + 9) = 0.45 instead of the exact 0.5.
  const ClockDiagram d = BuildClockIntoIntegrator();
  Simulator sim(*d.diagram, nullptr, Config("rk4", false));
  sim.AdvanceTo(1.0);
  const double area = d.diagram->get_output_port(0).Eval(sim.get_context())[0];
  CHECK(area == Approx(0.45).margin(1e-9));
}

TEST_CASE("honest sampled outputs pass the check, and the check changes no result") {
  // t -> hold (0.1 s) -> gain 2 -> integrator: the area over [0, 1] is 2 * 0.45 = 0.9 (the
  // hold's left Riemann sum of t, exact for steps landing on the samples).
  for (const std::string integrator : {"cvode-bdf", "arkode-erk", "rk4"}) {
    INFO(integrator);
    double areas[2];
    for (const bool check : {false, true}) {
      DiagramBuilder b;
      auto* one = b.AddNamedSystem<Constant>("one", 1.0);
      auto* time = b.AddNamedSystem<Integrator>("time", 1);
      auto* hold = b.AddNamedSystem<ZeroOrderHold>("hold", 0.1, 1);
      auto* gain = b.AddNamedSystem<Gain>("gain", 2.0);
      auto* area = b.AddNamedSystem<Integrator>("area", 1);
      b.Connect(*one, *time);
      b.Connect(*time, *hold);
      b.Connect(*hold, *gain);
      b.Connect(*gain, *area);
      b.ExportOutput(area->get_output_port(0), "area");
      auto diagram = b.Build();
      Simulator sim(*diagram, nullptr, Config(integrator, check));
      sim.AdvanceTo(1.0);
      areas[check] = diagram->get_output_port(0).Eval(sim.get_context())[0];
    }
    CHECK(areas[1] == Approx(0.9).margin(1e-7));
    CHECK(areas[0] == areas[1]);  // bit for bit
  }
}
