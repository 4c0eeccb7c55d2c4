// PoseSpringDamper: a rigid body held at a reference pose by a six-axis spring and damper -- the
// grasp of paper 002's human demonstrator (section IV.A), who holds the object with some
// stiffness while another person perturbs it. With e_p = R_r^T (p - p_r) and e_R = R_r^T
// OrientationError(R, R_r) (the turn back to the reference, 2 sin(theta / 2) about its axis),
// both in the reference's axes, and the velocities likewise,
//
//   f = -R_r (K_t e_p + D_t R_r^T v),   tau = R_r (K_r e_R - D_r R_r^T w),
//
// the wrench on the body (world axes, the torque about its centre of mass) for a FreeBody's
// "contact_wrench". K and D are diagonal in the reference's axes, so an anisotropic grasp keeps
// its principal directions on the object.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

struct PoseSpringDamperOptions {
  Vector stiffness = Vector::Constant(6, 100);  ///< [N/m x3, N*m/rad x3], >= 0
  Vector damping = Vector::Constant(6, 1);      ///< [N*s/m x3, N*m*s/rad x3], >= 0
  /// p_r (3) [m] and the unit quaternion w, x, y, z (4) of R_r (normalised when used).
  Vector reference = (Vector(7) << 0, 0, 0, 1, 0, 0, 0).finished();
};

class PoseSpringDamper final : public LeafSystem {
 public:
  /// Inputs "pose" (7) = [p [m]; w, x, y, z] and "velocity" (6) = [v; w] [m/s, rad/s], world axes
  /// (a FreeBody's outputs). Output "wrench" (6) [N, N*m], world axes. Parameters "stiffness",
  /// "damping" (6 each) and "reference" (7) as in the options. Throws DiagramError for sizes or
  /// a zero quaternion, naming the option.
  explicit PoseSpringDamper(const PoseSpringDamperOptions& options = {});

 private:
  void CalcWrench(const Context& context, VectorView wrench) const;
  ParameterIndex stiffness_, damping_, reference_;
};

}  // namespace handsim
