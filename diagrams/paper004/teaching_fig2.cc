#include "diagrams/paper004/teaching_fig2.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "blocks/control/cartesian_impedance_controller.h"
#include "blocks/learning/perturbation_interface.h"
#include "blocks/math/mux.h"
#include "blocks/sensors/artificial_skin.h"
#include "blocks/sinks/signal_log.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/simulated_teacher.h"
#include "diagrams/paper004/lwr_impedance.h"
#include "diagrams/registry.h"
#include "framework/check.h"
#include "framework/diagram_builder.h"
#include "plants/robots/gravity_compensation.h"
#include "plants/robots/rigid_body_tree_plant.h"

namespace handsim {

std::unique_ptr<Diagram> BuildTeachingFig2(const TeachingFig2Options& options) {
  DiagramBuilder b;
  // The flange's start pose is the reference point the teacher wiggles about.
  const LwrArm arm = AddLwrArm(&b);
  auto* controller = b.AddNamedSystem<CartesianImpedanceController>(
      "impedance", 7, options.controller_period, CartesianGains::kEigenbasis);

  SimulatedTeacherOptions teach;
  teach.frequencies = options.frequencies;
  teach.durations = Vector::Constant(options.frequencies.size(), options.phase_duration);
  teach.grip_forces = options.grip_forces;
  teach.amplitude = options.wiggle_amplitude;
  teach.direction = options.wiggle_direction;
  auto* teacher = b.AddNamedSystem<SimulatedTeacher>("teacher", teach);

  PerturbationInterfaceOptions io;
  io.sample_period = options.interface_period;
  io.band_low = options.band_low;
  io.band_high = options.band_high;
  io.sections_per_edge = options.sections_per_edge;
  io.window = options.window;
  io.pressure = options.pressure;
  io.interaction_unit = "N";
  io.lambda_low = options.lambda_low;
  io.lambda_high = options.lambda_high;
  io.psi_low = options.psi_low;
  io.psi_high = options.psi_high;
  auto* interface = b.AddNamedSystem<PerturbationInterface>("perturbation_interface", io);
  auto* k_rotation = b.AddNamedSystem<Constant>(
      "k_rotation", Vector::Constant(3, options.rotational_stiffness), "N*m/rad");
  auto* gains = b.AddNamedSystem<Mux>("gains", std::vector<int>{9, 3});

  ConnectImpedanceController(&b, arm, *controller);
  b.Connect(teacher->get_output_port("wrench"), arm.plant->get_input_port("wrench_lwr_flange"));
  b.Connect(teacher->get_output_port("force"), interface->get_input_port("interaction"));
  b.Connect(interface->get_output_port("stiffness"), gains->get_input_port(0));
  b.Connect(k_rotation->get_output_port("y"), gains->get_input_port(1));
  b.Connect(gains->get_output_port(0), controller->get_input_port("stiffness"));
  if (options.pressure) {
    // The teacher's grip presses both sides of the forearm's skin alike.
    auto* skin = b.AddNamedSystem<ArtificialSkin>("skin");
    b.Connect(teacher->get_output_port("grip_force"), skin->get_input_port("agonist_force"));
    b.Connect(teacher->get_output_port("grip_force"), skin->get_input_port("antagonist_force"));
    b.Connect(skin->get_output_port("grasp_pressure"), interface->get_input_port("grasp_pressure"));
    b.ExportOutput(skin->get_output_port("grasp_pressure"), "grasp_pressure");
  }
  b.ExportOutput(interface->get_output_port("stiffness"), "stiffness");
  b.ExportOutput(interface->get_output_port("covariance"), "covariance");
  b.ExportOutput(teacher->get_output_port("force"), "interaction");
  b.ExportOutput(teacher->get_output_port("frequency"), "frequency");
  b.ExportOutput(teacher->get_output_port("grip_force"), "grip_force");
  b.ExportOutput(arm.plant->get_output_port("lwr_flange_position"), "flange_position");
  b.ExportOutput(arm.plant->get_output_port("q"), "q");
  b.ExportOutput(controller->get_output_port("torque"), "torque");
  return b.Build(options.pressure ? "teaching_fig2_pressure" : "teaching_fig2");
}

namespace {

// The stiffness along the wiggle, u^T K_P u [N/m], at each logged row.
std::vector<double> StiffnessAlong(const SignalLog& log, const Eigen::Vector3d& u) {
  std::vector<std::vector<double>> k(9);
  for (int i = 0; i < 9; ++i) k[i] = log.Column("stiffness[" + std::to_string(i) + "]");
  std::vector<double> along(log.rows());
  for (int r = 0; r < log.rows(); ++r) {
    Eigen::Matrix3d K;
    for (int i = 0; i < 9; ++i) K.data()[i] = k[i][r];
    along[r] = u.dot(K * u);
  }
  return along;
}

// Per phase: the stiffness along the wiggle in its last half (after the 1 s window has filled
// with the phase's own wiggle), as min and max.
std::vector<KeyFigure> PhaseFigures(const SignalLog& log, const TeachingFig2Options& o) {
  const std::vector<double> along = StiffnessAlong(log, o.wiggle_direction);
  const std::vector<double> frequency = log.Column("frequency");
  std::vector<KeyFigure> figures;
  for (Eigen::Index p = 0; p < o.frequencies.size(); ++p) {
    const double from = (p + 0.5) * o.phase_duration, to = (p + 1) * o.phase_duration;
    double low = kInfinity, high = -kInfinity, f = 0;
    for (int r = 0; r < log.rows(); ++r) {
      if (log.times[r] < from || log.times[r] > to) continue;
      low = std::min(low, along[r]);
      high = std::max(high, along[r]);
      if (f == 0) f = frequency[r];  // as run (the teacher's frequencies are parameters)
    }
    const bool in_band = f >= o.band_low && f <= o.band_high;
    const double k_default = o.pressure ? 535.0 : 1000.0;
    const bool holds = in_band ? high < 0.5 * k_default : low > 0.99 * k_default;
    const std::string phase = FormatNumber(f) + " Hz phase";
    // In band the claim is about the highest value left (it fell), out of band the lowest.
    figures.push_back({"stiffness along the wiggle, " + phase + (in_band ? " (max" : " (min") +
                           " of its 2nd half)",
                       in_band ? high : low, "N/m",
                       in_band ? "falls (Fig 3: in band)" : "unchanged (Fig 3: out of band)",
                       std::string(holds ? "holds" : "does not hold") + ": " +
                           (in_band ? "in band, expected to fall towards k_min = 70 N/m"
                                    : "out of band, expected not to fall below the default " +
                                          FormatNumber(k_default) + " N/m"),
                       in_band ? "Fig 3: a wiggle inside the 2-10 Hz band softens the arm along it"
                               : "Fig 3: a wiggle outside the 2-10 Hz band leaves the stiffness "
                                 "alone",
                       Verdict(holds)});
  }
  return figures;
}

DiagramEntry TeachingEntry(bool pressure) {
  TeachingFig2Options o;
  o.pressure = pressure;
  if (pressure) {
    // A squeeze in the last (1 Hz, out of band) phase: 40 N over the 4e-3 m^2 palm is 1e4 Pa.
    o.grip_forces << 0, 0, 0, 40;
  }
  DiagramEntry e;
  e.name = pressure ? "teaching_fig2_pressure" : "teaching_fig2";
  e.paper = "004";
  e.description =
      std::string(
          "Fig 2 on the LWR: impedance stiffness taught online by a simulated teacher's "
          "wiggle at 3 -> 12 -> 6 -> 1 Hz through a 2-10 Hz band (Fig 3)") +
      (pressure ? "; default k_d and a squeeze (eq 11-12) in the last phase" : "");
  e.duration = o.phase_duration * static_cast<double>(o.frequencies.size());
  e.simulator.integrator = "rk4";
  e.simulator.fixed_step = o.controller_period;
  e.log_period = o.interface_period;
  e.build = [o] { return BuildTeachingFig2(o); };
  e.units = {{"stiffness", "N/m"}, {"covariance", "N^2"}, {"interaction", "N"},
             {"frequency", "Hz"},  {"grip_force", "N"},   {"flange_position", "m"},
             {"q", "rad"},         {"torque", "N*m"},     {"grasp_pressure", "Pa"}};
  e.key_figures = [o](const SignalLog& log) {
    std::vector<KeyFigure> figures = PhaseFigures(log, o);
    if (o.pressure) {
      // Half a second before the squeeze (and the schedule) ends.
      const std::vector<double> along = StiffnessAlong(log, o.wiggle_direction);
      const double at = o.phase_duration * static_cast<double>(o.frequencies.size()) - 0.5;
      int row = 0;
      while (row + 1 < log.rows() && log.times[row + 1] <= at) ++row;
      // eq 12 with lambda below lambda_low: k_d + (k_max - k_d) (psi - psi_low) / (psi_high -
      // psi_low), psi the skin's F / A for the 4e-3 m^2 palm.
      const double psi = o.grip_forces[o.grip_forces.size() - 1] / 4e-3;
      const double expected = std::clamp(
          535.0 + 465.0 * std::max(psi - o.psi_low, 0.0) / (o.psi_high - o.psi_low), 70.0, 1000.0);
      const bool holds = std::abs(along[row] - expected) < 1.0;
      figures.push_back({"stiffness along the wiggle while squeezed", along[row], "N/m",
                         "rises from k_d towards k_max (eq 12)",
                         std::string(holds ? "holds" : "does not hold") + ": eq 12 at psi = " +
                             FormatNumber(psi) + " Pa gives " + FormatNumber(expected) + " N/m",
                         "Eq 11-12: squeezing the arm's skin stiffens it from k_d towards k_max",
                         Verdict(holds)});
    }
    return figures;
  };
  e.figures = {{"stiffness",
                "Fig 3 (top): K_P as the teacher wiggles along y (yy along, xx and zz across)",
                {"stiffness[4]", "stiffness[0]", "stiffness[8]", "stiffness[1]"},
                "N/m"},
               {"interaction", "Fig 3 (top): the teacher's force along y", {"interaction[1]"}, "N"},
               {"frequency", "the teacher's wiggle frequency", {"frequency"}, "Hz"}};
  return e;
}

}  // namespace

void RegisterTeachingDiagrams(DiagramRegistry* registry) {
  registry->Add(TeachingEntry(false));
  registry->Add(TeachingEntry(true));
}

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterTeachingDiagrams);
