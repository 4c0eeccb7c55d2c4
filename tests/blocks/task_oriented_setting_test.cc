// The Fig 4 block of paper 001 (TaskOrientedStiffnessSetting) against brute force: the chain of
// task_stiffness.h's functions (eq 6-7 roles, the sigma range and target, eq 10 by
// ChooseFromStiffnessTable over every entry) on a small table, and the block's own output
// through a context. FingerStiffnessCapability against FingerTransmissionRatio (eq 3, 5) and the
// series sum of eq 7.
#include "blocks/stiffness/task_oriented_setting.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "blocks/stiffness/finger_stiffness_capability.h"
#include "blocks/stiffness/task_stiffness.h"

using namespace handsim;

namespace {

// Three two-joint fingers in the x-z plane: two "index" fingers at x = 0.01 and a "thumb" at
// x = 0.05, with different Jacobians so the entries differ per finger.
TaskOrientedSettingOptions SmallHand(int k, const Eigen::Vector3d& task) {
  TaskOrientedSettingOptions o;
  auto finger = [](double a, double b, double c, double d, std::vector<int> joints, int group,
                   Eigen::Vector3d tip) {
    Eigen::MatrixXd j(3, 2);
    j << a, b, 0, 0, c, d;
    return TaskSettingFinger{j, std::move(joints), group, tip};
  };
  o.fingers = {finger(0.09, 0.04, -0.02, -0.03, {0, 1}, 0, {0.01, 0.025, 0.19}),
               finger(0.09, 0.04, -0.02, -0.03, {2, 3}, 0, {0.012, -0.025, 0.19}),
               finger(-0.07, -0.045, -0.03, -0.01, {4, 5}, 1, {0.05, 0, 0.185})};
  o.task_vector = task;
  o.coupled = std::pair<int, int>{0, 1};
  o.stiffness_table.resize(6, k);
  for (int e = 0; e < k; ++e)
    for (int j = 0; j < 6; ++j)
      o.stiffness_table(j, e) = (0.2 + 0.1 * j) * (1 + 9.0 * e * e / ((k - 1) * (k - 1)));
  return o;
}

std::vector<int> BruteForce(const TaskOrientedSettingOptions& o, double task_percent) {
  using namespace stiffness;
  std::vector<Eigen::Vector3d> tips;
  for (const auto& f : o.fingers) tips.push_back(f.tip);
  // FingerTaskBehaviours needs K_task > 0; at 0 every finger's share is 0.
  const Eigen::VectorXd behaviour =
      task_percent > 0
          ? AssignFingerRoles(tips, o.task_vector, task_percent / 100, o.coupled).behaviour
          : Eigen::VectorXd::Zero(3);
  const std::vector<Eigen::Vector3d> grasp = GraspDirections(tips);
  const int k = static_cast<int>(o.stiffness_table.cols());
  std::vector<std::vector<Eigen::MatrixXd>> table(static_cast<std::size_t>(k));
  for (int e = 0; e < k; ++e)
    for (const auto& f : o.fingers) {
      Eigen::MatrixXd kq = Eigen::MatrixXd::Zero(2, 2);
      kq(0, 0) = o.stiffness_table(f.joints[0], e);
      kq(1, 1) = o.stiffness_table(f.joints[1], e);
      table[static_cast<std::size_t>(e)].push_back(kq);
    }
  std::vector<FingerStiffnessGoal> goals;
  for (std::size_t i = 0; i < o.fingers.size(); ++i) {
    const auto& f = o.fingers[i];
    const TransmissionRange t =
        FingerTransmissionRange(f.jacobian, table.front()[i], table.back()[i], o.task_vector);
    const TransmissionRange g =
        FingerTransmissionRange(f.jacobian, table.front()[i], table.back()[i], grasp[i]);
    goals.push_back({f.jacobian, o.task_vector, grasp[i],
                     DesiredTransmissionRatio(t, behaviour[static_cast<Eigen::Index>(i)]),
                     DesiredTransmissionRatio(g, 0)});
  }
  const StiffnessTableChoice c = ChooseFromStiffnessTable(goals, table, o.coupled);
  REQUIRE(c.entry[0] == c.entry[1]);
  return {c.entry[0], c.entry[2]};
}

}  // namespace

TEST_CASE("the task-oriented block chooses what brute force over the table chooses") {
  for (const Eigen::Vector3d& task : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0.3)}) {
    const TaskOrientedSettingOptions o = SmallHand(7, task);
    const TaskOrientedStiffnessSetting block(o);
    for (const double percent : {0.0, 6.0, 12.0, 18.0, 30.0, 47.0, 100.0}) {
      INFO("K_task% = " << percent);
      CHECK(block.ChooseEntries(percent, 0) == BruteForce(o, percent));
    }
  }
}

TEST_CASE("the task-oriented block's outputs: settings e / (k-1) and the chosen sigma") {
  const TaskOrientedSettingOptions o = SmallHand(5, Eigen::Vector3d::UnitX());
  const TaskOrientedStiffnessSetting block(o);
  auto context = block.CreateDefaultContext();
  context->FixInputPort(0, Vector::Constant(1, 30.0));
  const Vector setting = block.get_output_port("setting").Eval(*context);
  const Vector sigma = block.get_output_port("sigma").Eval(*context);
  const std::vector<int> e = BruteForce(o, 30);
  CHECK(setting[0] == Approx(e[0] / 4.0));
  CHECK(setting[1] == Approx(e[1] / 4.0));
  Eigen::MatrixXd kq = Eigen::MatrixXd::Zero(2, 2);
  kq(0, 0) = o.stiffness_table(4, e[1]);
  kq(1, 1) = o.stiffness_table(5, e[1]);
  CHECK(sigma[2] ==
        Approx(stiffness::FingerTransmissionRatio(o.fingers[2].jacobian, kq, o.task_vector)));
  // K_task% = 0 asks for each finger's softest capability: the softest entry.
  context->FixInputPort(0, Vector::Constant(1, 0.0));
  CHECK(block.get_output_port("setting").Eval(*context).isZero());
}

TEST_CASE("finger capability is eq 3 on eq 5 and the collective is eq 7's series sum") {
  const TaskOrientedSettingOptions o = SmallHand(3, Eigen::Vector3d::UnitX());
  std::vector<CapabilityFinger> fingers;
  for (const auto& f : o.fingers) fingers.push_back({"f", f.jacobian, f.joints});
  fingers[1].name = "g";
  fingers[2].name = "h";
  const FingerStiffnessCapability capability(fingers, 6, Eigen::Vector3d(2, 0, 0));
  auto context = capability.CreateDefaultContext();
  const Vector k_q = (Vector(6) << 0.5, 0.7, 0.9, 1.1, 1.3, 1.5).finished();
  context->FixInputPort(0, k_q);
  const Vector sigma = capability.get_output_port("sigma").Eval(*context);
  double inverse = 0;
  for (int i = 0; i < 3; ++i) {
    Eigen::MatrixXd kq = Eigen::MatrixXd::Zero(2, 2);
    kq(0, 0) = k_q[o.fingers[static_cast<std::size_t>(i)].joints[0]];
    kq(1, 1) = k_q[o.fingers[static_cast<std::size_t>(i)].joints[1]];
    const double truth = stiffness::FingerTransmissionRatio(
        o.fingers[static_cast<std::size_t>(i)].jacobian, kq, Eigen::Vector3d::UnitX());
    CHECK(sigma[i] == Approx(truth).epsilon(1e-9));
    inverse += 1 / truth;
  }
  CHECK(capability.get_output_port("collective_sigma").Eval(*context)[0] ==
        Approx(1 / inverse).epsilon(1e-9));
  CHECK(capability.get_output_port("sigma_h").Eval(*context)[0] == Approx(sigma[2]));
  // Out of the fingers' plane (along y) no finger can push: 0.
  const FingerStiffnessCapability sideways(fingers, 6, Eigen::Vector3d::UnitY());
  auto c2 = sideways.CreateDefaultContext();
  c2->FixInputPort(0, k_q);
  CHECK(sideways.get_output_port("sigma").Eval(*c2).isZero());
}
