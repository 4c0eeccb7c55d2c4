// Paper 000's active stiffness control system (section 1 end, Fig 3; section 4, Fig 7-8) as a
// runnable diagram: signal generator -> "indeg" amplifier -> torque and angle commands for the
// nine joints (three fingers x three joints), each a FingerJointServo driving a FingerMotor, with
// the StiffnessSubsystem in the loop (its joint stiffnesses are the servos' K_theta), the "dGama"
// test data added to the torque commands (eq 16), and seeded random torque perturbations on the
// motors whose sensed response is fed back through the servos.
//
// The dGama table is made when the diagram is built, as the paper's "Strateg" module does
// beforehand: GenerateTestData moves the bolt to the default hole at polar (2 cm, pi/6) from its
// start, and each row's contact wrench is mapped to joint torques by eq 13-14 with the grasp
// stiffness of the strategy step that row belongs to (see MakeTestData).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "blocks/assembly/indeg_amplifier.h"
#include "blocks/assembly/test_data_generator.h"
#include "blocks/discrete/zero_order_hold.h"
#include "blocks/math/demux.h"
#include "blocks/math/gain.h"
#include "blocks/math/mux.h"
#include "blocks/math/sum.h"
#include "blocks/sinks/signal_statistics.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/dgama_source.h"
#include "blocks/sources/signal_generator.h"
#include "blocks/stiffness/grasp_stiffness.h"
#include "blocks/stiffness/stiffness_subsystem.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/diagram_builder.h"
#include "plants/assembly/finger_motor.h"
#include "plants/assembly/three_finger_hand.h"

namespace handsim {

namespace {

constexpr int kFingers = 3;
constexpr int kJointsPerFinger = 3;
constexpr int kJoints = kFingers * kJointsPerFinger;

// The hole of Fig 6, relative to the bolt's start: polar (2 cm, pi/6) (the paper's "r = 2" has no
// unit; 2 cm as in bolt_insertion).
constexpr double kHoleDistance = 0.02;                 // [m]
constexpr double kHoleBearing = std::numbers::pi / 6;  // [rad]

// The generator's closing command: a step of kClosingAngleDeg degrees at t = 0 (so the commands
// are constant and the motors answer with their step response from rest).
constexpr double kClosingAngleDeg = 10.0;
// How the closing angle is shared by each finger's joints (abduction, then the two flexions).
constexpr double kAngleGains[kJointsPerFinger] = {0.0, 1.0, 0.5};
// The imposed grasp load F_0 of eq 15: each fingertip squeezes the bolt with this normal force.
// Chosen small: the fingers here hold no object, so the grip torques Gamma_0 turn into free joint
// deflections Gamma_0 / K_theta, and the softest joints of the inverse model are at its lower
// bound (0.05 N*m/rad).
constexpr double kGripForce = 1.0;  // [N]

// Perturbations: zero-mean Gaussian torques on each motor, held for kPerturbationPeriod. They are
// latched by a zero-order hold half a period after each new sample: a jump of the torque is then a
// discrete state change, at which the integrator restarts, rather than a discontinuity inside an
// integrator step (which cvode-bdf at atol 1e-9 can fail to step over).
constexpr double kPerturbationStd = 0.01;           // [N*m]
constexpr double kPerturbationPeriod = 0.02;        // [s]
constexpr std::uint64_t kPerturbationSeed = 20260;  // joint j uses seed + j

constexpr double kLogPeriod = 5e-3;  // [s]
// The test data lasts 7.9 s (791 rows of 10 ms); the run goes on a little longer so that the
// last row's torques are seen to settle. A constant, so that listing the registry builds nothing;
// the test checks that it covers the table.
constexpr double kDuration = 8.5;  // [s]

std::string JointName(int joint) {
  return std::to_string(joint / kJointsPerFinger + 1) + "_" +
         std::to_string(joint % kJointsPerFinger + 1);
}

// The strategy step as a schedule: step = steps[k] for the last k (in listed order) whose
// times[k] <= t, and steps[0] before every listed time. Both are parameters, so a run may
// switch the stiffness at other times without rebuilding the diagram.
class StrategyStepSchedule final : public LeafSystem {
 public:
  StrategyStepSchedule(const Vector& times, const Vector& steps) {
    if (times.size() < 1 || times.size() != steps.size())
      throw DiagramError("StrategyStepSchedule: times and steps must have the same size >= 1");
    times_ = DeclareNumericParameter(
        {"times", times, "s", 0, kInfinity, "from when each listed step applies"});
    steps_ = DeclareNumericParameter(
        {"steps", steps, "1", 1, 3, "strategy step (1, 2, 3) applied from the matching time"});
    DeclareVectorOutputPort("step", 1, &StrategyStepSchedule::Calc, DependsOn::NoInputs());
  }

 private:
  void Calc(const Context& context, VectorView y) const {
    const ConstVectorView times = context.get_numeric_parameter(times_);
    const ConstVectorView steps = context.get_numeric_parameter(steps_);
    double step = steps[0];
    for (Eigen::Index k = 0; k < times.size(); ++k)
      if (times[k] <= context.get_time()) step = steps[k];
    y[0] = step;
  }
  ParameterIndex times_, steps_;
};

// The test data played into the diagram.
struct StiffnessControlTestData {
  TimeTable dgama;        // dGama_1 .. dGama_9 [N*m]
  TimeTable grip;         // grip_force_variation_1 .. 3 [N]
  Vector schedule_times;  // the strategy steps the rows were computed with, compressed
  Vector schedule_steps;
  double end_time = 0;  // [s]
};

// The strategy step a test-data row belongs to: 3 while penetrating or rotating; on the surface
// 1 while moving along y, 2 along x (section 2: step 1 moves along Oy, step 2 along Ox), and the
// previous step while the bolt stands still.
int RowStep(const assembly::TestDataTable& t, int row, int previous) {
  const int phase = t.phase[row];
  if (phase == static_cast<int>(assembly::TestDataPhase::kRotating) ||
      phase == static_cast<int>(assembly::TestDataPhase::kPenetrating))
    return 3;
  if (row == 0) return previous;
  const double dx = std::abs(t.x[row] - t.x[row - 1]), dy = std::abs(t.y[row] - t.y[row - 1]);
  if (dx == 0 && dy == 0) return previous;
  return dy >= dx ? 1 : 2;
}

// Eq 13-14 for one strategy step as two linear maps of the external wrench on the bolt (about
// the object frame C's origin, in C): contact-load variations dF (h = 9) and joint-torque
// variations dGamma (m = 9), with the joint stiffnesses the inverse model gives for that step.
struct StepMaps {
  Eigen::MatrixXd contact_force;  // 9 x 6
  Eigen::MatrixXd joint_torque;   // 9 x 6
};

StepMaps MakeStepMaps(const StiffnessSubsystem& stiffness, int step) {
  const stiffness::HandStiffnessModel& hand = stiffness.model();
  const stiffness::GraspStiffnessBreakdown b =
      stiffness::EvaluateGraspStiffness(hand, stiffness.solution(step).joint_stiffness);
  StepMaps maps{Eigen::MatrixXd(hand.num_transmitted(), 6), Eigen::MatrixXd(hand.num_joints(), 6)};
  for (int c = 0; c < 6; ++c) {
    const stiffness::Vector6d unit = stiffness::Vector6d::Unit(c);
    // Eq 13 with the realised K_C = G^T K_P G, so that G^T dF = F_ext holds exactly.
    const Eigen::VectorXd df = stiffness::ContactForceVariation(b.contact_stiffness, b.grasp_matrix,
                                                                b.grasp_stiffness, unit);
    maps.contact_force.col(c) = df;
    maps.joint_torque.col(c) = stiffness::JointTorqueVariation(hand, df);  // eq 14
  }
  return maps;
}

// The test data: GenerateTestData from the bolt's start (the hole at kHoleDistance, kHoleBearing
// from it) with a force_to_torque map of [I_6; 0], which makes its dGama rows the contact wrench
// itself (surface frame, on the bolt, at its tip); each wrench is then moved to the object frame
// C and mapped by eq 13-14 with the matrices of its row's strategy step.
//
// Surface frame (EnvironmentContactForce): z the outward normal, towards the hand. Object frame C
// (ThreeFingerBoltGrasp): z along the bolt axis towards its tip, i.e. into the surface. C is the
// surface frame turned by pi about x: R = diag(1, -1, -1), and the tip lies at (0, 0, offset) in
// C, offset = the StiffnessSubsystem's compliance_centre_offset (its bolt tip).
StiffnessControlTestData MakeTestData(const StiffnessSubsystem& stiffness) {
  assembly::TestDataOptions options;
  // The keys start 1 rad from the grooves, as in bolt_insertion, so the rotation phase is played.
  options.contact.groove_angle = 1.0;
  options.rotation_step = 5e-3;  // [rad] per 10 ms row: the 1 rad turn takes 2 s of table
  options.force_to_torque = Eigen::MatrixXd::Zero(9, 6);
  options.force_to_torque.topRows<6>().setIdentity();
  const Eigen::Vector2d start(-kHoleDistance * std::cos(kHoleBearing),
                              -kHoleDistance * std::sin(kHoleBearing));
  const assembly::TestDataTable table = assembly::GenerateTestData(options, start);

  const StepMaps maps[3] = {MakeStepMaps(stiffness, 1), MakeStepMaps(stiffness, 2),
                            MakeStepMaps(stiffness, 3)};
  const Eigen::Matrix3d surface_to_c = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Vector3d tip(0, 0, stiffness.settings().compliance_centre_offset);

  const int rows = table.rows();
  StiffnessControlTestData data;
  data.dgama.time.resize(rows);
  data.dgama.values.resize(rows, kJoints);
  data.grip.time.resize(rows);
  data.grip.values.resize(rows, kFingers);
  for (int j = 0; j < kJoints; ++j) data.dgama.names.push_back("dGama_" + std::to_string(j + 1));
  for (int i = 0; i < kFingers; ++i)
    data.grip.names.push_back("grip_force_variation_" + std::to_string(i + 1));
  std::vector<double> times, steps;
  int step = 1;
  for (int r = 0; r < rows; ++r) {
    step = RowStep(table, r, step);
    if (steps.empty() || steps.back() != step) {
      times.push_back(table.t[r]);
      steps.push_back(step);
    }
    const Eigen::Vector3d force = surface_to_c * table.dgama[r].head<3>();
    stiffness::Vector6d wrench;  // the surface's wrench has no moment about the tip
    wrench << force, tip.cross(force);
    const StepMaps& m = maps[step - 1];
    data.dgama.time[r] = data.grip.time[r] = table.t[r];
    // The motors' torque variations: a motor holding the load variation dF (the bolt's on the
    // fingertips) applies -J^T H^T dF (tau = J^T f for the force f = -dF the fingertip applies;
    // eq 14 in the paper's sense, where dF is the fingers' force on the object).
    data.dgama.values.row(r) = -(m.joint_torque * wrench).transpose();
    // The contact loads are the object's on the fingertips in D_i (a, b, c), c the inward
    // normal: the grip force is -F_c, so its variation is -dF_c.
    const Eigen::VectorXd df = m.contact_force * wrench;
    for (int i = 0; i < kFingers; ++i) data.grip.values(r, i) = -df[3 * i + 2];
  }
  data.schedule_times =
      Eigen::Map<const Vector>(times.data(), static_cast<Eigen::Index>(times.size()));
  data.schedule_steps =
      Eigen::Map<const Vector>(steps.data(), static_cast<Eigen::Index>(steps.size()));
  data.end_time = rows > 0 ? table.t.back() : 0.0;
  return data;
}

std::unique_ptr<Diagram> BuildStiffnessControl(bool with_perturbation) {
  DiagramBuilder b;
  auto* stiffness =
      b.AddNamedSystem<StiffnessSubsystem>("stiffness", assembly::ThreeFingerBoltGrasp());
  const StiffnessControlTestData data = MakeTestData(*stiffness);
  auto* schedule =
      b.AddNamedSystem<StrategyStepSchedule>("schedule", data.schedule_times, data.schedule_steps);

  SignalGeneratorOptions step_options;
  step_options.amplitude = kClosingAngleDeg;
  step_options.step_time = 0.0;
  auto* generator =
      b.AddNamedSystem<SignalGenerator>("generator", Waveform::kStep, step_options, "deg");

  // Amplifier: angle_j = angle_gain_j u; torque_j = torque_gain_j u with torque_gain = Gamma_0 / u
  // at the step's value, so the torque commands reach the grasp torques Gamma_0 of eq 16 when the
  // hand has closed: the motor torques that hold the imposed grip F_0 (the bolt's loads on the
  // fingertips, -kGripForce along each inward normal c), i.e. squeeze the bolt.
  const stiffness::HandStiffnessModel& hand = stiffness->model();
  Eigen::VectorXd grip_loads = Eigen::VectorXd::Zero(hand.num_transmitted());
  for (int i = 0; i < kFingers; ++i) grip_loads[3 * i + 2] = -kGripForce;  // object on fingertip
  const Eigen::VectorXd gamma0 = stiffness::GraspJointTorques(hand, grip_loads);
  const double u = kClosingAngleDeg * std::numbers::pi / 180;
  assembly::IndegAmplifierOptions amp;
  amp.channels = kJoints;
  amp.signal_in_degrees = true;
  // Eq 16: the motors' Gamma_0 = J^T H^T (-F_0), tau = J^T f for the force f = -F_0 on the bolt.
  amp.torque_gain = -gamma0 / u;
  amp.angle_gain.resize(kJoints);
  for (int j = 0; j < kJoints; ++j) amp.angle_gain[j] = kAngleGains[j % kJointsPerFinger];
  auto* amplifier = b.AddNamedSystem<assembly::IndegAmplifier>("amplifier", amp);

  auto* dgama = b.AddNamedSystem<DGamaSource>("dgama", data.dgama);
  // K = 1 plays the test data, 0 turns it off.
  auto* dgama_scale = b.AddNamedSystem<Gain>("dgama_scale", 1.0, kJoints);
  auto* torque_sum = b.AddNamedSystem<Sum>("torque_command", "++", kJoints);  // eq 16
  auto* grip =
      b.AddNamedSystem<DGamaSource>("grip_force_variation", data.grip, std::vector<std::string>{},
                                    DGamaSourceOptions{TableInterpolation::kLinear, "N"});
  const std::vector<int> ones(kJoints, 1);
  auto* torque_split = b.AddNamedSystem<Demux>("torque_split", ones);
  auto* angle_split = b.AddNamedSystem<Demux>("angle_split", ones);
  auto* stiffness_split = b.AddNamedSystem<Demux>("stiffness_split", ones);
  auto* dgama_split = b.AddNamedSystem<Demux>("dgama_split", ones);
  auto* grip_split = b.AddNamedSystem<Demux>("grip_split", std::vector<int>(kFingers, 1));

  b.Connect(*schedule, "step", *stiffness, "step");
  b.Connect(*generator, "y", *amplifier, "signal");
  b.Connect(*dgama, "dGama", *dgama_scale, "u");
  b.Connect(amplifier->get_output_port("torque"), torque_sum->get_input_port("u0"));
  b.Connect(dgama_scale->get_output_port("y"), torque_sum->get_input_port("u1"));
  b.Connect(*torque_sum, "y", *torque_split, "u");
  b.Connect(*amplifier, "angle", *angle_split, "u");
  b.Connect(*stiffness, "joint_stiffness", *stiffness_split, "u");
  b.Connect(*dgama_scale, "y", *dgama_split, "u");
  b.Connect(*grip, "dGama", *grip_split, "u");

  // The hand: joint angle = open pose + motor angle, the open pose chosen so that the closing
  // command (angle_gain_j u) ends exactly in the grasp configuration of ThreeFingerBoltGrasp
  // (fingertips on the bolt); the kinematics turn the motors' angles into fingertip positions.
  auto* joint_mux = b.AddNamedSystem<Mux>("joint_angles", ones);
  Vector open_pose(kJoints);
  const assembly::HandJointVector grasp_pose =
      assembly::ThreeFingerHandKinematics::GraspJointAngles();
  for (int j = 0; j < kJoints; ++j) open_pose[j] = grasp_pose[j] - amp.angle_gain[j] * u;
  auto* open = b.AddNamedSystem<Constant>("open_pose", open_pose, "rad");
  auto* pose = b.AddNamedSystem<Sum>("hand_pose", "++", kJoints);
  auto* hand_plant = b.AddNamedSystem<assembly::ThreeFingerHand>("hand");
  auto* tip_split = b.AddNamedSystem<Demux>("fingertip_split", ones);
  b.Connect(*open, "y", *pose, "u0");
  b.Connect(*joint_mux, "y", *pose, "u1");
  b.Connect(*pose, "y", *hand_plant, "joint_angles");
  b.Connect(*hand_plant, "fingertip_positions", *tip_split, "u");
  for (int a = 0; a < 3; ++a)
    b.ExportOutput(tip_split->get_output_port("y" + std::to_string(a)),
                   std::string("finger1.fingertip_") + "xyz"[a]);

  auto* perturbation_mux = b.AddNamedSystem<Mux>("perturbation_mux", ones);
  auto* perturbation_hold = b.AddNamedSystem<ZeroOrderHold>(
      "perturbation_hold", kPerturbationPeriod, kJoints, kPerturbationPeriod / 2);
  auto* perturbation_split = b.AddNamedSystem<Demux>("perturbation_split", ones);
  b.Connect(*perturbation_mux, "y", *perturbation_hold, "u");
  b.Connect(*perturbation_hold, "y", *perturbation_split, "u");

  for (int j = 0; j < kJoints; ++j) {
    const std::string name = JointName(j), y = "y" + std::to_string(j);
    auto* servo = b.AddNamedSystem<assembly::FingerJointServo>("servo_" + name);
    auto* motor = b.AddNamedSystem<assembly::FingerMotor>("motor_" + name);
    SignalGeneratorOptions noise;
    noise.amplitude = with_perturbation ? kPerturbationStd : 0.0;  // 0 = off
    noise.sample_period = kPerturbationPeriod;
    noise.seed = kPerturbationSeed + static_cast<std::uint64_t>(j);
    auto* perturbation =
        b.AddNamedSystem<SignalGenerator>("perturbation_" + name, Waveform::kRandom, noise, "N*m");
    b.Connect(*angle_split, y, *servo, "angle_command");
    b.Connect(*torque_split, y, *servo, "torque_command");
    b.Connect(*stiffness_split, y, *servo, "stiffness");
    b.Connect(*servo, "voltage", *motor, "voltage");
    // The perturbation acts on the motor; its sensed angle and speed close the servo loop.
    b.Connect(perturbation->get_output_port("y"),
              perturbation_mux->get_input_port("u" + y.substr(1)));
    b.Connect(*perturbation_split, y, *motor, "external_torque");
    b.Connect(*motor, "angle", *servo, "angle");
    b.Connect(*motor, "speed", *servo, "speed");
    b.Connect(motor->get_output_port("angle"), joint_mux->get_input_port("u" + y.substr(1)));
    if (j < kJointsPerFinger) {
      const std::string k = std::to_string(j + 1);
      b.ExportOutput(motor->get_output_port("angle"), "finger1.angle_" + k);
      b.ExportOutput(motor->get_output_port("torque"), "finger1.torque_" + k);
      b.ExportOutput(angle_split->get_output_port(y), "finger1.angle_command_" + k);
      b.ExportOutput(torque_split->get_output_port(y), "finger1.torque_command_" + k);
      b.ExportOutput(stiffness_split->get_output_port(y), "finger1.stiffness_" + k);
    }
  }
  for (int j = 0; j < kJoints; ++j)
    b.ExportOutput(dgama_split->get_output_port("y" + std::to_string(j)),
                   "dGama_" + std::to_string(j + 1));
  for (int i = 0; i < kFingers; ++i)
    b.ExportOutput(grip_split->get_output_port("y" + std::to_string(i)),
                   "grip_force_variation_" + std::to_string(i + 1));
  b.ExportOutput(schedule->get_output_port("step"), "step");
  return b.Build(with_perturbation ? "assembly_stiffness_control"
                                   : "assembly_stiffness_control_no_perturbation");
}

std::vector<KeyFigure> EntryKeyFigures(const SignalLog& log) {
  std::vector<KeyFigure> k;
  for (int j = 1; j <= kJointsPerFinger; ++j) {
    const std::string s = std::to_string(j);
    k.push_back({"finger 1 joint " + s + ": RMS angle - angle command",
                 Rms(LoggedDifference(log, "finger1.angle_" + s, "finger1.angle_command_" + s)),
                 "rad", "",
                 "the deflection of the joint spring under its torque command and dGama"});
    k.push_back({"finger 1 joint " + s + ": peak |motor torque|",
                 MaxAbsValue(LoggedSignal(log, "finger1.torque_" + s)), "N*m", "",
                 "Fig 8 (couple)"});
  }
  double grip = 0;
  for (int i = 1; i <= kFingers; ++i)
    grip =
        std::max(grip, MaxAbsValue(LoggedSignal(log, "grip_force_variation_" + std::to_string(i))));
  k.push_back({"peak |grip force variation|", grip, "N", "",
               "Fig 7: eq 13 from the test data's contact force"});
  return k;
}

void AddEntry(DiagramRegistry* registry, bool with_perturbation, double duration) {
  DiagramEntry e;
  e.name = with_perturbation ? "assembly_stiffness_control"
                             : "assembly_stiffness_control_no_perturbation";
  e.description = with_perturbation
                      ? "paper 000 Fig 3/8: active stiffness control of the three-finger hand "
                        "playing the dGama test data, with random motor perturbations"
                      : "paper 000 Fig 3/8: active stiffness control of the three-finger hand "
                        "playing the dGama test data, without perturbations";
  e.paper = "000";
  e.duration = duration;
  e.log_period = kLogPeriod;
  e.simulator.integrator = "cvode-bdf";
  e.simulator.rtol = 1e-6;
  e.simulator.atol = 1e-9;
  e.build = [with_perturbation] { return BuildStiffnessControl(with_perturbation); };
  for (int j = 1; j <= kJointsPerFinger; ++j) {
    const std::string s = std::to_string(j);
    e.units["finger1.angle_" + s] = "rad";
    e.units["finger1.angle_command_" + s] = "rad";
    e.units["finger1.torque_" + s] = "N*m";
    e.units["finger1.torque_command_" + s] = "N*m";
    e.units["finger1.stiffness_" + s] = "N*m/rad";
  }
  for (int j = 1; j <= kJoints; ++j) e.units["dGama_" + std::to_string(j)] = "N*m";
  for (int i = 1; i <= kFingers; ++i) e.units["grip_force_variation_" + std::to_string(i)] = "N";
  e.units["step"] = "1";
  for (const char* axis : {"x", "y", "z"}) e.units[std::string("finger1.fingertip_") + axis] = "m";
  const std::string which = with_perturbation ? ", with perturbation" : ", no perturbation";
  e.figures = {
      {"motor_torques_finger1",
       "Fig 8: motor torques (couple) of finger 1" + which,
       {"finger1.torque_1", "finger1.torque_2", "finger1.torque_3"},
       "N*m"},
      {"motor_angles_finger1",
       "Fig 8: motor angles of finger 1" + which,
       {"finger1.angle_1", "finger1.angle_2", "finger1.angle_3"},
       "rad"},
      {"grip_force_variation",
       "Fig 7: grasping force variation per finger (eq 13, from the test data)",
       {"grip_force_variation_1", "grip_force_variation_2", "grip_force_variation_3"},
       "N"},
      {"fingertip_finger1",
       "finger 1's fingertip in the bolt frame C (hand kinematics of the motor angles)" + which,
       {"finger1.fingertip_x", "finger1.fingertip_y", "finger1.fingertip_z"},
       "m"},
      {"dgama_finger1",
       "dGama test data of finger 1 (eq 14)",
       {"dGama_1", "dGama_2", "dGama_3"},
       "N*m"},
  };
  e.key_figures = EntryKeyFigures;
  registry->Add(e);
}

void AddPerturbationStudy(DiagramRegistry* registry) {
  StudyEntry study;
  study.name = "fig8_perturbation";
  study.paper = "000";
  study.description =
      "Fig 8 with and without random perturbation: runs assembly_stiffness_control and "
      "assembly_stiffness_control_no_perturbation (same commands, same dGama) and compares the "
      "motor angles and torques of finger 1 sample by sample.";
  study.run = [] {
    // Looked up when the study runs: the registry being filled here is copied into place.
    const RunResult with = RunDefault(BuiltinDiagrams(), "assembly_stiffness_control");
    const RunResult without =
        RunDefault(BuiltinDiagrams(), "assembly_stiffness_control_no_perturbation");
    std::vector<KeyFigure> k;
    for (int j = 1; j <= kJointsPerFinger; ++j) {
      const std::string s = std::to_string(j);
      // Same commands and log period in both runs: compare them sample by sample.
      const SampledSignal d_angle = Difference(LoggedSignal(with.log, "finger1.angle_" + s),
                                               LoggedSignal(without.log, "finger1.angle_" + s));
      const SampledSignal d_torque = Difference(LoggedSignal(with.log, "finger1.torque_" + s),
                                                LoggedSignal(without.log, "finger1.torque_" + s));
      SampledSignal compliance = LoggedSignal(with.log, "finger1.stiffness_" + s);
      for (double& v : compliance.values) v = 1.0 / v;
      const double mean_compliance = TimeAverage(compliance);  // of 1 / K_theta [rad/(N*m)]
      // A perturbation held much longer than the joint's time constants would deflect the joint
      // spring statically, by sigma / K_theta; the joints filter the 20 ms samples, so the
      // measured change is expected below this estimate where K_theta is soft (slow joints).
      k.push_back({"finger 1 joint " + s + ": RMS angle change by the perturbation", Rms(d_angle),
                   "rad", "",
                   "static estimate sigma * mean(1 / K_theta) = " +
                       std::to_string(kPerturbationStd * mean_compliance) +
                       " rad (an upper estimate: the joint filters the perturbation)"});
      k.push_back({"finger 1 joint " + s + ": RMS motor torque change by the perturbation",
                   Rms(d_torque), "N*m", "",
                   "the servo answers the perturbation (std " + std::to_string(kPerturbationStd) +
                       " N*m) by its spring"});
    }
    return k;
  };
  registry->AddStudy(study);
}

}  // namespace

void RegisterStiffnessControlDiagrams(DiagramRegistry* registry) {
  AddEntry(registry, true, kDuration);
  AddEntry(registry, false, kDuration);
  AddPerturbationStudy(registry);
}

HANDSIM_REGISTER_DIAGRAMS(RegisterStiffnessControlDiagrams);

}  // namespace handsim
