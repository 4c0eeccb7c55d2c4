// GravityCompensation: tau = g(q) for a RobotModel -- the torques that hold a robot still -- as a
// block with its own model (which may differ from the plant's, to study model errors). It lives
// in plants/robots rather than blocks/ because it needs RobotModel, and handsim_blocks is below
// handsim_plants.
#pragma once

#include <memory>

#include "framework/leaf_system.h"
#include "plants/robots/robot_model.h"

namespace handsim {

class GravityCompensation final : public LeafSystem {
 public:
  /// Input "q" (n) [rad]; output "torque" (n) [N*m] = g(q), from each subtree's mass and
  /// centre of mass (RobotModel::GravityTorque). Parameter "gravity" (3) [m/s^2] in the base frame.
  explicit GravityCompensation(std::shared_ptr<const RobotModel> model,
                               const Eigen::Vector3d& gravity = Eigen::Vector3d(0, 0, -9.81));

 private:
  struct Workspace {
    RobotEvaluation scratch;
  };
  void CalcTorque(const Context& context, VectorView torque) const;

  std::shared_ptr<const RobotModel> model_;
  ParameterIndex gravity_;
  RecordIndex workspace_;  ///< a per-Context record: scratch space, not state
};

}  // namespace handsim
