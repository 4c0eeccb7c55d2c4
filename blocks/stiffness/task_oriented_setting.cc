#include "blocks/stiffness/task_oriented_setting.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "blocks/stiffness/task_stiffness.h"

namespace handsim {

namespace {

const char* const kWho = "TaskOrientedStiffnessSetting: ";

// Finger i's joint stiffness matrix at table entry e (diagonal: series-elastic joints).
Eigen::MatrixXd JointStiffnessAt(const Matrix& table, const std::vector<int>& joints, int e) {
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(joints.size()),
                                            static_cast<Eigen::Index>(joints.size()));
  for (std::size_t j = 0; j < joints.size(); ++j)
    k(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)) = table(joints[j], e);
  return k;
}

}  // namespace

TaskOrientedStiffnessSetting::TaskOrientedStiffnessSetting(const TaskOrientedSettingOptions& o)
    : n_fingers_(static_cast<int>(o.fingers.size())),
      n_groups_(0),
      k_(static_cast<int>(o.stiffness_table.cols())) {
  if (n_fingers_ < 1) throw DiagramError(std::string(kWho) + "option 'fingers' is empty");
  if (k_ < 2)
    throw DiagramError(std::string(kWho) + "option 'stiffness_table' needs >= 2 settings");
  for (Eigen::Index j = 0; j < o.stiffness_table.rows(); ++j)
    for (int c = 0; c < k_; ++c)
      if (!(o.stiffness_table(j, c) > 0) ||
          (c > 0 && o.stiffness_table(j, c) < o.stiffness_table(j, c - 1)))
        throw DiagramError(std::string(kWho) + "row " + std::to_string(j) +
                           " of option 'stiffness_table' must be > 0 and nondecreasing");
  if (!(o.grasp_behaviour >= 0 && o.grasp_behaviour <= 100))
    throw DiagramError(std::string(kWho) + "option 'grasp_behaviour' must be in [0, 100] %");
  std::vector<Eigen::Vector3d> tips;
  for (const TaskSettingFinger& f : o.fingers) {
    if (f.jacobian.rows() != 3 || f.jacobian.cols() != static_cast<Eigen::Index>(f.joints.size()))
      throw DiagramError(std::string(kWho) + "a finger's jacobian must be 3 x (its joints)");
    for (const int j : f.joints)
      if (j < 0 || j >= o.stiffness_table.rows())
        throw DiagramError(std::string(kWho) + "a finger's joint " + std::to_string(j) +
                           " is not a row of option 'stiffness_table'");
    if (f.group < 0) throw DiagramError(std::string(kWho) + "a finger's group must be >= 0");
    n_groups_ = std::max(n_groups_, f.group + 1);
    group_.push_back(f.group);
    tips.push_back(f.tip);
  }
  if (o.coupled && group_[static_cast<std::size_t>(o.coupled->first)] !=
                       group_[static_cast<std::size_t>(o.coupled->second)])
    throw DiagramError(std::string(kWho) + "the coupled fingers must share one group");
  // Eq 6-7 per unit of K_task: K_i is proportional to K_task.
  const stiffness::FingerRoles roles =
      stiffness::AssignFingerRoles(tips, o.task_vector, 1.0, o.coupled);
  const std::vector<Eigen::Vector3d> grasp_dirs = stiffness::GraspDirections(tips);
  task_sigma_.resize(n_fingers_, k_);
  grasp_sigma_.resize(n_fingers_, k_);
  for (int i = 0; i < n_fingers_; ++i) {
    const TaskSettingFinger& f = o.fingers[static_cast<std::size_t>(i)];
    share_.push_back(roles.behaviour[i]);
    for (int e = 0; e < k_; ++e) {
      const Eigen::MatrixXd k_q = JointStiffnessAt(o.stiffness_table, f.joints, e);
      task_sigma_(i, e) = stiffness::FingerTransmissionRatio(f.jacobian, k_q, o.task_vector);
      grasp_sigma_(i, e) = stiffness::FingerTransmissionRatio(
          f.jacobian, k_q, grasp_dirs[static_cast<std::size_t>(i)]);
    }
  }
  grasp_ = DeclareNumericParameter("grasp_behaviour", o.grasp_behaviour, "%", 0, 100,
                                   "K_grasp%: the internal stiffness, shared equally (eq 8-9)");
  DeclareVectorInputPort("task_behaviour", 1);
  const OutputPort& all = DeclareVectorOutputPort("all", n_groups_ + 2 * n_fingers_,
                                                  &TaskOrientedStiffnessSetting::CalcAll,
                                                  DependsOn::AllInputs().Sampled());
  DeclareVectorOutputSlice("setting", all, 0, n_groups_);
  DeclareVectorOutputSlice("desired_sigma", all, n_groups_, n_fingers_);
  DeclareVectorOutputSlice("sigma", all, n_groups_ + n_fingers_, n_fingers_);
}

double TaskOrientedStiffnessSetting::TaskSigma(int finger, int entry) const {
  return task_sigma_(finger, entry);
}

double TaskOrientedStiffnessSetting::DesiredTask(int i, double task) const {
  // Section II-A: sigma_des = sigma_min + K_i (sigma_max - sigma_min), K_i = share_i K_task.
  const stiffness::TransmissionRange range{task_sigma_(i, 0), task_sigma_(i, k_ - 1)};
  return stiffness::DesiredTransmissionRatio(range, share_[static_cast<std::size_t>(i)] * task);
}

int TaskOrientedStiffnessSetting::BestEntry(int group, double task, double grasp) const {
  const double per_finger = grasp / n_fingers_;  // K_g,i = K_grasp% / N (section II-B.2)
  int best = 0;
  double best_cost = kInfinity;
  for (int e = 0; e < k_; ++e) {
    double cost = 0;
    for (int i = 0; i < n_fingers_; ++i) {
      if (group_[static_cast<std::size_t>(i)] != group) continue;
      const stiffness::TransmissionRange g{grasp_sigma_(i, 0), grasp_sigma_(i, k_ - 1)};
      cost += std::abs(grasp_sigma_(i, e) - stiffness::DesiredTransmissionRatio(g, per_finger)) +
              std::abs(task_sigma_(i, e) - DesiredTask(i, task));
    }
    // Ties go to the softer entry. They are exact, not rare: a finger whose grasp direction
    // (eq 9) lies on the task's axis (the door's thumb) sees both of eq 10's terms grow alike
    // with the entry, and with K_grasp% = 0 every entry up to sigma_t,des costs the same; the
    // softest keeps the most adaptability (the paper's aim, Fig 3a). Costs equal to 1e-9 of
    // their size count as tied, so rounding does not pick among them.
    if (e == 0 || cost < best_cost - 1e-9 * std::abs(best_cost)) {
      best_cost = cost;
      best = e;
    }
  }
  return best;
}

std::vector<int> TaskOrientedStiffnessSetting::ChooseEntries(double task_percent,
                                                             double grasp_percent) const {
  std::vector<int> entries;
  for (int g = 0; g < n_groups_; ++g)
    entries.push_back(BestEntry(g, std::max(task_percent, 0.0) / 100, grasp_percent / 100));
  return entries;
}

void TaskOrientedStiffnessSetting::CalcAll(const Context& context, VectorView y) const {
  const double task = std::max(EvalVectorInput(context, InputPortIndex(0))[0], 0.0) / 100;
  const double grasp = context.get_numeric_parameter_scalar(grasp_) / 100;
  for (int g = 0; g < n_groups_; ++g) {
    const int e = BestEntry(g, task, grasp);
    y[g] = static_cast<double>(e) / (k_ - 1);
    for (int i = 0; i < n_fingers_; ++i)
      if (group_[static_cast<std::size_t>(i)] == g)
        y[n_groups_ + n_fingers_ + i] = task_sigma_(i, e);
  }
  for (int i = 0; i < n_fingers_; ++i) y[n_groups_ + i] = DesiredTask(i, task);
}

}  // namespace handsim
