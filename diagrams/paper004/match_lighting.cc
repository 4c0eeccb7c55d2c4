#include "diagrams/paper004/match_lighting.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "blocks/control/joint_pd_controller.h"
#include "blocks/learning/gaussian_process_source.h"
#include "blocks/learning/perturbation_interface.h"
#include "blocks/math/gain.h"
#include "blocks/math/mux.h"
#include "blocks/sinks/signal_statistics.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/simulated_teacher.h"
#include "diagrams/paper004/lwr_impedance.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/robots/gravity_compensation.h"
#include "plants/robots/match_strike.h"
#include "plants/robots/rigid_body_tree_plant.h"

namespace handsim {

namespace {

constexpr int kElbow = 3;                    // lwr_joint_4
constexpr double kHighStiffness = 1000;      // [N*m/rad], section 5.2
constexpr double kLowElbowStiffness = 50;    // [N*m/rad], section 5.2
constexpr double kDampingRatio = 0.7;        // the LWR joint impedance's (see the header)
constexpr double kDemonstratedForce = 1.85;  // [N], the middle of [1, 2.7] N
constexpr double kGap = 0.02;                // [m], the head's start distance from the strip
constexpr double kStroke = 0.04;             // [m] along the strip
// The demonstration's phases [s]: hold, approach, strike, retract, hold.
constexpr double kApproachStart = 0.5, kStrikeStart = 2.0, kStrikeEnd = 3.5, kRetractEnd = 4.5,
                 kDuration = kMatchDuration;
constexpr double kSamplePeriod = 0.02;  // [s]: the recorded demonstration's rate
constexpr double kMatchStep = 5e-4;     // [s], rk4 (see MatchEntry)

// The match holder: 0.2 kg, its centre 0.04 m beyond the flange, the head 0.12 m beyond it. A
// rigid tool; its roll joint (a description needs one) is locked at 0.
const char* const kHolderUrdf = R"(<?xml version="1.0"?>
<robot name="match_holder">
  <link name="match_mount"/>
  <joint name="match_holder_roll" type="revolute">
    <parent link="match_mount"/>
    <child link="match_holder"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="match_holder">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="1.2e-4" iyy="1.2e-4" izz="1e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="match_head"/>
  <joint name="match_head_joint" type="fixed">
    <parent link="match_holder"/>
    <child link="match_head"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
  </joint>
</robot>)";

// A smooth step from 0 to 1 over [t0, t1] (half-cosine).
double Blend(double t, double t0, double t1) {
  if (t <= t0) return 0;
  if (t >= t1) return 1;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (t - t0) / (t1 - t0));
}

// Joint positions that put `link` at `target` [m], from `q` (damped least squares on the
// position, the redundancy pulled towards `rest`): the kinesthetic demonstration's pose.
Vector SolvePosition(const RobotModel& model, const std::string& link,
                     const Eigen::Vector3d& target, Vector q, const Vector& rest) {
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::Vector3d error = target - model.FramePose(q, link).topRightCorner<3, 1>();
    if (error.norm() < 1e-9) break;
    const Matrix J = model.FrameJacobian(q, link).topRows(3);
    const Matrix JJt = J * J.transpose() + 1e-6 * Matrix::Identity(3, 3);
    const Matrix pinv = J.transpose() * JJt.inverse();
    const Matrix null = Matrix::Identity(q.size(), q.size()) - pinv * J;
    q += pinv * error + 0.1 * null * (rest - q);
  }
  return q;
}

// Eq 17 over `times` [s], its hyperparameters of maximum likelihood, the search started at the
// data's mean square, a 0.3 s length scale and `noise_variance` [output unit^2].
std::shared_ptr<const learning::GaussianProcess> EncodeByGaussianProcess(
    const Eigen::VectorXd& times, const Eigen::MatrixXd& values, double noise_variance) {
  learning::GaussianProcessFitOptions fit;
  fit.initial.signal_variance = values.array().square().mean();
  fit.initial.length_scale = 0.3;
  fit.initial.noise_variance = noise_variance;
  const auto h = learning::FitGaussianProcessHyperparameters(times, values, fit);
  return std::make_shared<const learning::GaussianProcess>(times, values, h);
}

// Table 1's class of a logged run, from MatchStrike's flags at the end.
MatchOutcome LoggedMatchOutcome(const SignalLog& log) {
  return ClassifyMatch(FinalValue(LoggedSignal(log, "condition[1]")) > 0.5,
                       FinalValue(LoggedSignal(log, "condition[2]")) > 0.5);
}

MatchTask MakeMatchTask() {
  MatchTask task;
  const std::shared_ptr<const RobotModel> lwr = LwrModel();
  const RobotModel holder = RobotModel::FromUrdfString(kHolderUrdf, "match_holder");
  task.arm_and_tool = std::make_shared<const RobotModel>(
      lwr->WithMounted(holder, "lwr_flange")
          .WithJointsLocked({"match_holder_roll"}, Vector::Zero(1)));
  const RobotModel& model = *task.arm_and_tool;
  task.q0 = LwrStartPose();
  const Eigen::Vector3d head0 = model.FramePose(task.q0, "match_head").topRightCorner<3, 1>();
  // The strip faces the head across the gap, its normal against the elbow's motion of the head.
  const Eigen::Vector3d elbow_motion =
      model.FrameJacobian(task.q0, "match_head").block<3, 1>(0, kElbow).normalized();
  task.surface_normal = -elbow_motion;
  task.surface_point = head0 + kGap * elbow_motion;
  // The stroke: along the strip, in the plane of the elbow's motion and the vertical when it
  // can be (a box standing on a table), else along base x.
  Eigen::Vector3d along =
      Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(elbow_motion) * elbow_motion;
  if (along.norm() < 0.3)
    along = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(elbow_motion) * elbow_motion;
  task.stroke_direction = along.normalized();
  task.demonstrated_depth = kDemonstratedForce / MatchStrikeOptions{}.stiffness;
  task.strike_start = kStrikeStart;
  task.strike_end = kStrikeEnd;
  task.duration = kDuration;

  // The demonstration: the head from its start onto the strip (demonstrated_depth inside it),
  // along the stroke and back off, recorded every 20 ms.
  const int samples = static_cast<int>(std::lround(kDuration / kSamplePeriod)) + 1;
  Eigen::VectorXd times(samples);
  Eigen::MatrixXd q_demo(samples, model.num_joints());
  Vector q = task.q0;
  for (int k = 0; k < samples; ++k) {
    const double t = k * kSamplePeriod;
    const double in = (kGap + task.demonstrated_depth) *
                      (Blend(t, kApproachStart, kStrikeStart) - Blend(t, kStrikeEnd, kRetractEnd));
    const double stroke = kStroke * Blend(t, kStrikeStart, kStrikeEnd);
    const Eigen::Vector3d target = head0 + in * elbow_motion + stroke * task.stroke_direction;
    q = SolvePosition(model, "match_head", target, q, task.q0);
    times[k] = t;
    q_demo.row(k) = q.transpose();
  }
  task.reference = EncodeByGaussianProcess(times, q_demo, 1e-8);

  const Matrix M = model.MassMatrix(task.q0);
  task.damping_factor.resize(model.num_joints());
  for (int i = 0; i < model.num_joints(); ++i)
    task.damping_factor[i] = 2 * kDampingRatio * std::sqrt(M(i, i));
  return task;
}

struct ArmParts {
  RigidBodyTreePlant* plant;
  JointPdController* controller;
  GaussianProcessSource* reference;
};

// The arm with the holder under joint impedance following the demonstration's GP; the
// controller's stiffness input is left to the caller.
ArmParts AddArm(DiagramBuilder* b, const MatchTask& task, const std::string& wrench_frame) {
  RigidBodyTreeOptions o;
  o.frames = {"match_head"};
  o.wrench_frames = {wrench_frame};
  o.q0 = task.q0;
  auto* plant = b->AddNamedSystem<RigidBodyTreePlant>("lwr", task.arm_and_tool, o);
  auto* gravity = b->AddNamedSystem<GravityCompensation>("gravity_compensation", task.arm_and_tool);
  auto* reference = b->AddNamedSystem<GaussianProcessSource>("reference", task.reference, "rad");
  auto* controller = b->AddNamedSystem<JointPdController>(
      "controller", 7, JointDamping::kFromStiffness, task.damping_factor);
  b->Connect(*plant, "q", *gravity, "q");
  b->Connect(*plant, "q", *controller, "q");
  b->Connect(*plant, "qd", *controller, "qd");
  b->Connect(*reference, "y", *controller, "q_d");
  b->Connect(*reference, "ydot", *controller, "qd_d");
  b->Connect(*gravity, "torque", *controller, "feedforward");
  b->Connect(*controller, "torque", *plant, "torque");
  return {plant, controller, reference};
}

// The teacher's wiggle (chosen): 25 N at the forearm along its motion for the elbow, at 2 Hz (in
// the interface's 0.5-10 Hz band) through the striking phase: about 10 N*m at the elbow, which
// at 1000 N*m/rad moves it by 0.01 rad, enough for the interface below to give way.
constexpr double kWiggleForce = 25;         // [N]
constexpr double kWiggleFrequency = 2;      // [Hz]
const char* const kForearm = "lwr_link_7";  // the wrist, 0.39 m from the elbow
// The interface's variance at which a joint is fully soft (chosen): a wiggle of +-1 degree,
// lambda_high = (0.0175 rad)^2 / 2; k_min and k_max paper 004's 70 and 1000.
constexpr double kSoftVariance = 0.0175 * 0.0175 / 2;  // [rad^2]

std::unique_ptr<Diagram> BuildMatchTeaching(const MatchTask& task) {
  DiagramBuilder b;
  const ArmParts arm = AddArm(&b, task, kForearm);
  SimulatedTeacherOptions teach;
  teach.frequencies = Vector::Constant(1, kWiggleFrequency);
  teach.durations = Vector::Constant(1, task.strike_end - task.strike_start);
  teach.grip_forces = Vector::Zero(1);
  teach.amplitude = kWiggleForce;
  teach.direction = task.arm_and_tool->FrameJacobian(task.q0, kForearm).block<3, 1>(0, kElbow);
  teach.start_time = task.strike_start;
  auto* teacher = b.AddNamedSystem<SimulatedTeacher>("teacher", teach);
  PerturbationInterfaceOptions io;
  io.space = StiffnessSpace::kJoint;
  io.channels = 7;
  io.interaction_unit = "rad";
  io.lambda_high = kSoftVariance;
  auto* interface = b.AddNamedSystem<PerturbationInterface>("perturbation_interface", io);
  // The interaction: the joints' deviation from their reference, q_d - q.
  Matrix difference(7, 14);
  difference << Matrix::Identity(7, 7), -Matrix::Identity(7, 7);
  auto* deviation = b.AddNamedSystem<Gain>("deviation", difference);
  auto* both = b.AddNamedSystem<Mux>("reference_and_q", std::vector<int>{7, 7});
  b.Connect(arm.reference->get_output_port("y"), both->get_input_port("u0"));
  b.Connect(arm.plant->get_output_port("q"), both->get_input_port("u1"));
  b.Connect(both->get_output_port("y"), deviation->get_input_port(0));
  b.Connect(deviation->get_output_port(0), interface->get_input_port("interaction"));
  b.Connect(interface->get_output_port("stiffness"), arm.controller->get_input_port("kp"));
  b.Connect(teacher->get_output_port("wrench"),
            arm.plant->get_input_port(std::string("wrench_") + kForearm));
  b.ExportOutput(interface->get_output_port("stiffness"), "stiffness");
  b.ExportOutput(arm.plant->get_output_port("q"), "q");
  b.ExportOutput(arm.reference->get_output_port("y"), "q_d");
  b.ExportOutput(teacher->get_output_port("force"), "wiggle");
  return b.Build("match_teaching");
}

}  // namespace

std::shared_ptr<const learning::GaussianProcess> TaughtElbowStiffness() {
  static const std::shared_ptr<const learning::GaussianProcess> gp = [] {
    const MatchTask& task = TheMatchTask();
    auto diagram = BuildMatchTeaching(task);
    SimulatorConfig config;
    config.integrator = "rk4";
    config.fixed_step = kMatchStep;
    Simulator simulator(*diagram, nullptr, config);
    const OutputPort& stiffness = diagram->get_output_port("stiffness");
    const int samples = static_cast<int>(std::lround(task.duration / kSamplePeriod)) + 1;
    Eigen::VectorXd times(samples);
    Eigen::MatrixXd elbow(samples, 1);
    for (int k = 0; k < samples; ++k) {
      times[k] = k * kSamplePeriod;
      simulator.AdvanceTo(times[k]);
      elbow(k, 0) = stiffness.Eval(simulator.get_context())[kElbow];
    }
    return EncodeByGaussianProcess(times, elbow, 1.0);
  }();
  return gp;
}

std::unique_ptr<Diagram> BuildMatchLighting(MatchStiffness regime) {
  const MatchTask& task = TheMatchTask();
  DiagramBuilder b;
  const ArmParts arm = AddArm(&b, task, "match_head");
  MatchStrikeOptions m;
  m.surface_point = task.surface_point;
  m.surface_normal = task.surface_normal;
  auto* match = b.AddNamedSystem<MatchStrike>("match", m);
  Matrix linear(3, 6);
  linear << Matrix::Identity(3, 3), Matrix::Zero(3, 3);
  auto* head_velocity = b.AddNamedSystem<Gain>("head_velocity", linear);
  b.Connect(arm.plant->get_output_port("match_head_position"),
            match->get_input_port("head_position"));
  b.Connect(arm.plant->get_output_port("match_head_velocity"), head_velocity->get_input_port(0));
  b.Connect(head_velocity->get_output_port(0), match->get_input_port("head_velocity"));
  // The strip's force on the head, with no moment about it.
  auto* wrench = b.AddNamedSystem<Mux>("head_wrench", std::vector<int>{3, 3});
  auto* no_moment = b.AddNamedSystem<Constant>("no_moment", Vector::Zero(3), "N*m");
  b.Connect(match->get_output_port("force"), wrench->get_input_port("u0"));
  b.Connect(no_moment->get_output_port("y"), wrench->get_input_port("u1"));
  b.Connect(wrench->get_output_port("y"), arm.plant->get_input_port("wrench_match_head"));

  const OutputPort* stiffness = nullptr;
  if (regime == MatchStiffness::kLearned) {
    auto* profile = b.AddNamedSystem<GaussianProcessSource>("elbow_stiffness",
                                                            TaughtElbowStiffness(), "N*m/rad");
    auto* before = b.AddNamedSystem<Constant>("stiffness_before",
                                              Vector::Constant(kElbow, kHighStiffness), "N*m/rad");
    auto* after = b.AddNamedSystem<Constant>(
        "stiffness_after", Vector::Constant(6 - kElbow, kHighStiffness), "N*m/rad");
    auto* all = b.AddNamedSystem<Mux>("stiffness", std::vector<int>{kElbow, 1, 6 - kElbow});
    b.Connect(before->get_output_port("y"), all->get_input_port("u0"));
    b.Connect(profile->get_output_port("y"), all->get_input_port("u1"));
    b.Connect(after->get_output_port("y"), all->get_input_port("u2"));
    stiffness = &all->get_output_port("y");
  } else {
    Vector k = Vector::Constant(7, kHighStiffness);
    if (regime == MatchStiffness::kConstantLowElbow) k[kElbow] = kLowElbowStiffness;
    stiffness = &b.AddNamedSystem<Constant>("stiffness", k, "N*m/rad")->get_output_port("y");
  }
  b.Connect(*stiffness, arm.controller->get_input_port("kp"));
  b.ExportOutput(*stiffness, "stiffness");
  b.ExportOutput(arm.plant->get_output_port("q"), "q");
  b.ExportOutput(arm.reference->get_output_port("y"), "q_d");
  b.ExportOutput(arm.plant->get_output_port("match_head_position"), "head_position");
  b.ExportOutput(match->get_output_port("normal_force"), "normal_force");
  b.ExportOutput(match->get_output_port("condition"), "condition");
  return b.Build("match_lighting");
}

const char* MatchStiffnessName(MatchStiffness regime) {
  switch (regime) {
    case MatchStiffness::kConstantHigh:
      return "const. high stiff.";
    case MatchStiffness::kConstantLowElbow:
      return "const. low stiff.";
    case MatchStiffness::kLearned:
      return "learned var. stiff.";
  }
  return "?";
}

const MatchTask& TheMatchTask() {
  static const MatchTask task = MakeMatchTask();
  return task;
}

}  // namespace handsim

namespace handsim {
namespace {

constexpr int kTrialsPerRegime = 100;    // Table 1 had 20; more for a usable interval
constexpr double kBoxOffsetStd = 0.002;  // [m] along the strip's normal
constexpr double kBreakForceCv = 0.16;   // [1], wood's bending strength (header)

// The 95 % Wilson score interval of a rate of `k` successes in `n` trials.
std::pair<double, double> WilsonInterval(int k, int n) {
  const double z = 1.96, p = static_cast<double>(k) / n, z2 = z * z / n;
  const double centre = (p + z2 / 2) / (1 + z2);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / (1 + z2);
  return {centre - half, centre + half};
}

DiagramEntry MatchEntry(const std::string& name, MatchStiffness regime) {
  DiagramEntry e;
  e.name = name;
  e.paper = "004";
  e.description = std::string(
                      "section 5.2: the LWR strikes a match along the box's strip in joint "
                      "space, the reference a GP of one demonstration; ") +
                  MatchStiffnessName(regime) + " (Table 1)";
  e.duration = kMatchDuration;
  // rk4 at 0.5 ms: at 1 ms the fastest wrist mode at 1000 N*m/rad (the small roll inertia of
  // joint 7 with the holder) leaves rk4's stability region, and the head chatters along the strip
  // (distance struck 135 mm for a 40 mm stroke); at 0.5 ms it agrees with 0.25 ms and with
  // cvode-bdf to 1e-6 m.
  e.simulator.integrator = "rk4";
  e.simulator.fixed_step = kMatchStep;
  e.log_period = 5e-3;
  e.build = [regime] { return BuildMatchLighting(regime); };
  e.units = {{"stiffness", "N*m/rad"}, {"q", "rad"},          {"q_d", "rad"},
             {"head_position", "m"},   {"normal_force", "N"}, {"condition", "1"}};
  e.figures = {{"normal_force", "the strip's normal force on the match", {"normal_force"}, "N"},
               {"elbow_stiffness", "the elbow's stiffness (Fig 8)", {"stiffness[3]"}, "N*m/rad"}};
  e.key_figures = [](const SignalLog& log) {
    const MatchOutcome outcome = LoggedMatchOutcome(log);
    const double peak = MaxValue(LoggedSignal(log, "normal_force"));
    return std::vector<KeyFigure>{
        {"outcome (" + std::string(MatchOutcomeName(outcome)) + ")", static_cast<double>(outcome),
         "1", "", "0 not lit, 1 lit, 2 broke, 3 broke and was lit"},
        {"peak normal force", peak, "N", "", "breaks above 2.7 N, lights from 1 N over 15 mm"},
        {"distance struck at >= 1 N", FinalValue(LoggedSignal(log, "condition[0]")), "m", "",
         "lit from 0.015 m"}};
  };
  return e;
}

void RegisterMatchLighting(DiagramRegistry* registry) {
  registry->Add(MatchEntry("match_lighting_high", MatchStiffness::kConstantHigh));
  registry->Add(MatchEntry("match_lighting_low", MatchStiffness::kConstantLowElbow));
  registry->Add(MatchEntry("match_lighting_learned", MatchStiffness::kLearned));
  {
    DiagramEntry e;
    e.name = "match_teaching";
    e.paper = "004";
    e.description =
        "section 5.2, Fig 8: teaching the elbow's stiffness -- the LWR follows the demonstrated "
        "reference at 1000 N*m/rad without a match while the teacher wiggles the elbow through "
        "the striking phase; the joint-space perturbation interface lowers its stiffness";
    e.duration = kMatchDuration;
    e.simulator.integrator = "rk4";
    e.simulator.fixed_step = kMatchStep;
    e.log_period = 5e-3;
    e.build = [] { return BuildMatchTeaching(TheMatchTask()); };
    e.units = {{"stiffness", "N*m/rad"}, {"q", "rad"}, {"q_d", "rad"}, {"wiggle", "N"}};
    e.figures = {
        {"elbow_stiffness", "the elbow's taught stiffness (Fig 8)", {"stiffness[3]"}, "N*m/rad"}};
    registry->Add(e);
  }

  StudyEntry table;
  table.name = "match_lighting_table1";
  table.paper = "004";
  table.description =
      "Table 1 as a seeded Monte Carlo: 100 trials per stiffness regime, the strip off by N(0, 2 "
      "mm) along its normal and the match's breaking force N(2.7 N, 16 %) per trial; the outcome "
      "classes and the success rate (lit, not broken) with its 95 % Wilson interval";
  table.run = [] {
    std::vector<KeyFigure> k;
    const struct {
      const char* diagram;
      MatchStiffness regime;
      int paper[4];  // broke, broke and was lit, not lit, lit (of 20)
    } regimes[] = {{"match_lighting_high", MatchStiffness::kConstantHigh, {4, 11, 2, 3}},
                   {"match_lighting_low", MatchStiffness::kConstantLowElbow, {1, 3, 14, 3}},
                   {"match_lighting_learned", MatchStiffness::kLearned, {0, 2, 1, 17}}};
    double rate[3] = {0, 0, 0};
    std::pair<double, double> interval[3];
    for (int r = 0; r < 3; ++r) {
      const PreparedDiagram prepared(BuiltinDiagrams().Find(regimes[r].diagram));
      std::mt19937_64 random(2026);  // the same trials for every regime
      std::normal_distribution<double> offset(0, kBoxOffsetStd), strength(2.7, 2.7 * kBreakForceCv);
      int count[4] = {0, 0, 0, 0};  // by MatchOutcome
      for (int trial = 0; trial < kTrialsPerRegime; ++trial) {
        const double box_offset = offset(random);
        const double break_force = std::max(0.5, strength(random));
        RunRequest request = prepared.DefaultRequest();
        request.parameters = {{"match.surface_offset", Matrix::Constant(1, 1, box_offset)},
                              {"match.break_force", Matrix::Constant(1, 1, break_force)}};
        const RunResult result = prepared.Run(request);
        if (!result.ok)
          throw SimulationError(std::string(regimes[r].diagram) + ": " + result.error);
        ++count[static_cast<int>(LoggedMatchOutcome(result.log))];
      }
      const std::string label = MatchStiffnessName(regimes[r].regime);
      const int broke = count[static_cast<int>(MatchOutcome::kBroke)];
      const int broke_lit = count[static_cast<int>(MatchOutcome::kBrokeAndLit)];
      const int not_lit = count[static_cast<int>(MatchOutcome::kNotLit)];
      const int lit = count[static_cast<int>(MatchOutcome::kLit)];
      k.push_back({label + ": broke", 100.0 * broke / kTrialsPerRegime, "%",
                   std::to_string(regimes[r].paper[0] * 5) + " %", ""});
      k.push_back({label + ": broke and was lit", 100.0 * broke_lit / kTrialsPerRegime, "%",
                   std::to_string(regimes[r].paper[1] * 5) + " %", ""});
      k.push_back({label + ": not lit", 100.0 * not_lit / kTrialsPerRegime, "%",
                   std::to_string(regimes[r].paper[2] * 5) + " %", ""});
      if (regimes[r].regime == MatchStiffness::kConstantHigh)
        k.push_back({label + ": broke (with or without light)",
                     100.0 * (broke + broke_lit) / kTrialsPerRegime, "%", "75 %",
                     "the most common outcome when above 50 %",
                     "Section 5.2: with constant high stiffness the most common outcome is that "
                     "contact is made but the match breaks",
                     Verdict(broke + broke_lit > kTrialsPerRegime / 2)});
      if (regimes[r].regime == MatchStiffness::kConstantLowElbow)
        k.push_back({label + ": not lit", 100.0 * not_lit / kTrialsPerRegime, "%", "70 %",
                     "the most common outcome when above 50 %",
                     "Section 5.2: with constant low elbow stiffness the most common outcome is "
                     "that the match is not lit",
                     Verdict(not_lit > kTrialsPerRegime / 2)});
      rate[r] = static_cast<double>(lit) / kTrialsPerRegime;
      interval[r] = WilsonInterval(lit, kTrialsPerRegime);
      k.push_back(
          {label + ": lit (rate of success)", 100.0 * rate[r], "%",
           std::to_string(regimes[r].paper[3] * 5) + " %",
           "95 % interval " +
               std::to_string(static_cast<int>(std::lround(100 * interval[r].first))) + "-" +
               std::to_string(static_cast<int>(std::lround(100 * interval[r].second))) + " %"});
    }
    // The claim: the learned profile succeeds significantly more often than either constant.
    const bool better =
        interval[2].first > interval[0].second && interval[2].first > interval[1].second;
    k.push_back(
        {"learned minus the better constant regime, rate of success",
         100.0 * (rate[2] - std::max(rate[0], rate[1])), "%", "70 %",
         "significant when the 95 % intervals do not overlap",
         "Section 5.2 / Table 1: the learned varying stiffness lights the match significantly "
         "more often than constant high or constant low elbow stiffness",
         Verdict(better)});
    return k;
  };
  registry->AddStudy(table);
}

}  // namespace

void RegisterMatchLightingDiagrams(DiagramRegistry* registry) { RegisterMatchLighting(registry); }

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterMatchLightingDiagrams);
