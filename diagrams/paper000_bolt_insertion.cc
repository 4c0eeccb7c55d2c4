// Paper 000's closed-loop bolt insertion (section 2, Fig 6): the assembly strategy supervises,
// the stiffness subsystem switches the grasp stiffness by strategy step, and the compliant bolt
// on the holed surface (eq 17-20 with the groove) answers with its position, depth and force.
// The hole lies at polar (2 cm, pi/6) from the bolt's start: the paper prints "r = 2" without a
// unit; 2 cm is chosen (inside the default e_max of 2.5 cm, a few hole radii away).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "blocks/assembly/assembly_strategy.h"
#include "blocks/math/demux.h"
#include "blocks/stiffness/stiffness_subsystem.h"
#include "diagrams/registry.h"
#include "framework/diagram_builder.h"
#include "plants/assembly/bolt_on_surface.h"

namespace handsim {

namespace {

// Where the hole is, relative to the bolt's start: distance = disc_radius * sqrt(area_fraction)
// at `bearing`. With area_fraction and bearing drawn uniformly from [0, 1] and [0, 2 pi), the
// hole is uniform over the disc of radius disc_radius (the batch spec has no disc sampling).
class HolePlacement final : public LeafSystem {
 public:
  HolePlacement() {
    disc_radius_ = DeclareNumericParameter("disc_radius", 0.02, "m", 0, kInfinity,
                                           "hole distance when area_fraction = 1");
    area_fraction_ =
        DeclareNumericParameter("area_fraction", 1.0, "1", 0, 1, "(distance / disc_radius)^2");
    bearing_ = DeclareNumericParameter("bearing", std::numbers::pi / 6, "rad", -kInfinity,
                                       kInfinity, "direction of the hole from the bolt's start");
    DeclareVectorOutputPort("position", 2, &HolePlacement::Calc, DependsOn::NoInputs());
  }

 private:
  void Calc(const Context& context, VectorView y) const {
    const double r = context.get_numeric_parameter_scalar(disc_radius_) *
                     std::sqrt(context.get_numeric_parameter_scalar(area_fraction_));
    const double theta = context.get_numeric_parameter_scalar(bearing_);
    y[0] = r * std::cos(theta);
    y[1] = r * std::sin(theta);
  }
  int disc_radius_, area_fraction_, bearing_;
};

std::unique_ptr<Diagram> BuildBoltInsertion() {
  DiagramBuilder b;
  assembly::AssemblyStrategyOptions strategy_options;
  strategy_options.timeout = 38.0;  // the whole disc's square path takes about 23 s
  strategy_options.period = 2e-3;   // 500 Hz supervisor: half the integrator restarts of 1 kHz
  auto* strategy = b.AddNamedSystem<assembly::AssemblyStrategy>("strategy", strategy_options);
  auto* stiffness = b.AddNamedSystem<StiffnessSubsystem>("stiffness");
  auto* hole = b.AddNamedSystem<HolePlacement>("hole");
  assembly::BoltOnSurfaceOptions bolt_options;
  bolt_options.grasp_stiffness_input = true;
  bolt_options.hole_position_input = true;
  // The bolt starts with its keys 1 rad away from the hole's grooves, so that the rotation of
  // step 3 is needed (the paper's groove "do not match" case).
  bolt_options.contact.groove_angle = 1.0;
  // Friction regularised below 1 mm/s (the default 0.1 mm/s makes the sliding bolt ten times
  // stiffer for the integrator, which restarts at every 1 ms strategy update, for no visible
  // difference at search speeds of centimetres per second).
  bolt_options.contact.slip_velocity = 1e-3;
  auto* bolt = b.AddNamedSystem<assembly::BoltOnSurface>("bolt", bolt_options);
  auto* split = b.AddNamedSystem<Demux>("split", std::vector<int>{1, 1});

  b.Connect(*strategy, "step", *stiffness, "step");
  b.Connect(*stiffness, "grasp_stiffness", *bolt, "grasp_stiffness");
  b.Connect(*strategy, "position_command", *bolt, "position_command");
  b.Connect(*strategy, "rotation_command", *bolt, "rotation_command");
  b.Connect(*strategy, "force_command", *bolt, "force_command");
  b.Connect(*hole, "position", *bolt, "hole_position");
  b.Connect(*bolt, "force", *strategy, "force");
  b.Connect(*bolt, "depth", *strategy, "depth");
  b.Connect(*bolt, "position", *strategy, "position");
  b.Connect(*bolt, "position", *split, "u");

  b.ExportOutput(split->get_output_port("y0"), "x");
  b.ExportOutput(split->get_output_port("y1"), "y");
  b.ExportOutput(bolt->get_output_port("force"), "contact_force");
  b.ExportOutput(strategy->get_output_port("step"), "step");
  b.ExportOutput(strategy->get_output_port("status"), "status");
  b.ExportOutput(bolt->get_output_port("depth"), "depth");
  b.ExportOutput(bolt->get_output_port("rotation"), "rotation");
  b.ExportOutput(strategy->get_output_port("force_command"), "force_command");
  return b.Build("bolt_insertion");
}

}  // namespace

void RegisterBoltInsertionDiagrams(DiagramRegistry* registry) {
  DiagramEntry e;
  e.name = "bolt_insertion";
  e.description =
      "paper 000 Fig 6: strategy, stiffness subsystem and compliant grooved bolt find and enter "
      "a hole at polar (2 cm, pi/6)";
  e.duration = 40.0;
  e.log_period = 5e-3;
  e.simulator.integrator = "cvode-bdf";
  e.simulator.rtol = 1e-6;
  e.simulator.atol = 1e-9;
  e.build = [] { return BuildBoltInsertion(); };
  e.units = {{"x", "m"},      {"y", "m"},     {"contact_force", "N"}, {"step", "1"},
             {"status", "1"}, {"depth", "m"}, {"rotation", "rad"},    {"force_command", "N"}};
  e.paper = "000";
  e.figures = {
      {"bolt_trajectory", "Fig 6: bolt position x, y against time", {"x", "y"}, "m"},
      {"contact_force",
       "Fig 6: contact force against time",
       {"contact_force", "force_command"},
       "N"},
  };
  e.key_figures = [](const SignalLog& log) {
    const std::vector<double> status = log.Column("status"), force = log.Column("contact_force");
    const std::vector<double> command = log.Column("force_command");
    double t_done = NAN, peak = 0, fc = 0;
    for (int r = 0; r < log.rows(); ++r) {
      if (std::isnan(t_done) && status[r] == 3) t_done = log.times[r];
      peak = std::max(peak, force[r]);
      fc = std::max(fc, command[r]);
    }
    const bool success = !std::isnan(t_done);
    std::vector<KeyFigure> figures;
    figures.push_back({"time to insertion", success ? t_done : -1, "s", "",
                       success ? "status done (step 4) first logged" : "not inserted (-1)"});
    figures.push_back({"success", success ? 1.0 : 0.0, "1", "", "1: required depth reached"});
    figures.push_back({"peak contact force", peak, "N", "",
                       "F_c = " + std::to_string(fc) +
                           " N; eq 20 never exceeds F_c (the groove raises it back to F_c)"});
    return figures;
  };
  registry->Add(e);
}

}  // namespace handsim
