// The assembly_stiffness_control diagrams (paper 000, Fig 3): they build and run; without
// perturbation and test data every motor settles where the servo's static law puts it,
// theta = theta_c + tau_c / K_theta (computed here by hand from the commands); and the strategy
// step switches the joint stiffness the servos receive to the StiffnessSubsystem's solution.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "blocks/sources/dgama_source.h"
#include "blocks/stiffness/grasp_stiffness.h"
#include "blocks/stiffness/stiffness_subsystem.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/parameter_paths.h"
#include "framework/simulator.h"
#include "plants/assembly/finger_motor.h"
#include "plants/assembly/three_finger_bolt_grasp.h"
#include "plants/assembly/three_finger_hand.h"

using namespace handsim;

namespace {

std::string JointName(int j) { return std::to_string(j / 3 + 1) + "_" + std::to_string(j % 3 + 1); }

Matrix Scalar(double v) { return Matrix::Constant(1, 1, v); }

// The schedule's vectors have the size the test data gave them: fill them with one switch.
void SetSchedule(const std::vector<ParameterInfo>& params, double switch_time, int first,
                 int second, std::vector<ParameterAssignment>* out) {
  const int n = FindParameter(params, "schedule.times").spec->size();
  Matrix times = Matrix::Constant(n, 1, switch_time), steps = Matrix::Constant(n, 1, second);
  times(0, 0) = 0;
  steps(0, 0) = first;
  out->push_back({"schedule.times", times});
  out->push_back({"schedule.steps", steps});
}

double ServoStiffness(const Diagram& d, const Context& root, int j) {
  const System& servo = d.GetSubsystemByName("servo_" + JointName(j));
  return servo.get_input_port("stiffness").Eval(root.GetSubsystemContext(servo))[0];
}

}  // namespace

TEST_CASE("assembly_stiffness_control builds and runs with the test data and perturbations") {
  const DiagramEntry& entry = BuiltinDiagrams().Find("assembly_stiffness_control");
  CHECK(entry.paper == "000");
  const PreparedDiagram prepared(entry);
  // The run is long enough to play the whole dGama table (10 ms a row).
  const auto& table = prepared.model().GetSubsystem<DGamaSource>("dgama");
  CHECK((table.num_samples() - 1) * 0.01 <= entry.duration);
  CHECK(table.column_names().size() == 9);

  RunRequest request = prepared.DefaultRequest();
  request.t_final = 0.1;
  const RunResult result = prepared.Run(request);
  INFO(result.error);
  REQUIRE(result.ok);
  REQUIRE(result.log.rows() > 10);
  for (const char* name : {"finger1.angle_1", "finger1.torque_2", "dGama_9",
                           "grip_force_variation_3", "finger1.stiffness_1"}) {
    for (double v : result.log.Column(name)) REQUIRE(std::isfinite(v));
  }
  // Registered in pairs, and compared by a study.
  CHECK(BuiltinDiagrams().Find("assembly_stiffness_control_no_perturbation").paper == "000");
  bool study = false;
  for (const StudyEntry& s : BuiltinDiagrams().studies()) study |= s.name == "fig8_perturbation";
  CHECK(study);
}

TEST_CASE("without perturbation and dGama each motor settles at theta_c + tau_c / K_theta") {
  const DiagramEntry& entry = BuiltinDiagrams().Find("assembly_stiffness_control_no_perturbation");
  const std::unique_ptr<Diagram> diagram = entry.build();
  const std::vector<ParameterInfo> params = ListParameters(*diagram);
  auto context = diagram->CreateDefaultContext();

  // Commands chosen here: a 10 degree signal, per joint an angle gain and a torque gain.
  const double signal_deg = 10, u = signal_deg * M_PI / 180;
  Matrix angle_gain(9, 1), torque_gain(9, 1);
  for (int j = 0; j < 9; ++j) {
    angle_gain(j, 0) = 0.2 * (j % 3) - 0.1 * (j / 3);  // [rad/rad]
    torque_gain(j, 0) = 0.3 - 0.05 * j;                // [N*m/rad]
  }
  std::vector<ParameterAssignment> set = {{"dgama_scale.K", Scalar(0)},
                                          {"generator.amplitude", Scalar(signal_deg)},
                                          {"amplifier.angle_gain", angle_gain},
                                          {"amplifier.torque_gain", torque_gain}};
  const int step = 2;  // held throughout
  SetSchedule(params, 0, step, step, &set);
  ApplyParameters(params, set, context.get());

  // Step 2 puts finger 1's second joint at the inverse model's lower bound, 0.05 N*m/rad: with
  // the servo's damping of about 0.052 N*m*s/rad and the reflected inertia 1.02e-3 kg*m^2 its
  // slow pole is at about -0.97 1/s, so 14 s bring a 0.7 rad transient below 1e-5 rad.
  Simulator simulator(*diagram, std::move(context), entry.simulator);
  simulator.AdvanceTo(14.0);
  const Context& root = simulator.get_context();
  const auto& stiffness = diagram->GetSubsystem<StiffnessSubsystem>("stiffness");
  for (int j = 0; j < 9; ++j) {
    const double k = stiffness.solution(step).joint_stiffness[j];
    const double expected = angle_gain(j, 0) * u + torque_gain(j, 0) * u / k;
    const System& motor = diagram->GetSubsystemByName("motor_" + JointName(j));
    const double angle = motor.get_output_port("angle").Eval(root.GetSubsystemContext(motor))[0];
    INFO("joint " << JointName(j) << ": K_theta " << k);
    CHECK(angle == Approx(expected).margin(1e-5));
  }
}

TEST_CASE("a change of strategy step gives the servos the joint stiffness solved for it") {
  const DiagramEntry& entry = BuiltinDiagrams().Find("assembly_stiffness_control_no_perturbation");
  const std::unique_ptr<Diagram> diagram = entry.build();
  const std::vector<ParameterInfo> params = ListParameters(*diagram);
  auto context = diagram->CreateDefaultContext();
  std::vector<ParameterAssignment> set;
  SetSchedule(params, 0.05, 1, 3, &set);
  ApplyParameters(params, set, context.get());
  const auto& stiffness = diagram->GetSubsystem<StiffnessSubsystem>("stiffness");
  // The two steps' solutions differ, so the check below sees the switch.
  REQUIRE((stiffness.solution(1).joint_stiffness - stiffness.solution(3).joint_stiffness)
              .cwiseAbs()
              .maxCoeff() > 1e-3);

  Simulator simulator(*diagram, std::move(context), entry.simulator);
  for (const auto& [t, step] : {std::pair{0.04, 1}, std::pair{0.06, 3}}) {
    simulator.AdvanceTo(t);
    for (int j = 0; j < 9; ++j) {
      INFO("t " << t << ", joint " << JointName(j));
      CHECK(ServoStiffness(*diagram, simulator.get_context(), j) ==
            Approx(stiffness.solution(step).joint_stiffness[j]).epsilon(1e-12));
    }
  }
}

TEST_CASE("the hand's fingertip follows the motor angles about the grasp configuration") {
  // With every motor at its commanded closing angle the hand is in ThreeFingerBoltGrasp's
  // configuration: finger 1 (azimuth 90 deg) touches the bolt at (0, 10 mm, 0) in C. A motor
  // deviation dq from the command moves the tip by R_CD J_D dq to first order, J_D the grasp
  // model's own Jacobian (blocks/stiffness, built independently of the hand plant).
  const PreparedDiagram prepared(BuiltinDiagrams().Find("assembly_stiffness_control"));
  RunRequest request = prepared.DefaultRequest();
  request.t_final = 1.0;
  const RunResult result = prepared.Run(request);
  REQUIRE(result.ok);
  const stiffness::FingerStiffnessModel finger = assembly::ThreeFingerBoltGrasp().fingers[0];
  const Eigen::Vector3d contact = finger.fingertip_in_object.position;
  CHECK(contact.isApprox(Eigen::Vector3d(0, 0.010, 0), 1e-12));
  int checked = 0;
  for (int r = 0; r < result.log.rows(); ++r) {
    Eigen::Vector3d dq, tip;
    for (int k = 0; k < 3; ++k) {
      const std::string s = std::to_string(k + 1);
      dq[k] = result.log.Column("finger1.angle_" + s)[r] -
              result.log.Column("finger1.angle_command_" + s)[r];
      tip[k] = result.log.Column(std::string("finger1.fingertip_") + "xyz"[k])[r];
    }
    if (dq.norm() > 0.1) continue;  // the first-order prediction only near the grasp
    const Eigen::Vector3d predicted =
        contact + finger.fingertip_in_object.rotation * (finger.jacobian.topRows<3>() * dq);
    // Second order: |d^2 tip/dq^2| <= (l1 + l2 + l3) = 0.1 m per rad^2.
    INFO("t = " << result.log.times[r] << ", dq = " << dq.transpose());
    CHECK((tip - predicted).norm() <= 0.1 * dq.squaredNorm() + 1e-12);
    ++checked;
  }
  CHECK(checked >= 20);
}

namespace {

// Finger i's inward contact normal in C, by hand from the grasp's geometry: the contact is at
// kBoltRadius (cos psi_i, sin psi_i, 0) on the bolt's shank, psi_i = 90, 210, 330 deg, so the
// direction into the bolt is -(cos psi_i, sin psi_i, 0).
Eigen::Vector3d InwardNormal(int finger) {
  const double psi = assembly::BoltGraspDimensions::kFingerAzimuths[finger] * M_PI / 180;
  return -Eigen::Vector3d(std::cos(psi), std::sin(psi), 0);
}

Eigen::VectorXd TorqueCommands(const Diagram& d, const Context& root) {
  const System& sum = d.GetSubsystemByName("torque_command");
  return sum.get_output_port("y").Eval(root.GetSubsystemContext(sum));
}

// The force fingertip i applies to the held bolt, in C, from its three joint torques: statics of
// the finger (virtual work) tau = J_i^T H_i^T f_i, J_i the 6 x 3 fingertip Jacobian in D_i,
// H_i = [I_3 0] (point contact), so f_i = (H_i J_i)^-T tau_i in D_i, rotated to C.
Eigen::Vector3d FingertipForceOnBolt(const Eigen::VectorXd& tau, int finger) {
  const stiffness::FingerStiffnessModel f = assembly::ThreeFingerBoltGrasp().fingers[finger];
  const Eigen::Matrix3d hj = f.jacobian.topRows<3>();
  const Eigen::Vector3d f_d = hj.transpose().fullPivLu().solve(tau.segment<3>(3 * finger));
  return f.fingertip_in_object.rotation * f_d;
}

}  // namespace

TEST_CASE("the grip torques squeeze the held bolt: each fingertip pushes along its inward normal") {
  const DiagramEntry& entry = BuiltinDiagrams().Find("assembly_stiffness_control_no_perturbation");
  const std::unique_ptr<Diagram> diagram = entry.build();
  auto context = diagram->CreateDefaultContext();
  ApplyParameters(ListParameters(*diagram), {{"dgama_scale.K", Scalar(0)}}, context.get());
  context->SetTime(1.0);  // after the closing step: the commands are Gamma_0 of eq 16
  const Eigen::VectorXd tau = TorqueCommands(*diagram, *context);
  Eigen::Vector3d net = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d f = FingertipForceOnBolt(tau, i), n = InwardNormal(i);
    INFO("finger " << i << ": force on the bolt " << f.transpose() << " N");
    CHECK(f.dot(n) > 0.5);  // into the bolt (the grip is 1 N per finger)
    CHECK((f - f.dot(n) * n).norm() < 1e-9 * f.norm());  // a pure normal squeeze
    net += f;
  }
  CHECK(net.norm() < 1e-9);  // the grip is internal: it does not push the bolt
}

TEST_CASE("the dGama torques make the fingers press the bolt on the surface with F_C") {
  // Row 0 of the test data: the bolt at its start on the flat surface, pressed with the test
  // data's F_C = 10 N (HoleContactParameters' default). The surface pushes the bolt up, along -z
  // of C (plus friction across z); the fingers hold it there, so their net force on the bolt is
  // +F_C along z of C (towards the surface), from the motor torques dGama alone.
  const DiagramEntry& entry = BuiltinDiagrams().Find("assembly_stiffness_control_no_perturbation");
  const std::unique_ptr<Diagram> diagram = entry.build();
  auto context = diagram->CreateDefaultContext();
  ApplyParameters(ListParameters(*diagram), {{"amplifier.torque_gain", Matrix::Zero(9, 1)}},
                  context.get());
  context->SetTime(0.0);
  const Eigen::VectorXd tau = TorqueCommands(*diagram, *context);
  Eigen::Vector3d net = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) net += FingertipForceOnBolt(tau, i);
  INFO("net force of the fingertips on the bolt " << net.transpose() << " N");
  CHECK(net.z() == Approx(10.0).epsilon(1e-6));
}

TEST_CASE(
    "with no object the grip torques close the hand: the fingertips move towards each other") {
  // The fingers start at rest exactly at the grasp configuration (open pose = grasp pose, no
  // closing angle), with no bolt: the grip torques alone move them.
  const DiagramEntry& entry = BuiltinDiagrams().Find("assembly_stiffness_control_no_perturbation");
  const std::unique_ptr<Diagram> diagram = entry.build();
  auto context = diagram->CreateDefaultContext();
  const assembly::HandJointVector grasp = assembly::ThreeFingerHandKinematics::GraspJointAngles();
  ApplyParameters(ListParameters(*diagram),
                  {{"dgama_scale.K", Scalar(0)},
                   {"amplifier.angle_gain", Matrix::Zero(9, 1)},
                   {"open_pose.value", Matrix(grasp)}},
                  context.get());
  Simulator simulator(*diagram, std::move(context), entry.simulator);
  const System& hand = diagram->GetSubsystemByName("hand");
  const auto tips = [&] {
    return Eigen::VectorXd(hand.get_output_port("fingertip_positions")
                               .Eval(simulator.get_context().GetSubsystemContext(hand)));
  };
  const Eigen::VectorXd start = tips();
  simulator.AdvanceTo(0.3);
  const Eigen::VectorXd end = tips();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d moved = end.segment<3>(3 * i) - start.segment<3>(3 * i);
    INFO("finger " << i << " moved " << moved.transpose() << " m");
    CHECK(moved.dot(InwardNormal(i)) > 1e-4);  // more than 0.1 mm into where the bolt was
    const int j = (i + 1) % 3;
    CHECK((end.segment<3>(3 * i) - end.segment<3>(3 * j)).norm() <
          (start.segment<3>(3 * i) - start.segment<3>(3 * j)).norm() - 1e-4);
  }
}
