// StiffnessSubsystem (paper 000, Fig 3 and section 2): it switches between the strategy's three
// settings at its sampled step input and holds the last valid step; the joint stiffness it gives
// for step 1 makes the bolt grasp stiff along Oy and soft along Ox when fed back through the
// forward model (eq 5-11); step 3's desired stiffness has its compliance centre at the bolt tip;
// bad settings and singular configurations are refused.
#include "blocks/stiffness/stiffness_subsystem.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "blocks/stiffness/achievable_stiffness.h"
#include "framework/simulator.h"
#include "plants/assembly/three_finger_bolt_grasp.h"

using namespace handsim;
using Catch::Contains;
using stiffness::Matrix6d;

namespace {

Matrix6d RowMajor(const Vector& v) {
  REQUIRE(v.size() == 36);
  return Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(v.data());
}

// One block shared by the test cases: its constructor solves three inverse problems.
const StiffnessSubsystem& DefaultBlock() {
  static const StiffnessSubsystem block(assembly::ThreeFingerBoltGrasp());
  return block;
}

}  // namespace

TEST_CASE("the stiffness subsystem switches settings at the step input and holds invalid steps") {
  const StiffnessSubsystem& block = DefaultBlock();
  REQUIRE(block.num_input_ports() == 1);
  REQUIRE(block.get_output_port("grasp_stiffness").size() == 36);
  REQUIRE(block.get_output_port("joint_stiffness").size() == 9);
  REQUIRE(block.get_output_port("realised_grasp_stiffness").size() == 36);
  auto context = block.CreateDefaultContext();
  context->FixInputPort(0, Vector::Constant(1, 1.0));
  Simulator sim(block, std::move(context));
  const double T = block.settings().period;
  double t = 0;
  // (input, step held afterwards): 0, 2.5, NaN and 7 are not steps and hold the last valid one.
  const std::vector<std::pair<double, int>> sequence{
      {1, 1},   {2, 2}, {0, 2}, {3, 3},       {std::numeric_limits<double>::quiet_NaN(), 3},
      {2.5, 3}, {7, 3}, {1, 1}, {2 + 1e-9, 2}};
  for (const auto& [input, expected] : sequence) {
    INFO("input " << input);
    sim.get_mutable_context().FixInputPort(0, Vector::Constant(1, input));
    t += 3 * T;
    sim.AdvanceTo(t);
    const Context& c = sim.get_context();
    CHECK(c.get_discrete_state(StiffnessSubsystem::kStepState)[0] == expected);
    const Matrix6d desired = RowMajor(block.get_output_port("grasp_stiffness").Eval(c));
    CHECK(
        (desired - StiffnessSubsystem::DesiredGraspStiffness(expected, block.settings())).norm() ==
        0.0);
    const Vector joints = block.get_output_port("joint_stiffness").Eval(c);
    CHECK((joints - block.solution(expected).joint_stiffness).norm() == 0.0);
    const Matrix6d realised = RowMajor(block.get_output_port("realised_grasp_stiffness").Eval(c));
    CHECK((realised - block.solution(expected).grasp_stiffness).norm() == 0.0);
  }
}

TEST_CASE("the initial step is held until the input gives a valid one") {
  StiffnessStrategySettings settings;
  settings.initial_step = 2;
  const StiffnessSubsystem block(assembly::ThreeFingerBoltGrasp(), settings);
  auto context = block.CreateDefaultContext();
  context->FixInputPort(0, Vector::Constant(1, 0.0));
  CHECK(context->get_discrete_state()[0] == 2);
  Simulator sim(block, std::move(context));
  sim.AdvanceTo(0.01);
  CHECK(sim.get_context().get_discrete_state()[0] == 2);
}

TEST_CASE("step 1's joint stiffness makes the grasp stiff along Oy and soft along Ox") {
  const StiffnessSubsystem& block = DefaultBlock();
  const StiffnessStrategySettings& s = block.settings();
  const stiffness::HandStiffnessModel hand = assembly::ThreeFingerBoltGrasp();
  for (int step : {1, 2}) {
    INFO("step " << step);
    const Vector k = block.solution(step).joint_stiffness;
    CHECK(k.minCoeff() >= s.joint_stiffness_min);
    CHECK(k.maxCoeff() <= s.joint_stiffness_max);
    // The truth: the forward model (eq 5-11) from the block's joint stiffnesses.
    const Matrix6d K = stiffness::GraspStiffness(hand, k);
    CHECK((K - block.solution(step).grasp_stiffness).norm() < 1e-9 * K.norm());
    // What the hand achieves (the inverse model is at the global optimum of its distance, see
    // achievable_stiffness_test.cc), with 2 % margins: asked 10, measured K_y / K_x = 7.15 in
    // step 1 and K_x / K_y = 2.51 in step 2. Less contrast in step 2: with finger 0 alone on the
    // y axis, the two fingers that stiffen Ox also load Oy with a quarter of their radial
    // stiffness, and the distance trades the contrast against the other axes.
    if (step == 1) {
      CHECK(1 / stiffness::LateralStiffnessRatio(K) == Approx(7.145).epsilon(0.02));
    } else {
      CHECK(stiffness::LateralStiffnessRatio(K) == Approx(2.515).epsilon(0.02));
    }
    // High rotational stiffness about Ox and Oy: measured within 6.6 % of k_rot_high (0.0972,
    // 0.0934 in step 1; 0.0947, 0.0975 in step 2), checked within 8 %.
    CHECK(K(3, 3) == Approx(s.k_rot_high).epsilon(0.08));
    CHECK(K(4, 4) == Approx(s.k_rot_high).epsilon(0.08));
  }
}

TEST_CASE("step 3's desired stiffness has its compliance centre at the bolt tip") {
  StiffnessStrategySettings s;
  const Matrix6d K3 = StiffnessSubsystem::DesiredGraspStiffness(3, s);
  const double d = s.compliance_centre_offset;
  // A force f through the tip (0, 0, d): about C its moment is (0, 0, d) x f. It must translate the
  // tip by f / k_low without turning the bolt (the definition of a compliance centre).
  const Eigen::Vector3d f(1.0, -2.0, 0.5), tip(0, 0, d);
  stiffness::Vector6d wrench;
  wrench << f, tip.cross(f);
  const stiffness::Vector6d twist = K3.ldlt().solve(wrench);
  CHECK(twist.tail<3>().norm() < 1e-12);
  const Eigen::Vector3d tip_motion = twist.head<3>() + twist.tail<3>().cross(tip);
  CHECK((tip_motion - f / s.k_low).norm() < 1e-12);
  // A moment alone turns the bolt about the tip: rotation M / k_rot_low, tip fixed.
  wrench << 0, 0, 0, 0.002, 0, 0;
  const stiffness::Vector6d turn = K3.ldlt().solve(wrench);
  CHECK(turn[3] == Approx(0.002 / s.k_rot_low));
  CHECK((turn.head<3>() + turn.tail<3>().cross(tip)).norm() < 1e-12);
  // Steps 1 and 2 are diagonal about C, by hand.
  const Matrix6d K1 = StiffnessSubsystem::DesiredGraspStiffness(1, s);
  CHECK(K1(0, 0) == s.k_low);
  CHECK(K1(1, 1) == s.k_high);
  CHECK(K1(2, 2) == s.k_axial);
  CHECK(K1(3, 3) == s.k_rot_high);
  CHECK((K1 - Matrix6d(K1.diagonal().asDiagonal())).norm() == 0.0);
  const Matrix6d K2 = StiffnessSubsystem::DesiredGraspStiffness(2, s);
  CHECK(K2(0, 0) == s.k_high);
  CHECK(K2(1, 1) == s.k_low);

  // The realised step-3 grasp cannot put its compliance centre 40 mm away: no joint stiffness in
  // the box puts it beyond 25.8 mm (achievable_stiffness_test.cc). The inverse model's best
  // compromise with the other axes puts it at 16.4 mm (measured; checked within 2 %), above step
  // 1's 4.9 mm: the point on the axis where a lateral force does not turn the bolt,
  // z = -C(ry, x) / C(ry, ry). Its own definition, checked on the desired step-3 stiffness.
  CHECK(stiffness::ComplianceCentreHeight(K3) == Approx(d).epsilon(1e-12));
  const StiffnessSubsystem& block = DefaultBlock();
  auto centre = [&](int step) {
    return stiffness::ComplianceCentreHeight(block.solution(step).grasp_stiffness);
  };
  CHECK(centre(3) == Approx(0.01643).epsilon(0.02));
  CHECK(centre(1) == Approx(0.004927).epsilon(0.02));
}

TEST_CASE("the stiffness subsystem lists its settings as fixed parameters with units") {
  const StiffnessSubsystem& block = DefaultBlock();
  const ParameterIndex k_high = block.GetParameterIndex("k_high");
  CHECK(block.get_parameter_spec(k_high).unit == "N/m");
  CHECK(block.get_parameter_spec(block.GetParameterIndex("k_rot_low")).unit == "N*m/rad");
  CHECK(block.get_parameter_spec(block.GetParameterIndex("compliance_centre_offset")).unit == "m");
  auto context = block.CreateDefaultContext();
  CHECK(context->get_numeric_parameter_scalar(k_high) == block.settings().k_high);
  // The joint stiffnesses were solved for this value: another one is refused.
  CHECK_THROWS_AS(context->SetNumericParameter(k_high, 1000.0), DiagramError);
}

TEST_CASE("the stiffness subsystem refuses bad settings and singular configurations") {
  const stiffness::HandStiffnessModel hand = assembly::ThreeFingerBoltGrasp();
  auto refused = [&](StiffnessStrategySettings s) { return StiffnessSubsystem(hand, s); };
  StiffnessStrategySettings s;
  s.k_high = -5;
  CHECK_THROWS_WITH(refused(s),
                    Contains("StiffnessSubsystem") && Contains("k_high") && Contains("> 0 N/m"));
  s = {};
  s.k_low = 2 * s.k_high;
  CHECK_THROWS_WITH(refused(s), Contains("k_low") && Contains("must not exceed k_high"));
  s = {};
  s.joint_stiffness_min = 10;
  s.joint_stiffness_max = 1;
  CHECK_THROWS_WITH(refused(s), Contains("joint_stiffness_min") &&
                                    Contains("must not exceed joint_stiffness_max"));
  s = {};
  s.initial_step = 4;
  CHECK_THROWS_WITH(refused(s), Contains("initial_step"));
  s = {};
  s.compliance_centre_offset = -0.01;
  CHECK_THROWS_AS(refused(s), DiagramError);

  // Two fingers cannot hold the bolt: the grasp matrix has rank 5.
  stiffness::HandStiffnessModel two_fingers = hand;
  two_fingers.fingers.pop_back();
  CHECK_THROWS_WITH(StiffnessSubsystem(two_fingers),
                    Contains("StiffnessSubsystem") && Contains("singular configuration"));
  // A finger whose third joint does not move its contact point.
  stiffness::HandStiffnessModel stuck = hand;
  stuck.fingers[2].jacobian.col(2).head<3>().setZero();
  CHECK_THROWS_WITH(StiffnessSubsystem(stuck),
                    Contains("singular configuration") && Contains("finger 2"));
}
