// ObjectImpedanceController: paper 002's object-level impedance for three fingers (eq 4-8). A
// virtual frame (VF) from the three contact points p_i -- origin p_o = mean p_i (eq 7), axes
// r_x = (p_3 - p_1)/|.|, r_z = (p_2 - p_1) x r_x /|.|, r_y = r_z x r_x (eq 8) -- is held at a
// reference x_r by an object wrench f_o = D (xd_r - xd) + K (x_r - x) (eq 4), shared among the
// fingertips with least norm (sum f_i = force, sum (p_i - p_o) x f_i = moment); each fingertip
// also gets its stable-grasp spring f_g,i = K_g,i (|dp_i| - L_i) dp_i / |dp_i|, dp_i = p_o - p_i
// (eq 5); tau = sum_i J_i^T (f_o,i + f_g,i) + tau_F (eq 6). The VF's angular velocity is the
// least-squares rigid motion of the three points; its rotation error is OrientationError(R, R_r)
// (the quaternion of R_r R^T, blocks/control/orientation_error.h). Continuous; the gains are
// inputs, diagonal in the base's axes or, with ImpedanceAxes::kVirtualFrame, in the VF's own
// (K = R_o diag(k) R_o^T, as Algorithm 1's k_ry turns about the VF's y axis).
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

/// The axes in which the diagonal stiffness and damping act.
enum class ImpedanceAxes {
  kBase,          ///< the base's (world) axes
  kVirtualFrame,  ///< the virtual frame's axes r_x, r_y, r_z of eq 8, as they move
};

class ObjectImpedanceController final : public LeafSystem {
 public:
  /// Inputs, for fingertip i = 1, 2, 3: "frame_i" (18 + 6n) laid out as a RigidBodyTreePlant
  /// frame output (its velocity and Jacobian are used) and "point_i" (3) [m], the contact point
  /// (tactile feedback; FingertipContact's point_<tip>). Then "x_r" (12) = [p_r (3) [m]; R_r (9,
  /// column-major)], "xd_r" (6) [m/s, rad/s], "stiffness" (6) = diagonal of K [N/m x3,
  /// N*m/rad x3], "damping" (6) = diagonal of D, "grasp_stiffness" (3) K_g,i [N/m],
  /// "grasp_distance" (3) L_i [m], "feedforward" (n) [N*m]. Outputs "torque" (n) [N*m] and
  /// "virtual_frame" (12) = [p_o; R_o column-major]. `axes` says in which axes the diagonals
  /// of "stiffness" and "damping" act.
  explicit ObjectImpedanceController(int num_joints, ImpedanceAxes axes = ImpedanceAxes::kBase);

  struct VirtualFrame {
    Eigen::Vector3d origin;
    Eigen::Matrix3d rotation;
  };
  /// Eq 7-8 for contact points p1, p2, p3.
  static VirtualFrame ComputeVirtualFrame(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                                          const Eigen::Vector3d& p3);

 private:
  void CalcTorque(const Context& context, VectorView torque) const;
  void CalcFrame(const Context& context, VectorView frame) const;
  int n_;
  ImpedanceAxes axes_;
};

}  // namespace handsim
