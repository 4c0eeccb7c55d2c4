// The README's "Writing a block" example (DcMotor), compiled from the README itself (CMake copies
// its code block into readme_block.h), simulated and checked against the closed form of its ODE.
#include "readme_block.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/parameter_paths.h"
#include "framework/simulator.h"

namespace handsim {
namespace {

// At a constant voltage u from rest, J w' = Kt (u - Kt w) / R is a first-order lag:
// w = w_inf (1 - exp(-t / tau)) with w_inf = u / Kt and tau = R J / Kt^2, and the angle is its
// integral w_inf (t - tau (1 - exp(-t / tau))).
double ClosedFormAngle(double u, double Kt, double R, double J, double t) {
  const double w_inf = u / Kt, tau = R * J / (Kt * Kt);
  return w_inf * (t - tau * (1 - std::exp(-t / tau)));
}

double SimulatedAngle(double u, const std::vector<ParameterAssignment>& set, double t) {
  DiagramBuilder b;
  auto* source = b.AddNamedSystem<Constant>("voltage", u, "V");
  auto* motor = b.AddNamedSystem<DcMotor>("motor");
  b.Connect(*source, *motor);
  b.ExportOutput(motor->get_output_port(0), "angle");
  auto diagram = b.Build("readme_motor");
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator simulator(*diagram);
  simulator.set_config(config);
  ApplyParameters(ListParameters(*diagram), set, &simulator.get_mutable_context());
  simulator.AdvanceTo(t);
  return diagram->get_output_port("angle").Eval(simulator.get_context())[0];
}

TEST_CASE("README block example: DcMotor at 2 V follows the closed form of its first-order lag") {
  // Defaults Kt 0.05 N*m/A, R 1 Ohm, J 1e-4 kg*m^2: tau = 40 ms, w_inf = 40 rad/s.
  for (double t : {0.01, 0.04, 0.2}) {
    const double expected = ClosedFormAngle(2.0, 0.05, 1.0, 1e-4, t);
    CHECK(SimulatedAngle(2.0, {}, t) == Approx(expected).epsilon(1e-7));
  }
}

TEST_CASE("README block example: its parameters change the run (Kt, R, J by path)") {
  const std::vector<ParameterAssignment> set = {{"motor.Kt", Matrix::Constant(1, 1, 0.1)},
                                                {"motor.R", Matrix::Constant(1, 1, 2.0)},
                                                {"motor.J", Matrix::Constant(1, 1, 3e-4)}};
  // tau = 2 * 3e-4 / 0.01 = 60 ms, w_inf = 20 rad/s.
  const double expected = ClosedFormAngle(2.0, 0.1, 2.0, 3e-4, 0.1);
  CHECK(SimulatedAngle(2.0, set, 0.1) == Approx(expected).epsilon(1e-7));
  CHECK(std::abs(expected - ClosedFormAngle(2.0, 0.05, 1.0, 1e-4, 0.1)) > 0.5);  // a real change
}

}  // namespace
}  // namespace handsim
