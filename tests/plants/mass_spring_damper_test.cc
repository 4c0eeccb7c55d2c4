// MassSpringDamper against the closed-form free response of an underdamped oscillator.
#include "plants/mass_spring_damper.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "framework/simulator.h"

using namespace handsim;

TEST_CASE("a released mass-spring-damper follows the underdamped free response") {
  MassSpringDamperParameters p;
  p.mass = 2.0;
  p.stiffness = 50.0;
  p.damping = 1.0;
  p.x0 = 0.1;
  MassSpringDamper plant(p);
  auto context = plant.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(1));
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(plant, std::move(context), config);
  // x = x0 e^{-zeta wn t} (cos wd t + zeta wn / wd sin wd t).
  const double wn = std::sqrt(p.stiffness / p.mass),
               zeta = p.damping / (2 * std::sqrt(p.stiffness * p.mass));
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  for (double t : {0.3, 1.0, 2.7}) {
    sim.AdvanceTo(t);
    const double exact =
        p.x0 * std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
    CHECK(plant.get_output_port("position").Eval(sim.get_context())[0] ==
          Approx(exact).margin(1e-8));
  }
}

TEST_CASE("a constant force settles the mass at F / k") {
  MassSpringDamper plant;  // 1 kg, 100 N/m, 2 N s/m
  auto context = plant.CreateDefaultContext();
  context->FixInputPort(0, Vector::Constant(1, 5.0));
  Simulator sim(plant, std::move(context));
  sim.AdvanceTo(20.0);
  CHECK(plant.get_output_port("position").Eval(sim.get_context())[0] == Approx(0.05).margin(1e-6));
}
