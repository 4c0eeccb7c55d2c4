#include "diagrams/paper004/pouring.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "blocks/control/cartesian_impedance_controller.h"
#include "blocks/learning/ds_motion_generator.h"
#include "blocks/learning/gmr_block.h"
#include "blocks/learning/perturbation_interface.h"
#include "blocks/math/gain.h"
#include "blocks/math/mux.h"
#include "blocks/math/sum.h"
#include "blocks/sensors/artificial_skin.h"
#include "blocks/sinks/signal_statistics.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/proximity_grip.h"
#include "blocks/sources/simulated_teacher.h"
#include "blocks/sources/smooth_ramp.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/check.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "learning/cholesky_stiffness.h"
#include "learning/gaussian_mixture.h"
#include "learning/gmr.h"
#include "plants/robots/gravity_compensation.h"
#include "plants/robots/rigid_body_tree_plant.h"

namespace handsim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPeriod = 0.002;  // [s], paper 004's dt: controller, DS, interface, rk4 step
const char* const kMouth = "bottle_mouth";

// The task's chosen geometry (see the header).
const Eigen::Vector3d kPouringPoint(0.65, 0.0, 0.0);  // [m]
constexpr double kPourTilt = -kPi / 2;                // [rad] about base x
constexpr double kDemoDuration = 3.0;                 // [s]
constexpr double kDemoRise = 0.05;                    // [m]
constexpr double kDemoSamplePeriod = 0.02;            // [s]
constexpr double kRotationalStiffness = 1.0;          // K_R [N*m/rad]
// Step 2: the spherical wiggle.
constexpr double kWiggleAmplitude = 8.0;                // [N] on each axis
constexpr double kWiggleFrequencies[3] = {2, 3, 5};     // [Hz] along x, y, z
constexpr double kWiggleDuration = 4.0;                 // [s]
constexpr double kDefaultTeachingDuration = 5.0;        // [s]: the wiggle, then 1 s without
constexpr double kLambdaLow = 5.0, kLambdaHigh = 40.0;  // [N^2]
constexpr double kWindow = 1.0;                         // S [s]
// Step 3: the grip and its recording.
constexpr double kGripForce = 50.0;                     // [N]
constexpr double kGripStart = 0.15, kGripFull = 0.05;   // [m]
constexpr double kPsiLow = 2500.0, kPsiHigh = 12500.0;  // [Pa]
constexpr double kTeachingDuration = 8.0;               // [s]
constexpr double kRecordPeriod = 0.02;                  // [s]
constexpr double kCovarianceFloor = 1e-4;               // [unit^2], (1 cm)^2
constexpr double kGeneralisationZ = 0.5;                // eq 25
// Step 4: pushes and the moving glass.
constexpr double kPushForce = 10.0;                                   // [N] along base y
constexpr double kPushRise = 0.2, kPushHold = 0.6;                    // [s]
constexpr double kPushReachingStart = 1.0, kPushPouringStart = 10.0;  // [s]
constexpr double kGlassShift = 0.1;                                   // [m] along base x
constexpr double kGlassMoveStart = 1.5, kGlassMoveDuration = 2.0;     // [s]

// The bottle: a 0.6 kg cylinder (radius 0.035 m, length 0.25 m) gripped at its middle, 0.04 m
// beyond the flange along the flange's z, its axis along the flange's x; the mouth at its top.
// Its roll joint (a mounted description needs one) is locked.
const char* const kBottleUrdf = R"(<?xml version="1.0"?>
<robot name="bottle">
  <link name="bottle_mount"/>
  <joint name="bottle_roll" type="revolute">
    <parent link="bottle_mount"/>
    <child link="bottle"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="bottle">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="3.7e-4" iyy="3.31e-3" izz="3.31e-3" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="bottle_mouth"/>
  <joint name="bottle_mouth_joint" type="fixed">
    <parent link="bottle"/>
    <child link="bottle_mouth"/>
    <origin xyz="0.125 0 0.04" rpy="0 0 0"/>
  </joint>
</robot>)";

// Joint positions that put `link` at position p and rotation R, from `q` (damped least squares
// on the position and the rotation error, the redundancy pulled towards `rest`).
Vector SolvePose(const RobotModel& model, const std::string& link, const Eigen::Vector3d& p,
                 const Eigen::Matrix3d& R, Vector q, const Vector& rest) {
  // First damped and pulled towards `rest` until the steps vanish, then undamped without the
  // pull, to converge onto the pose exactly.
  bool finishing = false;
  for (int iteration = 0; iteration < 600; ++iteration) {
    const Eigen::Matrix4d T = model.FramePose(q, link);
    Eigen::Matrix<double, 6, 1> error;
    error.head<3>() = p - T.topRightCorner<3, 1>();
    const Eigen::AngleAxisd turn(R * T.topLeftCorner<3, 3>().transpose());
    error.tail<3>() = turn.angle() * turn.axis();
    if (finishing && error.norm() < 1e-10) break;
    const Matrix J = model.FrameJacobian(q, link);
    const Matrix JJt = J * J.transpose() + (finishing ? 1e-10 : 1e-4) * Matrix::Identity(6, 6);
    const Matrix pinv = J.transpose() * JJt.inverse();
    const Matrix null = Matrix::Identity(q.size(), q.size()) - pinv * J;
    Vector step = pinv * error + (finishing ? 0.0 : 0.1) * null * (rest - q);
    if (step.norm() > 0.1) step *= 0.1 / step.norm();  // small steps: stay on this branch
    if (!finishing && (step.norm() < 1e-7 || iteration == 400)) finishing = true;
    q += step;
    // Inside the joint limits, with a margin of 0.05 rad.
    q = q.cwiseMax((model.lower_limits().array() + 0.05).matrix())
            .cwiseMin((model.upper_limits().array() - 0.05).matrix());
  }
  return q;
}

// The minimum-jerk blend s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and ds/dtau.
double MinimumJerk(double tau) { return tau * tau * tau * (10 - 15 * tau + 6 * tau * tau); }
double MinimumJerkRate(double tau) { return 30 * tau * tau * (1 - tau) * (1 - tau); }

PouringTask MakePouringTask() {
  PouringTask task;
  const auto wam = std::make_shared<const RobotModel>(
      RobotModel::FromUrdfFile(RobotModelPath("barrett_wam7.urdf")));
  const RobotModel bottle = RobotModel::FromUrdfString(kBottleUrdf, "bottle");
  task.arm_and_bottle = std::make_shared<const RobotModel>(
      wam->WithMounted(bottle, "wam_flange").WithJointsLocked({"bottle_roll"}, Vector::Zero(1)));
  const RobotModel& model = *task.arm_and_bottle;
  task.pouring_point = kPouringPoint;
  // Upright: the bottle's axis (mouth x) along base z, the flange's z (the hand) forward, base x.
  Eigen::Matrix3d upright;
  upright.col(0) = Eigen::Vector3d::UnitZ();
  upright.col(1) = -Eigen::Vector3d::UnitY();
  upright.col(2) = Eigen::Vector3d::UnitX();
  task.starts = {Eigen::Vector3d(-0.20, -0.25, 0.15), Eigen::Vector3d(0.10, 0.20, 0.15),
                 Eigen::Vector3d(0.05, -0.30, 0.15), Eigen::Vector3d(-0.10, -0.30, 0.30)};
  Vector seed(7);
  seed << 0.0, 1.0, 0.0, 1.6, 0.0, -1.0, 0.0;  // reaching forward and down, elbow bent
  // The first start from the seed; the others, and the pouring pose below, by moving the mouth
  // there in small steps from the first (staying on one branch of the arm's redundancy, as the
  // arm itself would).
  const auto solve_along = [&](const Eigen::Vector3d& from, const Eigen::Quaterniond& r_from,
                               const Eigen::Vector3d& to, const Eigen::Quaterniond& r_to,
                               Vector q) {
    for (int k = 1; k <= 20; ++k) {
      const double a = k / 20.0;
      q = SolvePose(model, kMouth, from + a * (to - from), r_from.slerp(a, r_to).toRotationMatrix(),
                    q, q);
    }
    return q;
  };
  const Eigen::Quaterniond up(upright);
  for (const Eigen::Vector3d& s : task.starts) {
    const Vector q = task.start_poses.empty()
                         ? SolvePose(model, kMouth, kPouringPoint + s, upright, seed, seed)
                         : solve_along(kPouringPoint + task.starts[0], up, kPouringPoint + s, up,
                                       task.start_poses[0]);
    const Eigen::Matrix4d T = model.FramePose(q, kMouth);
    HANDSIM_THROW_UNLESS(
        (T.topRightCorner<3, 1>() - (kPouringPoint + s)).norm() < 1e-6 && T(2, 0) > 1 - 1e-9,
        "pouring",
        "no joint pose puts the bottle's mouth at a start: off by " +
            FormatNumber((T.topRightCorner<3, 1>() - (kPouringPoint + s)).norm()) + " m, axis z " +
            FormatNumber(T(2, 0)));
    task.start_poses.push_back(q);
  }
  // r^a as recorded at the first start; r^b turned by 90 degrees about base x.
  const Eigen::Matrix3d R0 = model.FramePose(task.start_poses[0], kMouth).topLeftCorner<3, 3>();
  task.rest = Eigen::Quaterniond(R0).normalized();
  task.pour =
      (Eigen::Quaterniond(Eigen::AngleAxisd(kPourTilt, Eigen::Vector3d::UnitX())) * task.rest)
          .normalized();
  task.pour_pose = solve_along(kPouringPoint + task.starts[0], task.rest, kPouringPoint, task.pour,
                               task.start_poses[0]);
  {
    const Eigen::Matrix4d T = model.FramePose(task.pour_pose, kMouth);
    HANDSIM_THROW_UNLESS(
        (T.topRightCorner<3, 1>() - kPouringPoint).norm() < 1e-6 && std::abs(T(2, 0)) < 1e-6,
        "pouring", "no joint pose turns the bottle to pour at the glass");
  }

  // The demonstrations: x(t) = s (1 - m(t / T)) + rise sin(pi m) z, sampled at 50 Hz, then at
  // rest at x* for a further second (as a demonstrator holds the bottle over the glass).
  const int per_demo = static_cast<int>(std::lround(kDemoDuration / kDemoSamplePeriod)) + 1 + 50;
  const int n = per_demo * static_cast<int>(task.starts.size());
  task.demo_positions.resize(n, 3);
  task.demo_velocities.resize(n, 3);
  int row = 0;
  for (const Eigen::Vector3d& s : task.starts) {
    for (int k = 0; k < per_demo; ++k) {
      const double tau = std::min(1.0, k * kDemoSamplePeriod / kDemoDuration);
      const double m = MinimumJerk(tau), dm = MinimumJerkRate(tau) / kDemoDuration;
      const Eigen::Vector3d x =
          s * (1 - m) + kDemoRise * std::sin(kPi * m) * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d v =
          (-s + kDemoRise * kPi * std::cos(kPi * m) * Eigen::Vector3d::UnitZ()) * dm;
      task.demo_positions.row(row) = x.transpose();
      task.demo_velocities.row(row) = v.transpose();
      ++row;
    }
  }
  learning::StableDsOptions seds;
  seds.components = 2;
  task.reach =
      std::make_shared<const learning::StableDynamicalSystem>(learning::FitStableDynamicalSystem(
          task.demo_positions, task.demo_velocities, Eigen::Vector3d::Zero(), seds));
  return task;
}

// The WAM with the bottle, gravity compensation and the impedance controller wired; the
// controller's pose_d and stiffness inputs are the caller's.
struct ArmParts {
  RigidBodyTreePlant* plant;
  CartesianImpedanceController* controller;
};

ArmParts AddArm(DiagramBuilder* b, const PouringTask& task, const Vector& q0, bool wrench) {
  RigidBodyTreeOptions o;
  o.frames = {kMouth};
  if (wrench) o.wrench_frames = {kMouth};
  o.q0 = q0;
  auto* plant = b->AddNamedSystem<RigidBodyTreePlant>("wam", task.arm_and_bottle, o);
  auto* gravity =
      b->AddNamedSystem<GravityCompensation>("gravity_compensation", task.arm_and_bottle);
  auto* controller = b->AddNamedSystem<CartesianImpedanceController>("impedance", 7, kPeriod,
                                                                     CartesianGains::kEigenbasis);
  b->Connect(*plant, "q", *gravity, "q");
  b->Connect(*plant, kMouth, *controller, "frame");
  b->Connect(*gravity, "torque", *controller, "feedforward");
  b->Connect(*controller, "torque", *plant, "torque");
  return {plant, controller};
}

// K_P (9) and the constant K_R (3) into the controller's stiffness input.
void ConnectStiffness(DiagramBuilder* b, const OutputPort& k_p, CartesianImpedanceController* c) {
  auto* k_rotation = b->AddNamedSystem<Constant>(
      "k_rotation", Vector::Constant(3, kRotationalStiffness), "N*m/rad");
  auto* gains = b->AddNamedSystem<Mux>("gains", std::vector<int>{9, 3});
  b->Connect(k_p, gains->get_input_port(0));
  b->Connect(k_rotation->get_output_port("y"), gains->get_input_port(1));
  b->Connect(gains->get_output_port(0), c->get_input_port("stiffness"));
}

struct MotionParts {
  DsMotionGenerator* motion;
  Sum* relative;  // mouth - x*
};

// The DS set point and orientation relative to `glass`, and x - x*.
MotionParts AddMotion(DiagramBuilder* b, const PouringTask& task, const ArmParts& arm,
                      const OutputPort& glass) {
  DsMotionOptions m;
  m.period = kPeriod;
  m.rest = task.rest;
  m.pour = task.pour;
  auto* motion = b->AddNamedSystem<DsMotionGenerator>("motion", task.reach, m);
  auto* relative = b->AddNamedSystem<Sum>("relative_position", "+-", 3);
  const OutputPort& mouth = arm.plant->get_output_port(std::string(kMouth) + "_position");
  b->Connect(glass, motion->get_input_port("target"));
  b->Connect(mouth, motion->get_input_port("position"));
  b->Connect(motion->get_output_port("pose_d"), arm.controller->get_input_port("pose_d"));
  b->Connect(mouth, relative->get_input_port(0));
  b->Connect(glass, relative->get_input_port(1));
  return {motion, relative};
}

// The eigenvalues of a logged K_P at row r, ascending.
Eigen::Vector3d StiffnessEigenvalues(const std::vector<std::vector<double>>& k, int r) {
  Eigen::Matrix3d K;
  for (int i = 0; i < 9; ++i)
    K.data()[i] = k[static_cast<std::size_t>(i)][static_cast<std::size_t>(r)];
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (K + K.transpose())).eigenvalues();
}

std::vector<std::vector<double>> StiffnessColumns(const SignalLog& log) {
  std::vector<std::vector<double>> k(9);
  for (int i = 0; i < 9; ++i)
    k[static_cast<std::size_t>(i)] = log.Column("stiffness[" + std::to_string(i) + "]");
  return k;
}

}  // namespace

const PouringTask& ThePouringTask() {
  static const PouringTask task = MakePouringTask();
  return task;
}

double BottleTilt(const double* rotation) {
  return std::acos(std::clamp(rotation[2], -1.0, 1.0));  // R(2, 0): the axis's z component
}

std::unique_ptr<Diagram> BuildPouringDefaultTeaching() {
  const PouringTask& task = ThePouringTask();
  DiagramBuilder b;
  const ArmParts arm = AddArm(&b, task, task.start_poses[0], true);
  // Hold the start pose.
  const Eigen::Matrix4d T0 = task.arm_and_bottle->FramePose(task.start_poses[0], kMouth);
  Vector pose_d(12);
  pose_d.head(3) = T0.topRightCorner<3, 1>();
  for (int c = 0; c < 3; ++c) pose_d.segment(3 + 3 * c, 3) = T0.block<3, 1>(0, c);
  auto* hold = b.AddNamedSystem<Constant>("pose_d", pose_d, "m");
  b.Connect(hold->get_output_port("y"), arm.controller->get_input_port("pose_d"));
  // The spherical wiggle: three teachers' forces along x, y and z at once.
  auto* wiggle = b.AddNamedSystem<Sum>("wiggle", "+++", 6);
  for (int axis = 0; axis < 3; ++axis) {
    SimulatedTeacherOptions teach;
    teach.frequencies = Vector::Constant(1, kWiggleFrequencies[axis]);
    teach.durations = Vector::Constant(1, kWiggleDuration);
    teach.grip_forces = Vector::Zero(1);
    teach.amplitude = kWiggleAmplitude;
    teach.direction = Eigen::Vector3d::Unit(axis);
    auto* teacher =
        b.AddNamedSystem<SimulatedTeacher>("teacher_" + std::string(1, "xyz"[axis]), teach);
    b.Connect(teacher->get_output_port("wrench"), wiggle->get_input_port(axis));
  }
  Matrix force_part = Matrix::Zero(3, 6);
  force_part.leftCols(3).setIdentity();
  auto* force = b.AddNamedSystem<Gain>("wrist_sensor", force_part);
  b.Connect(wiggle->get_output_port("y"), force->get_input_port(0));
  b.Connect(wiggle->get_output_port("y"),
            arm.plant->get_input_port(std::string("wrench_") + kMouth));
  PerturbationInterfaceOptions io;
  io.sample_period = kPeriod;
  io.window = kWindow;
  io.interaction_unit = "N";
  io.lambda_low = kLambdaLow;
  io.lambda_high = kLambdaHigh;
  auto* interface = b.AddNamedSystem<PerturbationInterface>("perturbation_interface", io);
  b.Connect(force->get_output_port("y"), interface->get_input_port("interaction"));
  ConnectStiffness(&b, interface->get_output_port("stiffness"), arm.controller);
  b.ExportOutput(interface->get_output_port("stiffness"), "stiffness");
  b.ExportOutput(interface->get_output_port("covariance"), "covariance");
  b.ExportOutput(force->get_output_port("y"), "interaction");
  b.ExportOutput(arm.plant->get_output_port(std::string(kMouth) + "_position"), "mouth_position");
  return b.Build("pouring_default_stiffness");
}

Eigen::Matrix3d TaughtDefaultStiffness() {
  static const Eigen::Matrix3d k = [] {
    auto diagram = BuildPouringDefaultTeaching();
    SimulatorConfig config;
    config.integrator = "rk4";
    config.fixed_step = kPeriod;
    Simulator simulator(*diagram, nullptr, config);
    // Saved when the interaction stops (section 5.1.3), before the window empties.
    simulator.AdvanceTo(kWiggleDuration);
    const ConstVectorView s = diagram->get_output_port("stiffness").Eval(simulator.get_context());
    Eigen::Matrix3d K;
    for (int i = 0; i < 9; ++i) K.data()[i] = s[i];
    return Eigen::Matrix3d(0.5 * (K + K.transpose()));
  }();
  return k;
}

std::unique_ptr<Diagram> BuildPouringTeaching(int run) {
  const PouringTask& task = ThePouringTask();
  HANDSIM_THROW_UNLESS(run >= 0 && run < 3, "pouring_teaching", "run must be 0, 1 or 2");
  const Eigen::Matrix3d K_def = TaughtDefaultStiffness();
  DiagramBuilder b;
  const ArmParts arm = AddArm(&b, task, task.start_poses[static_cast<std::size_t>(run)], false);
  auto* glass = b.AddNamedSystem<Constant>("glass", Vector(task.pouring_point), "m");
  const MotionParts motion = AddMotion(&b, task, arm, glass->get_output_port("y"));
  ProximityGripOptions g;
  g.max_force = kGripForce;
  g.start_distance = kGripStart;
  g.full_distance = kGripFull;
  auto* grip = b.AddNamedSystem<ProximityGrip>("teacher_grip", g);
  b.Connect(arm.plant->get_output_port(std::string(kMouth) + "_position"),
            grip->get_input_port("position"));
  b.Connect(glass->get_output_port("y"), grip->get_input_port("target"));
  // The teacher's hand closes on both sides of the forearm's skin alike.
  auto* skin = b.AddNamedSystem<ArtificialSkin>("skin");
  b.Connect(grip->get_output_port("grip_force"), skin->get_input_port("agonist_force"));
  b.Connect(grip->get_output_port("grip_force"), skin->get_input_port("antagonist_force"));
  PerturbationInterfaceOptions io;
  io.sample_period = kPeriod;
  io.window = kWindow;
  io.interaction_unit = "N";
  io.pressure = true;
  io.lambda_low = kLambdaLow;
  io.lambda_high = kLambdaHigh;
  // A scalar k_d: eq 12 as the interface implements it. The taught default is isotropic to
  // within a fraction of a percent (tested), so the mean of its eigenvalues stands for all three
  // and the rotation onto Q_def (section 5.1.3) changes nothing.
  io.k_d = K_def.trace() / 3;
  io.psi_low = kPsiLow;
  io.psi_high = kPsiHigh;
  auto* interface = b.AddNamedSystem<PerturbationInterface>("perturbation_interface", io);
  // The teacher does not wiggle in these runs: the wrist sensor reads no interaction force.
  auto* no_wiggle = b.AddNamedSystem<Constant>("no_wiggle", Vector::Zero(3), "N");
  b.Connect(no_wiggle->get_output_port("y"), interface->get_input_port("interaction"));
  b.Connect(skin->get_output_port("grasp_pressure"), interface->get_input_port("grasp_pressure"));
  ConnectStiffness(&b, interface->get_output_port("stiffness"), arm.controller);
  b.ExportOutput(interface->get_output_port("stiffness"), "stiffness");
  b.ExportOutput(skin->get_output_port("grasp_pressure"), "grasp_pressure");
  b.ExportOutput(grip->get_output_port("grip_force"), "grip_force");
  b.ExportOutput(motion.relative->get_output_port("y"), "relative_position");
  b.ExportOutput(arm.plant->get_output_port(std::string(kMouth) + "_position"), "mouth_position");
  b.ExportOutput(motion.motion->get_output_port("w"), "w");
  return b.Build("pouring_teaching");
}

const PouringStiffnessModel& TaughtPouringStiffness() {
  static const PouringStiffnessModel result = [] {
    PouringStiffnessModel r;
    std::vector<Eigen::Matrix<double, 1, 9>> rows;
    for (int run = 0; run < 3; ++run) {
      auto diagram = BuildPouringTeaching(run);
      SimulatorConfig config;
      config.integrator = "rk4";
      config.fixed_step = kPeriod;
      Simulator simulator(*diagram, nullptr, config);
      const int samples = static_cast<int>(std::lround(kTeachingDuration / kRecordPeriod));
      int recorded = 0;
      for (int k = 1; k <= samples; ++k) {
        simulator.AdvanceTo(k * kRecordPeriod);
        const Context& c = simulator.get_context();
        // Recorded when the interaction is detected: the grip above eq 12's threshold.
        if (diagram->get_output_port("grasp_pressure").Eval(c)[0] <= kPsiLow) continue;
        const ConstVectorView s = diagram->get_output_port("stiffness").Eval(c);
        const ConstVectorView x = diagram->get_output_port("relative_position").Eval(c);
        Eigen::Matrix3d K;
        for (int i = 0; i < 9; ++i) K.data()[i] = s[i];
        Eigen::Matrix<double, 1, 9> row;
        row.head<3>() << x[0], x[1], x[2];
        row.tail<6>() =
            learning::CholeskyVectorFromStiffness(0.5 * (K + K.transpose())).transpose();
        rows.push_back(row);
        ++recorded;
      }
      r.samples_per_run.push_back(recorded);
    }
    r.samples.resize(static_cast<Eigen::Index>(rows.size()), 9);
    for (std::size_t i = 0; i < rows.size(); ++i)
      r.samples.row(static_cast<Eigen::Index>(i)) = rows[i];
    learning::EmOptions em;
    em.components = 2;  // section 5.1.3
    em.covariance_floor = kCovarianceFloor;
    em.seed = 1;
    std::vector<learning::ModelVariable> variables = {{"x", "m"}, {"y", "m"}, {"z", "m"}};
    for (int i = 1; i <= 6; ++i) variables.push_back({"L" + std::to_string(i), "sqrt(N/m)"});
    learning::RegressionSpec spec;
    spec.inputs = {0, 1, 2};
    spec.outputs = {3, 4, 5, 6, 7, 8};
    spec.output_kind = learning::RegressionOutputKind::kCholeskyStiffness;
    spec.generalisation_c =
        learning::GaussianMixtureRegression::GeneralisationFromZ(kGeneralisationZ);
    spec.default_output = learning::CholeskyVectorFromStiffness(TaughtDefaultStiffness());
    learning::LearnedModel model{
        learning::FitGaussianMixture(r.samples, em).model, variables,
        "paper 004 pouring: K_P(x - x*) from three simulated teaching runs", spec};
    r.model = std::make_shared<const learning::LearnedModel>(std::move(model));
    return r;
  }();
  return result;
}

PouringPush PushOf(PouringVariant variant) {
  const double start =
      variant == PouringVariant::kPushReaching ? kPushReachingStart : kPushPouringStart;
  return {start, start + 2 * kPushRise + kPushHold};
}

std::unique_ptr<Diagram> BuildPouring(PouringVariant variant) {
  const PouringTask& task = ThePouringTask();
  const bool push =
      variant == PouringVariant::kPushPouring || variant == PouringVariant::kPushReaching;
  DiagramBuilder b;
  const ArmParts arm = AddArm(&b, task, task.start_poses[0], push);
  const OutputPort* glass = nullptr;
  auto* glass_start = b.AddNamedSystem<Constant>("glass", Vector(task.pouring_point), "m");
  if (variant == PouringVariant::kGlassMoved) {
    SmoothRampOptions r;
    r.start = 0;
    r.end = kGlassShift;
    r.start_time = kGlassMoveStart;
    r.duration = kGlassMoveDuration;
    auto* shift = b.AddNamedSystem<SmoothRamp>("glass_shift", r, "m");
    auto* along = b.AddNamedSystem<Gain>("glass_direction", Matrix(Eigen::Vector3d::UnitX()));
    auto* moved = b.AddNamedSystem<Sum>("glass_moved", "++", 3);
    b.Connect(shift->get_output_port("y"), along->get_input_port(0));
    b.Connect(glass_start->get_output_port("y"), moved->get_input_port(0));
    b.Connect(along->get_output_port("y"), moved->get_input_port(1));
    glass = &moved->get_output_port("y");
  } else {
    glass = &glass_start->get_output_port("y");
  }
  const MotionParts motion = AddMotion(&b, task, arm, *glass);
  auto* stiffness = b.AddNamedSystem<GaussianMixtureRegressionBlock>(
      "stiffness_model", TaughtPouringStiffness().model);
  b.Connect(motion.relative->get_output_port("y"), stiffness->get_input_port("x"));
  ConnectStiffness(&b, stiffness->get_output_port("stiffness"), arm.controller);
  if (push) {
    const PouringPush p = PushOf(variant);
    SmoothRampOptions up, down;
    up.end = kPushForce;
    up.start_time = p.start;
    up.duration = kPushRise;
    down.end = -kPushForce;
    down.start_time = p.end - kPushRise;
    down.duration = kPushRise;
    auto* push_up = b.AddNamedSystem<SmoothRamp>("push_on", up, "N");
    auto* push_down = b.AddNamedSystem<SmoothRamp>("push_off", down, "N");
    auto* magnitude = b.AddNamedSystem<Sum>("push_magnitude", "++", 1);
    Matrix direction = Matrix::Zero(6, 1);
    direction(1, 0) = 1;  // along base y
    auto* wrench = b.AddNamedSystem<Gain>("push", direction);
    b.Connect(push_up->get_output_port("y"), magnitude->get_input_port(0));
    b.Connect(push_down->get_output_port("y"), magnitude->get_input_port(1));
    b.Connect(magnitude->get_output_port("y"), wrench->get_input_port(0));
    b.Connect(wrench->get_output_port("y"),
              arm.plant->get_input_port(std::string("wrench_") + kMouth));
    b.ExportOutput(wrench->get_output_port("y"), "push");
  }
  b.ExportOutput(arm.plant->get_output_port(std::string(kMouth) + "_position"), "mouth_position");
  b.ExportOutput(arm.plant->get_output_port(std::string(kMouth) + "_rotation"), "mouth_rotation");
  b.ExportOutput(motion.motion->get_output_port("pose_d"), "pose_d");
  b.ExportOutput(motion.motion->get_output_port("w"), "w");
  b.ExportOutput(*glass, "glass");
  b.ExportOutput(motion.relative->get_output_port("y"), "relative_position");
  b.ExportOutput(stiffness->get_output_port("stiffness"), "stiffness");
  b.ExportOutput(arm.plant->get_output_port("q"), "q");
  b.ExportOutput(arm.controller->get_output_port("torque"), "torque");
  return b.Build("pouring");
}

}  // namespace handsim

namespace handsim {
namespace {

// The first logged row at or after t.
int RowAt(const SignalLog& log, double t) {
  int row = 0;
  while (row + 1 < log.rows() && log.times[static_cast<std::size_t>(row)] < t) ++row;
  return row;
}

// The horizontal distance of the mouth from the glass's axis when the bottle's tilt first
// reaches 45 degrees (pouring starts), and that time; NaN when it never tilts so far.
std::pair<double, double> PouringStart(const SignalLog& log) {
  std::vector<std::vector<double>> rotation(3), relative(2);
  for (int i = 0; i < 3; ++i)
    rotation[static_cast<std::size_t>(i)] = log.Column("mouth_rotation[" + std::to_string(i) + "]");
  for (int i = 0; i < 2; ++i)
    relative[static_cast<std::size_t>(i)] =
        log.Column("relative_position[" + std::to_string(i) + "]");
  for (int r = 0; r < log.rows(); ++r) {
    const std::size_t u = static_cast<std::size_t>(r);
    const double R[3] = {rotation[0][u], rotation[1][u], rotation[2][u]};
    if (BottleTilt(R) >= kPi / 4) return {std::hypot(relative[0][u], relative[1][u]), log.times[u]};
  }
  return {std::nan(""), std::nan("")};
}

// The largest distance of the mouth from its set point over [from, to] [m].
double LargestDeviation(const SignalLog& log, double from, double to) {
  std::vector<std::vector<double>> p(3), d(3);
  for (int i = 0; i < 3; ++i) {
    p[static_cast<std::size_t>(i)] = log.Column("mouth_position[" + std::to_string(i) + "]");
    d[static_cast<std::size_t>(i)] = log.Column("pose_d[" + std::to_string(i) + "]");
  }
  double largest = 0;
  for (int r = 0; r < log.rows(); ++r) {
    const std::size_t u = static_cast<std::size_t>(r);
    if (log.times[u] < from || log.times[u] > to) continue;
    largest = std::max(largest,
                       std::sqrt(std::pow(p[0][u] - d[0][u], 2) + std::pow(p[1][u] - d[1][u], 2) +
                                 std::pow(p[2][u] - d[2][u], 2)));
  }
  return largest;
}

// The largest distance between the mouths of two runs of one diagram family over [from, to] [m].
double PushEffect(const SignalLog& pushed, const SignalLog& nominal, double from, double to) {
  double largest = 0;
  std::vector<SampledSignal> d;
  for (int i = 0; i < 3; ++i) {
    const std::string c = "mouth_position[" + std::to_string(i) + "]";
    d.push_back(Difference(LoggedSignal(pushed, c), LoggedSignal(nominal, c)));
  }
  for (int r = 0; r < d[0].size(); ++r) {
    const std::size_t u = static_cast<std::size_t>(r);
    if (d[0].times[u] < from || d[0].times[u] > to) continue;
    largest = std::max(largest,
                       std::sqrt(d[0].values[u] * d[0].values[u] + d[1].values[u] * d[1].values[u] +
                                 d[2].values[u] * d[2].values[u]));
  }
  return largest;
}

// After the push: until the arm has settled back (0.5 s past its end).
constexpr double kPushSettle = 0.5;  // [s]

std::string VariantName(PouringVariant v) {
  switch (v) {
    case PouringVariant::kNominal:
      return "pouring";
    case PouringVariant::kGlassMoved:
      return "pouring_glass_moved";
    case PouringVariant::kPushPouring:
      return "pouring_push_pouring";
    case PouringVariant::kPushReaching:
      return "pouring_push_reaching";
  }
  return "?";
}

std::vector<KeyFigure> PouringFigures(const SignalLog& log, PouringVariant variant) {
  std::vector<KeyFigure> k;
  const auto [distance, when] = PouringStart(log);
  const bool over = distance < kGlassRadius;
  k.push_back({"mouth's horizontal distance from the glass when pouring starts (tilt 45 deg, t = " +
                   FormatNumber(when) + " s)",
               distance, "m", "",
               std::string(over ? "holds" : "does not hold") + ": within the glass's " +
                   FormatNumber(kGlassRadius) + " m radius",
               variant == PouringVariant::kGlassMoved
                   ? "Section 5.1 / Fig 6c: with the glass moved during the reach, the bottle is "
                     "still over the glass when it pours"
                   : "Section 5.1.2: the bottle pours only once it is over the glass",
               Verdict(over)});
  const std::vector<std::vector<double>> K = StiffnessColumns(log);
  const double far = StiffnessEigenvalues(K, 0)[2];
  const double near = StiffnessEigenvalues(K, log.rows() - 1)[2];
  k.push_back(
      {"largest eigenvalue of K_P at the start (far from the glass)", far, "N/m", "",
       "the taught default: " +
           FormatNumber(
               TaughtDefaultStiffness().selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff()) +
           " N/m"});
  {
    const int end = log.rows() - 1;
    const double R[3] = {log.Column("mouth_rotation[0]")[static_cast<std::size_t>(end)],
                         log.Column("mouth_rotation[1]")[static_cast<std::size_t>(end)],
                         log.Column("mouth_rotation[2]")[static_cast<std::size_t>(end)]};
    k.push_back({"bottle's tilt at the end", BottleTilt(R) * 180 / kPi, "deg", "",
                 "r^b is 90 deg; the rotation lags by about D_R / K_R = 2 s"});
  }
  k.push_back({"largest eigenvalue of K_P at the end (pouring)", near, "N/m", "",
               "taught up to k_max = 1000 N/m at the glass"});
  if (variant == PouringVariant::kPushPouring || variant == PouringVariant::kPushReaching) {
    const PouringPush p = PushOf(variant);
    k.push_back({"largest deviation from the set point under the push",
                 LargestDeviation(log, p.start, p.end + kPushSettle), "m", "",
                 "before it: " + FormatNumber(LargestDeviation(log, p.start - 0.5, p.start)) +
                     " m; 10 N moves k_max = 1000 N/m by 1 cm"});
    const int row = RowAt(log, p.start);
    k.push_back({"largest eigenvalue of K_P when the push starts", StiffnessEigenvalues(K, row)[2],
                 "N/m", "", ""});
  }
  return k;
}

DiagramEntry PouringEntry(PouringVariant variant) {
  DiagramEntry e;
  e.name = VariantName(variant);
  e.paper = "004";
  const char* what[] = {"", "; the glass moved 0.1 m along x during the reach (Fig 6c)",
                        "; a 10 N push along y while pouring (Fig 6d)",
                        "; a 10 N push along y while reaching (Fig 6e)"};
  e.description =
      std::string(
          "section 5.1: the WAM brings a bottle to a glass and pours, under Cartesian impedance "
          "at 500 Hz; the SEDS reach and slerped orientation (eq 13-14), K_P from the "
          "limited-generalisation GMR of three teaching runs (eq 15-26)") +
      what[static_cast<int>(variant)];
  e.duration = kPouringDuration;
  e.simulator.integrator = "rk4";
  e.simulator.fixed_step = kPeriod;
  e.log_period = 0.01;
  e.build = [variant] { return BuildPouring(variant); };
  e.units = {{"mouth_position", "m"}, {"mouth_rotation", "1"},
             {"pose_d", "m"},         {"w", "1"},
             {"glass", "m"},          {"relative_position", "m"},
             {"stiffness", "N/m"},    {"q", "rad"},
             {"torque", "N*m"},       {"push", "N"}};
  e.key_figures = [variant](const SignalLog& log) { return PouringFigures(log, variant); };
  e.figures = {{"stiffness",
                "Fig 7 over time: K_P's diagonal as the bottle nears the glass",
                {"stiffness[0]", "stiffness[4]", "stiffness[8]"},
                "N/m"},
               {"relative_position",
                "the mouth relative to the glass, x - x*",
                {"relative_position[0]", "relative_position[1]", "relative_position[2]"},
                "m"},
               {"w", "eq 14b's weight (0 upright, 1 pouring)", {"w"}, "1"}};
  return e;
}

// Fig 7: the largest eigenvalue of the regressed K_P at distance r from the glass in the
// xy-plane (at the glass's height, averaged over 16 directions; `largest`: their largest).
double LargestEigenvalueAt(const learning::GaussianMixtureRegression& gmr,
                           const learning::RegressionSpec& spec, double r, double* largest) {
  double sum = 0, high = 0;
  for (int a = 0; a < 16; ++a) {
    const double angle = 2 * kPi * a / 16;
    const Eigen::Vector3d x(r * std::cos(angle), r * std::sin(angle), 0);
    learning::CholeskyVector l;
    gmr.PredictLimited(x, *spec.generalisation_c, spec.default_output, l);
    const double top =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(learning::StiffnessFromCholeskyVector(l))
            .eigenvalues()[2];
    sum += top;
    high = std::max(high, top);
  }
  *largest = high;
  return sum / 16;
}

void RegisterPouring(DiagramRegistry* registry) {
  for (PouringVariant v : {PouringVariant::kNominal, PouringVariant::kGlassMoved,
                           PouringVariant::kPushPouring, PouringVariant::kPushReaching})
    registry->Add(PouringEntry(v));
  {
    DiagramEntry e;
    e.name = "pouring_default_stiffness";
    e.paper = "004";
    e.description =
        "section 5.1.3, Fig 5: the WAM holds the bottle's start pose while the simulated teacher "
        "wiggles it along x, y and z at once (8 N at 2, 3 and 5 Hz); eq 8 lowers K_P from k_max "
        "to the default, saved when the wiggle stops at 4 s";
    e.duration = kDefaultTeachingDuration;
    e.simulator.integrator = "rk4";
    e.simulator.fixed_step = kPeriod;
    e.log_period = 0.01;
    e.build = [] { return BuildPouringDefaultTeaching(); };
    e.units = {
        {"stiffness", "N/m"}, {"covariance", "N^2"}, {"interaction", "N"}, {"mouth_position", "m"}};
    e.key_figures = [](const SignalLog& log) {
      const std::vector<std::vector<double>> K = StiffnessColumns(log);
      const Eigen::Vector3d at_stop = StiffnessEigenvalues(K, RowAt(log, kWiggleDuration));
      const bool uniform_low = at_stop[2] < 535.0 && at_stop[0] > 0.95 * at_stop[2];
      std::vector<double> p[3];
      for (int i = 0; i < 3; ++i) p[i] = log.Column("mouth_position[" + std::to_string(i) + "]");
      double largest = 0;
      for (int r = 0; r < log.rows(); ++r) {
        const std::size_t u = static_cast<std::size_t>(r);
        largest = std::max(
            largest, std::sqrt(std::pow(p[0][u] - p[0][0], 2) + std::pow(p[1][u] - p[1][0], 2) +
                               std::pow(p[2][u] - p[2][0], 2)));
      }
      return std::vector<KeyFigure>{
          {"largest eigenvalue of K_P when the wiggle stops", at_stop[2], "N/m", "",
           "eq 8 at 32 N^2: 1000 - 930 (32 - 5) / 35 = 283 N/m"},
          {"smallest eigenvalue of K_P when the wiggle stops", at_stop[0], "N/m", "",
           std::string(uniform_low ? "holds" : "does not hold") +
               ": uniform (within 5 %) and below k_d = 535 N/m",
           "Section 5.1.3 / Fig 5: spherical perturbations teach a uniformly low default "
           "stiffness",
           Verdict(uniform_low)},
          {"largest excursion of the mouth during the wiggle", largest, "m", "",
           "Fig 5 (top): the end-effector's trace"}};
    };
    e.figures = {{"stiffness",
                  "Fig 5: K_P's diagonal under the spherical wiggle",
                  {"stiffness[0]", "stiffness[4]", "stiffness[8]"},
                  "N/m"},
                 {"mouth_position",
                  "Fig 5 (top): the mouth's trace",
                  {"mouth_position[0]", "mouth_position[1]", "mouth_position[2]"},
                  "m"}};
    registry->Add(e);
  }
  {
    DiagramEntry e;
    e.name = "pouring_teaching";
    e.paper = "004";
    e.description =
        "section 5.1.3, Fig 6a-b: the first of three teaching runs -- the WAM reaches at the "
        "taught default stiffness while the simulated teacher grips the forearm's skin near the "
        "glass; eq 12 stiffens K_P towards k_max";
    e.duration = kTeachingDuration;
    e.simulator.integrator = "rk4";
    e.simulator.fixed_step = kPeriod;
    e.log_period = 0.01;
    e.build = [] { return BuildPouringTeaching(0); };
    e.units = {{"stiffness", "N/m"},       {"grasp_pressure", "Pa"}, {"grip_force", "N"},
               {"relative_position", "m"}, {"mouth_position", "m"},  {"w", "1"}};
    e.key_figures = [](const SignalLog& log) {
      const std::vector<std::vector<double>> K = StiffnessColumns(log);
      const double end = StiffnessEigenvalues(K, log.rows() - 1)[2];
      const bool stiff = end > 0.95 * 1000.0;
      return std::vector<KeyFigure>{
          {"largest eigenvalue of K_P at the glass (end)", end, "N/m", "",
           std::string(stiff ? "holds" : "does not hold") + ": eq 12 at psi_high gives k_max",
           "Section 5.1.3 / Fig 6a-b: pressure on the skin near the glass stiffens the arm from "
           "its default",
           Verdict(stiff)},
          {"samples recorded over the three runs",
           static_cast<double>(TaughtPouringStiffness().samples.rows()), "1", "",
           "every 20 ms with psi > psi_low"}};
    };
    e.figures = {
        {"stiffness",
         "Fig 6a-b: K_P's diagonal as the teacher grips near the glass",
         {"stiffness[0]", "stiffness[4]", "stiffness[8]"},
         "N/m"},
        {"grasp_pressure", "the skin's grasp pressure psi (eq 11)", {"grasp_pressure"}, "Pa"}};
    registry->Add(e);
  }

  StudyEntry fig7;
  fig7.name = "pouring_fig7";
  fig7.paper = "004";
  fig7.description =
      "Fig 7: the largest eigenvalue of K_P from the limited-generalisation GMR against the "
      "distance to the glass in the xy-plane (at the glass's height, mean over 16 directions)";
  fig7.run = [] {
    const PouringStiffnessModel& taught = TaughtPouringStiffness();
    const learning::RegressionSpec& spec = *taught.model->regression;
    const learning::GaussianMixtureRegression gmr(taught.model->mixture, spec.inputs, spec.outputs);
    const double k_default =
        TaughtDefaultStiffness().selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff();
    std::vector<KeyFigure> k;
    double at_glass = 0, far = 0;
    for (double r : {0.0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4}) {
      double largest = 0;
      const double value = LargestEigenvalueAt(gmr, spec, r, &largest);
      if (r == 0) at_glass = value;
      // Back to the default beyond twice the distance at which the teacher began to grip.
      if (r >= 2 * kGripStart) far = std::max(far, std::abs(value - k_default));
      k.push_back({"largest eigenvalue of K_P at " + FormatNumber(100 * r) + " cm", value, "N/m",
                   "", "largest over the directions " + FormatNumber(largest) + " N/m"});
    }
    const bool local = at_glass > 2 * k_default && far < 0.05 * k_default;
    k.push_back({"largest distance from the default beyond 30 cm", far, "N/m", "",
                 "the teacher began to grip at 15 cm"});
    k.push_back({"default stiffness (largest eigenvalue)", k_default, "N/m", "", ""});
    k.push_back({"rise at the glass over the default", at_glass / k_default, "1", "",
                 std::string(local ? "holds" : "does not hold") +
                     ": more than twice the default at the glass, within 5 % of it from 30 cm on "
                     "(twice the "
                     "grip's start distance)",
                 "Section 5.1.3 / Fig 7: the stiffness increases only locally, close to the glass",
                 Verdict(local)});
    return k;
  };
  registry->AddStudy(fig7);

  StudyEntry pushes;
  pushes.name = "pouring_pushes";
  pushes.paper = "004";
  pushes.description =
      "Fig 6d-e: the same 10 N push along y while pouring and while reaching; the mouth's "
      "largest deviation from its set point in each";
  pushes.run = [] {
    // The push's effect: the largest distance between the pushed run's mouth and the unpushed
    // run's (the same start, set points and stiffness until the push) over the push and 0.5 s
    // after it; and, for comparison, the largest distance from the set point then.
    const RunResult nominal = RunDefault(BuiltinDiagrams(), "pouring");
    if (!nominal.ok) throw SimulationError("pouring: " + nominal.error);
    double effect[2] = {0, 0}, deviation[2] = {0, 0};
    const PouringVariant variants[2] = {PouringVariant::kPushPouring,
                                        PouringVariant::kPushReaching};
    for (int i = 0; i < 2; ++i) {
      const RunResult result = RunDefault(BuiltinDiagrams(), VariantName(variants[i]));
      if (!result.ok) throw SimulationError(VariantName(variants[i]) + ": " + result.error);
      const PouringPush p = PushOf(variants[i]);
      effect[i] = PushEffect(result.log, nominal.log, p.start, p.end + kPushSettle);
      deviation[i] = LargestDeviation(result.log, p.start, p.end + kPushSettle);
    }
    const bool holds = effect[0] < 0.5 * effect[1];
    return std::vector<KeyFigure>{
        {"the push's effect on the mouth while pouring", effect[0], "m", "",
         "largest distance from the unpushed run's mouth"},
        {"the push's effect on the mouth while reaching", effect[1], "m", "", ""},
        {"largest deviation from the set point under the push while pouring", deviation[0], "m", "",
         "includes the tracking lag"},
        {"largest deviation from the set point under the push while reaching", deviation[1], "m",
         "", "includes the tracking lag of the reach"},
        {"the push's effect while pouring over that while reaching", effect[0] / effect[1], "1", "",
         std::string(holds ? "holds" : "does not hold") + ": below 1/2",
         "Section 5.1 / Fig 6d-e: the arm resists a push stiffly while pouring and is compliant "
         "while reaching",
         Verdict(holds)}};
  };
  registry->AddStudy(pushes);
}

}  // namespace

void RegisterPouringDiagrams(DiagramRegistry* registry) { RegisterPouring(registry); }

}  // namespace handsim

HANDSIM_REGISTER_DIAGRAMS(RegisterPouringDiagrams);
