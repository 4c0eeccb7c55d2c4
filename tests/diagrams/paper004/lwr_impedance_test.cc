// paper 004's arm: the LWR (URDF) under 1 kHz Cartesian impedance with gravity compensation
// (diagrams/paper004/lwr_impedance), against the statics of its spring.
#include <catch2/catch.hpp>
#include <cmath>
#include <thread>

#include "diagrams/paper004/lwr_impedance.h"
#include "framework/simulator.h"

using namespace handsim;

TEST_CASE("the LWR under Cartesian impedance yields to a push by F / K") {
  // Independent truth: in the static equilibrium the controller's spring K (p_d - p) balances
  // the push F, so the flange moves by F / K along the push (gravity is compensated; the
  // orientation is held, and the push at the flange's origin has no moment about it).
  for (const double stiffness : {500.0, 2000.0}) {
    LwrImpedanceOptions o;
    o.stiffness = stiffness;
    o.push = 20;
    o.damping = 2 * std::sqrt(stiffness * 5.0);  // about critical for ~5 kg
    auto diagram = BuildLwrImpedance(o);
    SimulatorConfig config;
    config.integrator = "rk4";
    config.fixed_step = 1e-3;
    Simulator sim(*diagram, nullptr, config);
    const auto& position = diagram->get_output_port("flange_position");
    const Vector p0 = position.Eval(sim.get_context());
    sim.AdvanceTo(6.0);
    const Vector p = position.Eval(sim.get_context());
    INFO("K = " << stiffness << " N/m, displacement " << (p - p0).transpose());
    CHECK(p[1] - p0[1] == Approx(o.push / stiffness).epsilon(0.01));
    CHECK(std::abs(p[0] - p0[0]) < 0.02 * o.push / stiffness);
    CHECK(std::abs(p[2] - p0[2]) < 0.02 * o.push / stiffness);
  }
}


TEST_CASE("one built LWR diagram simulated in two threads at once gives the single-thread result") {
  // The model's scratch space lives in each Context, not in the shared plant or model: two
  // simultaneous runs of one diagram must not disturb each other.
  auto diagram = BuildLwrImpedance();
  auto run = [&] {
    SimulatorConfig config;
    config.integrator = "rk4";
    config.fixed_step = 1e-3;
    Simulator sim(*diagram, nullptr, config);
    sim.AdvanceTo(2.0);
    return Vector(sim.get_context().get_continuous_state());
  };
  const Vector alone = run();
  Vector a, b;
  std::thread ta([&] { a = run(); });
  std::thread tb([&] { b = run(); });
  ta.join();
  tb.join();
  CHECK(a == alone);
  CHECK(b == alone);
}
