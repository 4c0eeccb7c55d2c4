// TaskOrientedStiffnessSetting: paper 001's Fig 4 pipeline from the desired task behaviour
// K_task% to the stiffness setting of each variable-stiffness actuator group, for a grasp held in
// one configuration (the paper assumes the joint configuration constant during the task):
//  - eq 6-7: each finger's share K_i of K_task from its distance to the goal plane (the coupled
//    index pair with the harmonic mean of its distances, section III-b);
//  - section II-A: sigma_t,des,i = sigma_min,i + K_i (sigma_max,i - sigma_min,i) along x_ref,
//    and eq 8-9 with K_g,i = K_grasp% / N along x_grasp,i;
//  - eq 10: for each actuator group (the fingers that share one setting), the table entry that
//    minimises the sum over its fingers of |sigma_grasp,i - sigma_g,des,i| +
//    |sigma_task,i - sigma_t,des,i|; ties (to 1e-9 of the cost) go to the softer entry.
// The look-up table is the one the joints realise (VariableStiffnessJoints' "stiffness_table":
// row j is joint j's stiffness at the k settings s = 0, 1/(k-1), .., 1), so entry e is the
// setting s = e / (k-1) of a group. Since the grasp is fixed, every finger's sigma at every
// entry is computed once, in the constructor; a try's choice is then an exhaustive search over
// k numbers per finger, without allocation.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <utility>
#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

struct TaskSettingFinger {
  Eigen::MatrixXd jacobian;  ///< 3 x m translational Jacobian at the grasp [m/rad]
  std::vector<int> joints;   ///< its m joints: rows of the stiffness table
  int group = 0;             ///< the actuator group (setting) that drives its joints
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  ///< x_fin,i [m]
};

struct TaskOrientedSettingOptions {
  std::vector<TaskSettingFinger> fingers;
  /// x_ref [m]: the task direction; its length places the goal plane (eq 6: x_desB = x_Vobj +
  /// x_ref; the paper uses 1 x_ref).
  Eigen::Vector3d task_vector = Eigen::Vector3d::UnitX();
  std::optional<std::pair<int, int>> coupled;  ///< the coupled index pair (fingers' indices)
  Matrix stiffness_table;      ///< n_joints x k [N*m/rad], nondecreasing along each row
  double grasp_behaviour = 0;  ///< K_grasp% [%], in [0, 100] (paper 001, section IV: 0)
};

class TaskOrientedStiffnessSetting final : public LeafSystem {
 public:
  /// Input "task_behaviour" (1) [%]: K_task% (from StiffnessAdaptationSupervisor; >= 0).
  /// Outputs "setting" (number of groups) [1] in [0, 1], "desired_sigma" (fingers) [N/m]
  /// sigma_t,des,i, "sigma" (fingers) [N/m] sigma_task,i at the chosen entries. Parameter
  /// "grasp_behaviour" [%]. Throws DiagramError for a finger whose joints or group do not fit
  /// the table, or a decreasing table.
  explicit TaskOrientedStiffnessSetting(const TaskOrientedSettingOptions& options);

  /// The entry chosen for each group for K_task% = `task_percent` and K_grasp% =
  /// `grasp_percent`.
  std::vector<int> ChooseEntries(double task_percent, double grasp_percent) const;
  /// Finger i's share K_i of K_task (eq 6-7) per unit K_task.
  double TaskShare(int finger) const { return share_[static_cast<std::size_t>(finger)]; }
  /// sigma_task,i [N/m] of finger i at table entry e.
  double TaskSigma(int finger, int entry) const;
  int num_entries() const { return k_; }

 private:
  void CalcAll(const Context& context, VectorView y) const;
  /// Eq 10 for one group; no allocation.
  int BestEntry(int group, double task, double grasp) const;
  double DesiredTask(int finger, double task) const;
  int n_fingers_, n_groups_, k_;
  std::vector<int> group_;
  std::vector<double> share_;
  Eigen::MatrixXd task_sigma_;   ///< fingers x k
  Eigen::MatrixXd grasp_sigma_;  ///< fingers x k
  ParameterIndex grasp_;
};

}  // namespace handsim
