// FreeBody: a grasped object as a free rigid body (6 dof) with its own mass and inertia, moved by
// the contact forces of the fingertips and by an external wrench (a human's push). State
// [p (3) [m]; quaternion (4) w, x, y, z; v (3) [m/s]; w (3) [rad/s]], p the centre of mass, v and
// w in world axes:
//   p' = v,  q' = 1/2 (0, w) * q,  m v' = f + m g,  I w' = tau - w x I w,  I = R I_body R^T.
// The quaternion is normalised wherever it is read (the integrator lets its norm drift slightly).
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

struct FreeBodyOptions {
  double mass = 0.2;                                       ///< [kg], > 0
  Eigen::Vector3d inertia = Eigen::Vector3d::Constant(1e-4);  ///< principal moments [kg*m^2]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< initial centre of mass [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gravity{0, 0, -9.81};                    ///< [m/s^2]
};

class FreeBody final : public LeafSystem {
 public:
  /// Inputs "contact_wrench" (6) and "external_wrench" (6): [force; torque about the centre of
  /// mass] [N, N*m] in world axes, summed. Outputs "pose" (7) = [p; w, x, y, z] and "velocity"
  /// (6) = [v; w]. Parameters "mass" [kg], "inertia" [kg*m^2] (principal moments, body axes,
  /// triangle inequality checked at construction), "gravity" [m/s^2].
  explicit FreeBody(const FreeBodyOptions& options = {});

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcPose(const Context& context, VectorView pose) const;
  void CalcVelocity(const Context& context, VectorView velocity) const;
  ParameterIndex mass_, inertia_, gravity_;
};

}  // namespace handsim
