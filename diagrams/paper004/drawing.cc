#include "diagrams/paper004/drawing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "blocks/control/cartesian_impedance_controller.h"
#include "blocks/math/gain.h"
#include "blocks/math/mux.h"
#include "blocks/math/sum.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/signal_generator.h"
#include "blocks/sources/smooth_ramp.h"
#include "diagrams/paper004/lwr_impedance.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/diagram_builder.h"
#include "plants/robots/fingertip_contact.h"
#include "plants/robots/gravity_compensation.h"
#include "plants/robots/rigid_body_tree_plant.h"

namespace handsim {

std::unique_ptr<Diagram> BuildDrawing(const DrawingOptions& o) {
  DiagramBuilder b;
  const LwrArm arm = AddLwrArm(&b);
  const Eigen::Vector3d p0 =
      LwrModel()->FramePose(LwrStartPose(), "lwr_flange").topRightCorner<3, 1>();

  // The reference: p_d(t) = p0 + e_y s(t) - e_z d(t), the line's progress s and the depth d
  // each a half-cosine ramp; the orientation stays the start's.
  SmoothRampOptions lowering;
  lowering.end = o.depth;
  lowering.duration = o.lowering_time;
  auto* depth = b.AddNamedSystem<SmoothRamp>("depth", lowering, "m");
  SmoothRampOptions line;
  line.end = o.line_length;
  line.start_time = o.line_start;
  line.duration = o.line_duration;
  auto* progress = b.AddNamedSystem<SmoothRamp>("line", line, "m");
  auto* offsets = b.AddNamedSystem<Mux>("reference_offsets", std::vector<int>{1, 1});
  Matrix offset_axes = Matrix::Zero(12, 2);
  offset_axes(1, 0) = 1;   // the line along base y
  offset_axes(2, 1) = -1;  // the depth below the surface
  auto* offset = b.AddNamedSystem<Gain>("reference_offset", offset_axes);
  auto* pose_d = b.AddNamedSystem<Sum>("reference", "++", 12);
  b.Connect(*progress, "y", *offsets, "u0");
  b.Connect(*depth, "y", *offsets, "u1");
  b.Connect(*offsets, "y", *offset, "u");
  b.Connect(*arm.pose_d, "y", *pose_d, "u0");
  b.Connect(*offset, "y", *pose_d, "u1");

  // K_P = diag(stiffness) in base axes, K_R about the flange's axes: eq 2's block-diagonal K.
  auto* controller = b.AddNamedSystem<CartesianImpedanceController>(
      "impedance", 7, o.controller_period, CartesianGains::kEigenbasis);
  // K_P column-major, so that a taught (full) K_P can be set as it is.
  const Eigen::Matrix3d k_p = o.stiffness.asDiagonal();
  auto* stiffness = b.AddNamedSystem<Constant>(
      "stiffness", Vector(Eigen::Map<const Vector>(k_p.data(), 9)), "N/m");
  auto* rotational = b.AddNamedSystem<Constant>(
      "rotational_stiffness", Vector::Constant(3, o.rotational_stiffness), "N*m/rad");
  auto* gains = b.AddNamedSystem<Mux>("gains", std::vector<int>{9, 3});
  b.Connect(*stiffness, "y", *gains, "u0");
  b.Connect(*rotational, "y", *gains, "u1");
  b.Connect(*gains, "y", *controller, "stiffness");
  ConnectImpedanceController(&b, arm, *controller, &pose_d->get_output_port("y"));

  // The board: a fixed box whose top face the pen's tip touches at the start.
  FingertipContactOptions contact_options;
  contact_options.fingertips = {"lwr_flange"};
  contact_options.tip_radius = o.tip_radius;
  const double half_thickness = 0.01;
  contact_options.object = Shape::Box(Eigen::Vector3d(0.5, 0.5, half_thickness));
  contact_options.law.stiffness = o.board_stiffness;
  contact_options.law.damping = o.board_damping;
  contact_options.law.friction = o.board_friction;
  contact_options.law.slip_speed = o.board_slip_speed;
  auto* contact = b.AddNamedSystem<FingertipContact>("board_contact", contact_options);
  Vector board_pose(7);
  board_pose << p0.x(), p0.y() + 0.5 * o.line_length, p0.z() - o.tip_radius - half_thickness, 1, 0,
      0, 0;
  auto* board = b.AddNamedSystem<Constant>("board_pose", board_pose, "m");
  auto* board_velocity = b.AddNamedSystem<Constant>("board_velocity", Vector::Zero(6), "m/s");
  b.Connect(*arm.plant, "lwr_flange_position", *contact, "lwr_flange_position");
  b.Connect(*arm.plant, "lwr_flange_velocity", *contact, "lwr_flange_velocity");
  b.Connect(*board, "y", *contact, "object_pose");
  b.Connect(*board_velocity, "y", *contact, "object_velocity");

  // The impulses along base x, added to the board's wrench on the flange.
  SignalGeneratorOptions pulses;
  pulses.amplitude = o.impulse_force;
  pulses.frequency = 1.0 / o.impulse_period;
  pulses.duty_cycle = o.impulse_duration / o.impulse_period;
  pulses.delay = o.first_impulse;
  auto* impulse = b.AddNamedSystem<SignalGenerator>("impulse", Waveform::kPulse, pulses, "N");
  Matrix along_x = Matrix::Zero(6, 1);
  along_x(0, 0) = 1;
  auto* impulse_wrench = b.AddNamedSystem<Gain>("impulse_direction", along_x);
  auto* wrench = b.AddNamedSystem<Sum>("flange_wrench", "++", 6);
  b.Connect(*impulse, "y", *impulse_wrench, "u");
  b.Connect(*impulse_wrench, "y", *wrench, "u0");
  b.Connect(*contact, "wrench_lwr_flange", *wrench, "u1");
  b.Connect(*wrench, "y", *arm.plant, "wrench_lwr_flange");

  b.ExportOutput(arm.plant->get_output_port("lwr_flange_position"), "flange_position");
  b.ExportOutput(pose_d->get_output_port("y"), "pose_d");
  b.ExportOutput(contact->get_output_port("normal_force_lwr_flange"), "contact_force");
  b.ExportOutput(contact->get_output_port("wrench_lwr_flange"), "board_wrench");
  b.ExportOutput(impulse->get_output_port("y"), "impulse");
  b.ExportOutput(arm.plant->get_output_port("q"), "q");
  b.ExportOutput(controller->get_output_port("torque"), "torque");
  return b.Build("teaching_drawing");
}

DrawingOutcome EvaluateDrawing(const SignalLog& log) {
  const std::vector<double> force = log.Column("contact_force");
  const std::vector<double> x = log.Column("flange_position[0]");
  const std::vector<double> line = log.Column("pose_d[1]");
  DrawingOutcome out;
  for (double f : force) out.max_contact_force = std::max(out.max_contact_force, f);
  // While drawing: the reference strictly between the line's first and last point.
  const double first = line.front(), last = line.back(), margin = 1e-9 * (1 + std::abs(last));
  std::vector<double> drawing;  // x across the line while drawing
  for (size_t i = 0; i < x.size(); ++i)
    if (std::abs(line[i] - first) > margin && std::abs(line[i] - last) > margin)
      drawing.push_back(x[i]);
  if (drawing.size() > 1) {
    double sum = 0, sum_sq = 0;
    for (double v : drawing) sum += v;
    const double mean = sum / static_cast<double>(drawing.size());
    for (double v : drawing) sum_sq += (v - mean) * (v - mean);
    out.deviation_std = std::sqrt(sum_sq / static_cast<double>(drawing.size() - 1));
  }
  out.aborted = out.max_contact_force > kDrawingAbortForce;
  out.success = !out.aborted && out.deviation_std < kDrawingDeviationThreshold;
  return out;
}

Matrix TaughtDrawingStiffness(const PreparedDiagram& teaching, double wiggle, double grip) {
  RunRequest request = teaching.DefaultRequest();
  auto all = [](double v) { return Matrix::Constant(4, 1, v); };
  request.parameters = {{"teacher.frequencies", all(3.0)},
                        {"teacher.durations", all(1.0)},
                        {"teacher.grip_forces", all(grip)},
                        {"teacher.amplitude", Matrix::Constant(1, 1, wiggle)},
                        {"teacher.direction", Eigen::Vector3d(0, 0, 1)}};
  request.t_final = 4.0;
  const RunResult result = teaching.Run(request);
  if (!result.ok) throw SimulationError("drawing_teaching: " + result.error);
  Matrix k(9, 1);
  for (int i = 0; i < 9; ++i)
    k(i) = result.log.Column("stiffness[" + std::to_string(i) + "]").back();
  return k;
}

namespace {

DiagramEntry DrawingEntry() {
  DiagramEntry e;
  e.name = "teaching_drawing";
  e.paper = "004";
  e.description =
      "Section 6.2's drawing task on the LWR: a pen drawn along a board with its reference 2 cm "
      "behind the surface, 5 N impulses along x; constant K_P = diag(1000, 535, 70) N/m";
  e.duration = 7.5;
  e.simulator.integrator = "rk4";
  e.simulator.fixed_step = 1e-3;
  e.log_period = 2e-3;
  e.build = [] { return BuildDrawing(); };
  e.units = {{"flange_position", "m"}, {"pose_d", "m"}, {"contact_force", "N"},
             {"impulse", "N"},         {"q", "rad"},    {"torque", "N*m"}};
  e.figures = {{"contact_force",
                "Fig 10: the board's force on the pen (abort above 15 N)",
                {"contact_force", "impulse"},
                "N"},
               {"line",
                "Fig 10: the pen across its line (x) and along it (y)",
                {"flange_position[0]", "flange_position[1]", "pose_d[1]"},
                "m"}};
  e.key_figures = [](const SignalLog& log) {
    const DrawingOutcome o = EvaluateDrawing(log);
    return std::vector<KeyFigure>{
        {"largest contact force", o.max_contact_force, "N", "abort above 15 N",
         o.aborted ? "aborted" : "not aborted"},
        {"standard deviation across the line while drawing", o.deviation_std, "m", "",
         "success below 2 mm (chosen: a marker stroke's width)"},
        {"successful trial", o.success ? 1.0 : 0.0, "1", "",
         "high k_x and low k_z should succeed (section 6.2)",
         "Section 6.2: a high k_x and a low k_z draw the line (K_P = diag(1000, 535, 70) N/m)",
         Verdict(o.success)}};
  };
  return e;
}

Matrix DiagonalStiffness(double kx, double ky, double kz) {
  Matrix k = Matrix::Zero(9, 1);
  k(0) = kx;
  k(4) = ky;
  k(8) = kz;
  return k;
}

// One trial of teaching_drawing with K_P = `k` (9, column-major); a failed run is an error.
DrawingOutcome DrawWith(const PreparedDiagram& drawing, const Matrix& k, const std::string& study) {
  RunRequest request = drawing.DefaultRequest();
  request.parameters.push_back({"stiffness.value", k});
  const RunResult result = drawing.Run(request);
  if (!result.ok) throw SimulationError(study + ": " + result.error);
  return EvaluateDrawing(result.log);
}

std::string Format(const char* format, double a, double b) {
  char text[96];
  std::snprintf(text, sizeof text, format, a, b);
  return text;
}

StudyEntry StiffnessMapStudy() {
  StudyEntry study;
  study.name = "drawing_stiffness_map";
  study.paper = "004";
  study.description =
      "teaching_drawing over constant stiffness settings: k_x and k_z each 70, 200, 535 and 1000 "
      "N/m (k_y 535), and k_y 70 against 1000 at one setting; which settings succeed";
  study.run = [] {
    const PreparedDiagram prepared(DrawingEntry());
    const std::vector<double> levels = {70, 200, 535, 1000};
    auto run = [&](double kx, double ky, double kz) {
      return DrawWith(prepared, DiagonalStiffness(kx, ky, kz), "drawing_stiffness_map");
    };
    std::vector<KeyFigure> figures;
    double least_kx = 1e300, most_kz = 0;
    int successes = 0;
    bool only_stiff_x_soft_z = true;  // every success has k_x above k_z
    for (double kx : levels)
      for (double kz : levels) {
        const DrawingOutcome o = run(kx, 535, kz);
        std::string note = Format("largest contact force %.1f N", o.max_contact_force, 0);
        note += o.aborted ? ", aborted" : (o.success ? ", success" : ", too far off the line");
        figures.push_back({Format("std across the line at k_x %.0f, k_z %.0f N/m", kx, kz),
                           o.deviation_std, "m", "", note});
        if (o.success) {
          ++successes;
          only_stiff_x_soft_z = only_stiff_x_soft_z && kx > kz;
          least_kx = std::min(least_kx, kx);
          most_kz = std::max(most_kz, kz);
        }
      }
    figures.push_back({"successful settings of 16", static_cast<double>(successes), "1", "",
                       successes > 0
                           ? Format("all with k_x >= %.0f and k_z <= %.0f N/m", least_kx, most_kz)
                           : "none",
                       "Section 6.2: the line is drawn with k_x high and k_z low, not otherwise",
                       Verdict(successes > 0 && only_stiff_x_soft_z)});
    const DrawingOutcome soft_y = run(1000, 70, 70), stiff_y = run(1000, 1000, 70);
    // "No influence" read as: the same outcome, and the std across the line within 10 %.
    const bool same_outcome = soft_y.success == stiff_y.success &&
                              std::abs(stiff_y.deviation_std - soft_y.deviation_std) <=
                                  0.1 * std::max(soft_y.deviation_std, stiff_y.deviation_std);
    figures.push_back({"k_y 70 -> 1000 N/m at k_x 1000, k_z 70: change of the std across the line",
                       stiff_y.deviation_std - soft_y.deviation_std, "m",
                       "k_y has no influence (section 6.2)",
                       Format("%.3g vs %.3g m", soft_y.deviation_std, stiff_y.deviation_std),
                       "Section 6.2: k_y has no influence on the drawing (outcome and the std "
                       "across the line within 10 %)",
                       Verdict(same_outcome)});
    figures.push_back(
        {"k_y 70 -> 1000 N/m at k_x 1000, k_z 70: change of the largest contact force",
         stiff_y.max_contact_force - soft_y.max_contact_force, "N",
         "k_y has no influence (section 6.2)",
         Format("%.3g vs %.3g N", soft_y.max_contact_force, stiff_y.max_contact_force)});
    return figures;
  };
  return study;
}

StudyEntry TeachingStudy() {
  StudyEntry study;
  study.name = "drawing_teaching";
  study.paper = "004";
  study.description =
      "a simulated teacher sets teaching_drawing's stiffness through the interfaces of "
      "teaching_fig2_pressure, from k_d = 535 N/m: after an aborted trial it wiggles 2 N harder "
      "along z, after a wobbly one it squeezes 10 N harder; the trials until a success";
  study.run = [] {
    const PreparedDiagram drawing(DrawingEntry());
    const PreparedDiagram teaching(BuiltinDiagrams().Find("teaching_fig2_pressure"));
    // The teacher's steps (chosen): a fifth of the span between the interfaces' thresholds, in
    // force -- the wiggle's variance A^2 / 2 spans lambda_low..lambda_high = 5..40 N^2 over about
    // 3..9 N, the grip spans psi_low..psi_high over 10..50 N. The number of trials follows from
    // these steps; it is not comparable with the paper's human teachers (Table 2).
    constexpr double kWiggleStep = 2.0, kGripStep = 10.0;
    constexpr int kMaxTrials = 20;
    double wiggle = 0, grip = 0;
    std::vector<KeyFigure> figures;
    int trials = 0;
    DrawingOutcome last;
    Matrix k;
    while (trials < kMaxTrials && !last.success) {
      ++trials;
      k = TaughtDrawingStiffness(teaching, wiggle, grip);
      last = DrawWith(drawing, k, "drawing_teaching");
      char note[200];
      std::snprintf(note, sizeof note,
                    "wiggle %.0f N, grip %.0f N -> K_P diagonal (%.0f, %.0f, %.0f) N/m; largest "
                    "force %.1f N; %s",
                    wiggle, grip, k(0), k(4), k(8), last.max_contact_force,
                    last.aborted ? "aborted" : (last.success ? "success" : "too far off the line"));
      figures.push_back({"trial " + std::to_string(trials) + ": std across the line",
                         last.deviation_std, "m", "", note});
      if (last.aborted) wiggle += kWiggleStep;
      if (!last.success && last.deviation_std >= kDrawingDeviationThreshold) grip += kGripStep;
    }
    figures.push_back({"trials until a successful one", static_cast<double>(trials), "1",
                       "PHRI 5.4 (2.2), GUI 11.0 (6.9) (human teachers)",
                       last.success ? "the simulated teacher's; its steps are chosen"
                                    : "no success within 20 trials",
                       "Table 2: teaching by wiggles and squeezes alone reaches a successful "
                       "drawing stiffness",
                       Verdict(last.success)});
    return figures;
  };
  return study;
}

}  // namespace

void RegisterDrawingDiagrams(DiagramRegistry* registry) {
  registry->Add(DrawingEntry());
  registry->AddStudy(StiffnessMapStudy());
  registry->AddStudy(TeachingStudy());
}

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterDrawingDiagrams);
