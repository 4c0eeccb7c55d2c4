// The hot path allocates nothing: once a simulation has taken its first step, AdvanceTo makes no
// heap allocation. Counted with a replaced global operator new.
#include <catch2/catch.hpp>

#include "../allocation_counter.h"
#include "blocks/continuous/integrator.h"
#include "blocks/discrete/zero_order_hold.h"
#include "blocks/math/gain.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/signal_generator.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "test_systems.h"

using handsim_test::g_allocations;

using namespace handsim;

namespace {
// A damped oscillator under a sampled feedback: continuous state, a 1 kHz discrete update that
// restarts the integrator, outputs and inputs -- every mechanism of the hot path.
std::unique_ptr<Diagram> MakeLoop() {
  DiagramBuilder b;
  auto* x = b.AddNamedSystem<Integrator>("position", Vector::Constant(1, 1.0));
  auto* v = b.AddNamedSystem<Integrator>("velocity", 1);
  auto* k = b.AddNamedSystem<Gain>("stiffness", -40.0);
  auto* zoh = b.AddNamedSystem<ZeroOrderHold>("zoh", 1e-3);
  b.Connect(*v, *x);
  b.Connect(*x, *zoh);
  b.Connect(*zoh, *k);
  b.Connect(*k, *v);
  return b.Build("loop");
}
}  // namespace

TEST_CASE("AdvanceTo allocates no heap memory after the first step") {
  for (const std::string name : {"cvode-bdf", "cvode-adams", "arkode-erk", "rk4"})
    for (const bool check : {false, true}) {
      INFO(name << (check ? " with" : " without") << " the sampled-output check");
      auto d = MakeLoop();
      SimulatorConfig config;
      config.integrator = name;
      config.fixed_step = 1e-4;
      config.check_sampled_outputs = check;
      Simulator sim(*d, nullptr, config);
      sim.AdvanceTo(0.01);
      const long before = g_allocations.load();
      sim.AdvanceTo(1.0);
      CHECK(g_allocations.load() - before == 0);
      CHECK(sim.statistics().discrete_updates >= 1000);
    }
}

TEST_CASE("a witness-driven simulation allocates nothing after the first step") {
  // The bouncing ball records impact times in a vector; reserve it so that only the engine is
  // measured.
  testing::BouncingBall ball(1.0, 0.5, 9.81);
  Simulator sim(ball);
  sim.get_mutable_context()
      .get_mutable_abstract_state<std::vector<double>>(AbstractStateIndex{0})
      .reserve(1000);
  sim.AdvanceTo(0.01);
  const long before = g_allocations.load();
  sim.AdvanceTo(1.5);
  CHECK(g_allocations.load() - before == 0);
  CHECK(sim.statistics().witness_triggers >= 2);
}

TEST_CASE("stopping and restarting at a square wave's edges allocates nothing") {
  for (const std::string name : {"cvode-bdf", "cvode-adams", "arkode-erk"}) {
    INFO(name);
    DiagramBuilder b;
    SignalGeneratorOptions o;
    o.frequency = 10.0;
    auto* square = b.AddNamedSystem<SignalGenerator>("square", Waveform::kSquare, o);
    auto* integral = b.AddNamedSystem<Integrator>("integral", 1);
    b.Connect(*square, *integral);
    auto d = b.Build("square_integral");
    SimulatorConfig config;
    config.integrator = name;
    Simulator sim(*d, nullptr, config);
    sim.AdvanceTo(0.01);
    const long before = g_allocations.load();
    sim.AdvanceTo(1.0);
    CHECK(g_allocations.load() - before == 0);
    CHECK(sim.statistics().integrator_restarts == 19);  // edges every 50 ms, the last at 1 s
  }
}
