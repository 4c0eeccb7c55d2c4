// JointPdController: tau = Kp (q_d - q) + Kd (qd_d - qd) + tau_F per joint, with the gains as
// inputs (varying gains: a learned or scheduled stiffness drives them), continuous.
// With JointDamping::kFromStiffness it is paper 004's eq 5-6: only the stiffness K (diagonal) is
// an input and the damping follows it, D = nu K^1/2 per joint.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

enum class JointDamping {
  kInput,          ///< inputs "kp" and "kd"
  kFromStiffness,  ///< input "kp" only; kd = nu sqrt(kp) (paper 004 eq 6)
};

class JointPdController final : public LeafSystem {
 public:
  /// Inputs "q", "qd", "q_d", "qd_d" (n) [rad, rad/s], "kp" (n) [N*m/rad], "kd" (n)
  /// [N*m*s/rad] (kInput only), "feedforward" (n) [N*m]. Output "torque" (n) [N*m].
  /// kFromStiffness has the parameter "nu" (n) [kg^(1/2)*m], (0, inf), default 2 per joint (paper
  /// 004; critical damping of a 1 kg*m^2 joint inertia; 2 zeta sqrt(M_ii) damps joint i of
  /// inertia M_ii with ratio zeta); a negative kp is then an error naming the block.
  /// `nu`: the default of "nu" (n elements, each > 0; empty: 2 per joint).
  explicit JointPdController(int num_joints, JointDamping damping = JointDamping::kInput,
                             const Vector& nu = Vector());

 private:
  void CalcTorque(const Context& context, VectorView torque) const;
  int n_;
  JointDamping damping_;
  InputPortIndex q_, qd_, q_d_, qd_d_, kp_, kd_, feedforward_;
  ParameterIndex nu_;
};

}  // namespace handsim
