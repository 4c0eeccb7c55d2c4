// Paper 001's door experiment (section IV, Fig 4, Fig 6): the CLASH-like hand (a thumb and two
// coupled index fingers on variable-stiffness joints) holds the handle bar of a door held shut by
// a magnet of unknown force, the arm pulls, and after each failed try the stiffness rises (the
// task-oriented setting of Fig 4 or the step-wise baseline) until the door opens or the hardware's
// top is reached.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "blocks/stiffness/stiffness_adaptation.h"
#include "blocks/stiffness/task_oriented_setting.h"
#include "diagrams/registry.h"
#include "framework/diagram.h"
#include "plants/robots/robot_model.h"

namespace handsim {

enum class DoorStiffnessMethod {
  kTaskOriented,  ///< Fig 4: K_task% -> eq 6-10 -> a setting per actuator group
  kStepWise,      ///< the baseline: one common stiffness setting for all fingers
};

/// The hand's joint-stiffness range, per joint [N*m/rad] (chosen; see door_opening.cc).
struct ClashLikeStiffnessRange {
  double k_min = 0.3;  ///< the softest setting s = 0
  double k_max = 3.0;  ///< the stiffest setting s = 1
  int settings = 101;  ///< the look-up table's points s = 0, 0.01, .., 1
};

/// The grasp of Fig 6 on the CLASH-like hand, at its fixed configuration.
struct DoorGrasp {
  std::shared_ptr<const RobotModel> hand;
  Vector q;                                ///< the grasp configuration [rad]
  std::vector<std::string> fingers;        ///< index_a, index_b, thumb
  std::vector<std::vector<int>> joints;    ///< each finger's joints (model indices)
  std::vector<Eigen::Vector3d> tips;       ///< tip centres [m] (palm frame)
  std::vector<Eigen::MatrixXd> jacobians;  ///< 3 x 2 translational Jacobians [m/rad]
  std::vector<int> group;                  ///< per joint: 0 the index pair, 1 the thumb
  Eigen::Vector2d bar_centre = Eigen::Vector2d::Zero();  ///< (x, z) [m]
  double bar_radius = 0.01;                              ///< [m]
  double tip_radius = 0.01;                              ///< [m]
};

/// The grasp: both index fingers hooked behind the bar, the thumb on its other side.
const DoorGrasp& DoorHandleGrasp();

/// The look-up table both the joints (VariableStiffnessJoints) and eq 10 use: n_joints x k.
Matrix ClashLikeStiffnessTable(const ClashLikeStiffnessRange& range = {});

struct DoorOpeningOptions {
  DoorStiffnessMethod method = DoorStiffnessMethod::kTaskOriented;
  double holding_force = 13.4;  ///< F_door [N] (a parameter of the built diagram too)
  /// x_ref [m]: the pull, away from the door; its length places eq 6's goal plane.
  Eigen::Vector3d task_vector = Eigen::Vector3d::UnitX();
  /// [m]: the arm's pull per try, long enough that every try ends by the door opening or a
  /// hooked finger slipping off (5 (r_b + r_t): a tip has gone round the bar well before).
  double stroke = 0.1;
  double pull_speed = 0.05;   ///< [m/s]: slow against the fingers' tip modes (quasi-static)
  double try_duration = 2.5;  ///< [s]: 0.1 s settling, 2 s of pull, 0.4 s held
  ClashLikeStiffnessRange range;
  /// The hand simulated with its full dynamics (RigidBodyTreePlant, VariableStiffnessJoints'
  /// torques, FingertipContact on a Bullet cylinder) instead of HandleGrasp's fingertip model.
  bool full_dynamics = false;
};

/// The task-oriented block's options for the door grasp (the index pair coupled, K_grasp% = 0).
TaskOrientedSettingOptions DoorTaskSettingOptions(const Eigen::Vector3d& task_vector,
                                                  const ClashLikeStiffnessRange& range = {});

/// "door_opening", "door_opening_stepwise", with "_full_dynamics" when full_dynamics.
std::string DoorOpeningName(DoorStiffnessMethod method, bool full_dynamics);

std::unique_ptr<Diagram> BuildDoorOpening(const DoorOpeningOptions& options);

/// The schedule of each method (paper 001, footnote 3).
AdaptationSchedule DoorSchedule(DoorStiffnessMethod method);

/// The registered entry of a method ("door_opening", "door_opening_stepwise"; with
/// full_dynamics "door_opening_full_dynamics", "door_opening_stepwise_full_dynamics").
DiagramEntry DoorOpeningEntry(DoorStiffnessMethod method, bool full_dynamics = false);

}  // namespace handsim
