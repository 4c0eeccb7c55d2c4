// The example diagrams: a mass-spring-damper positioned by a PID controller following a
// sinusoidal set-point from a signal generator, once with a continuous PID and once with a PID
// sampled at 1 kHz and held, as a digital controller board would run it.
#include <algorithm>
#include <cmath>
#include <complex>

#include "blocks/control/discrete_pid_controller.h"
#include "blocks/control/pid_controller.h"
#include "blocks/math/sum.h"
#include "blocks/sources/signal_generator.h"
#include "diagrams/registry.h"
#include "framework/diagram_builder.h"
#include "plants/mass_spring_damper.h"

namespace handsim {

namespace {

constexpr double kControlPeriod = 1e-3;  // [s], 1 kHz

PidGains MassSpringGains() {
  PidGains g;
  g.kp = 2000;    // [N/m]
  g.ki = 5000;    // [N/(m*s)]
  g.kd = 100;     // [N*s/m]
  g.tf = 0.002;   // [s]
  g.u_min = -60;  // [N]: the actuator's force limit
  g.u_max = 60;
  return g;
}

std::unique_ptr<Diagram> BuildMassSpringPid(bool discrete) {
  DiagramBuilder b;
  SignalGeneratorOptions wave;
  wave.amplitude = 0.05;  // [m]
  wave.offset = 0.05;
  wave.frequency = 0.5;    // [Hz]
  wave.phase = -M_PI / 2;  // 0.05 - 0.05 cos(w t): starts at rest, no derivative kick
  auto* setpoint = b.AddNamedSystem<SignalGenerator>("setpoint", Waveform::kSine, wave, "m");
  auto* error = b.AddNamedSystem<Sum>("error", "+-");
  auto* plant = b.AddNamedSystem<MassSpringDamper>("plant");
  const PidUnits units{"m", "N"};
  const System* controller = nullptr;
  if (discrete) {
    controller = b.AddNamedSystem<DiscretePidController>("controller", MassSpringGains(),
                                                         kControlPeriod, units);
  } else {
    PidGains g = MassSpringGains();
    g.kb = 50;  // [1/s] back-calculation anti-windup
    controller = b.AddNamedSystem<PidController>("controller", g, units);
  }
  b.Connect(setpoint->get_output_port(0), error->get_input_port(0));
  b.Connect(plant->get_output_port("position"), error->get_input_port(1));
  b.Connect(error->get_output_port(0), controller->get_input_port(0));
  b.Connect(controller->get_output_port(0), plant->get_input_port("force"));
  b.ExportOutput(setpoint->get_output_port(0), "setpoint");
  b.ExportOutput(plant->get_output_port("position"), "position");
  b.ExportOutput(plant->get_output_port("velocity"), "velocity");
  b.ExportOutput(controller->get_output_port(0), "force");
  return b.Build(discrete ? "mass_spring_pid_discrete" : "mass_spring_pid");
}

}  // namespace

void RegisterExampleDiagrams(DiagramRegistry* registry) {
  const std::map<std::string, std::string> units = {
      {"setpoint", "m"}, {"position", "m"}, {"velocity", "m/s"}, {"force", "N"}};
  // The loop is linear while the force stays within its limits, so after the start the tracking
  // error is a sinusoid whose amplitude the closed-loop frequency response predicts.
  const auto key_figures = [](const SignalLog& log) {
    const std::vector<double> sp = log.Column("setpoint"), x = log.Column("position");
    const std::vector<double> f = log.Column("force");
    double error = 0, force = 0;
    for (int r = 0; r < log.rows(); ++r) {
      if (log.times[r] >= 2.0) error = std::max(error, std::abs(sp[r] - x[r]));
      force = std::max(force, std::abs(f[r]));
    }
    const MassSpringDamperParameters p;
    const PidGains g = MassSpringGains();
    const std::complex<double> s(0, M_PI);  // the set-point's 0.5 Hz
    const std::complex<double> loop = (g.kp + g.ki / s + g.kd * s / (g.tf * s + 1.0)) /
                                      (p.mass * s * s + p.damping * s + p.stiffness);
    const double predicted = 0.05 * std::abs(1.0 / (1.0 + loop));
    std::vector<KeyFigure> figures;
    figures.push_back({"tracking error amplitude after 2 s", error, "m", "",
                       "linear closed-loop prediction " + std::to_string(predicted) + " m"});
    figures.push_back({"peak actuator force", force, "N", "", "limit 60 N"});
    return figures;
  };
  DiagramEntry continuous;
  continuous.name = "mass_spring_pid";
  continuous.description =
      "1 kg mass on a 100 N/m spring following a 0.5 Hz set-point under a continuous PID";
  continuous.duration = 4.0;
  continuous.log_period = 1e-3;
  continuous.build = [] { return BuildMassSpringPid(false); };
  continuous.units = units;
  continuous.key_figures = key_figures;
  registry->Add(continuous);

  DiagramEntry sampled = continuous;
  sampled.name = "mass_spring_pid_discrete";
  sampled.description = "the same mass-spring-damper under a PID sampled and held at 1 kHz";
  sampled.build = [] { return BuildMassSpringPid(true); };
  registry->Add(sampled);
}

HANDSIM_REGISTER_DIAGRAMS(RegisterExampleDiagrams);

}  // namespace handsim
