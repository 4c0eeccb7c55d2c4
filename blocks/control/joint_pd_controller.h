// JointPdController: tau = Kp (q_d - q) + Kd (qd_d - qd) + tau_F per joint, with the gains as
// inputs (varying gains: a learned or scheduled stiffness drives them), continuous.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

class JointPdController final : public LeafSystem {
 public:
  /// Inputs "q", "qd", "q_d", "qd_d" (n) [rad, rad/s], "kp" (n) [N*m/rad], "kd" (n)
  /// [N*m*s/rad], "feedforward" (n) [N*m]. Output "torque" (n) [N*m].
  explicit JointPdController(int num_joints);

 private:
  void CalcTorque(const Context& context, VectorView torque) const;
  int n_;
};

}  // namespace handsim
