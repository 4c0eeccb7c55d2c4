// FingerStiffnessCapability: the stiffness capability of each finger of a grasp along a task
// direction (paper 001, eq 3 with eq 5) from the joint stiffness the hand realises, and the
// collective capability of the fingers, combined as eq 7 combines their behaviours
// (1 / sigma_collective = sum_i 1 / sigma_i). The grasp configuration is fixed (the paper's
// assumption), so each finger's Jacobian is given once.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

struct CapabilityFinger {
  std::string name;          ///< names its output "sigma_<name>"
  Eigen::MatrixXd jacobian;  ///< 3 x m translational Jacobian at the grasp [m/rad]
  std::vector<int> joints;   ///< its m joints: entries of the input "joint_stiffness"
};

class FingerStiffnessCapability final : public LeafSystem {
 public:
  /// Input "joint_stiffness" (num_joints) [N*m/rad] (> 0). Outputs "sigma" (fingers) [N/m]
  /// (also one "sigma_<name>" (1) per finger):
  /// sigma_i = 1 / ||C_i x|| with C_i = J_i K_q,i^-1 J_i^T the finger's compliance and x the unit
  /// task direction (0 when x leaves the plane the finger can move its tip in), and
  /// "collective_sigma" (1) [N/m]. Throws DiagramError for a zero direction or a joint index
  /// outside the input.
  FingerStiffnessCapability(const std::vector<CapabilityFinger>& fingers, int num_joints,
                            const Eigen::Vector3d& direction);

  /// sigma of finger i [N/m] for the joint stiffnesses k_q [N*m/rad].
  double Sigma(int finger, const ConstVectorView& k_q) const;

 private:
  void CalcAll(const Context& context, VectorView y) const;
  std::vector<CapabilityFinger> fingers_;
  Eigen::Vector3d direction_;
};

}  // namespace handsim
