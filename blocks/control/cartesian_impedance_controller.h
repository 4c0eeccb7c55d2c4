// CartesianImpedanceController: the impedance law the papers' arms and hands share,
//
//   tau = J^T (K e - D v) + tau_F,   e = [p_d - p; e_R],   e_R = 1/2 sum_i r_i x r_d,i
//
// sampled every `period` and held (a digital controller board), or continuous for period 0 (an
// analogue law: no discrete updates, which an implicit integrator would restart at). p, R (columns r_i), the frame's
// spatial velocity v = [v; w] and its Jacobian J come from one input laid out as a
// RigidBodyTreePlant frame output; e_R is the rotation error in base axes (angle * axis for small
// errors). The gains are inputs, so that a learned or scheduled stiffness can drive them.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

class CartesianImpedanceController final : public LeafSystem {
 public:
  /// Inputs: "frame" (18 + 6n) = [p (3) [m]; R (9, column-major); v (6) [m/s, rad/s]; J (6 x n,
  /// column-major)], "pose_d" (12) = [p_d (3) [m]; R_d (9, column-major)], "stiffness" (6) =
  /// diagonal of K [N/m x3, N*m/rad x3], "damping" (6) = diagonal of D [N*s/m x3, N*m*s/rad x3],
  /// "feedforward" (n) [N*m] (tau_F: gravity compensation, a null-space term). Output "torque"
  /// (n) [N*m], held between samples. `period` [s]: > 0 sampled, 0 continuous (the output then
  /// depends directly on the inputs).
  CartesianImpedanceController(int num_joints, double period);

 private:
  void Update(const Context& context, DiscreteValues* next) const;
  void CalcTorque(const Context& context, VectorView torque) const;
  void CalcLaw(const Context& context, double* tau) const;
  int n_;
  bool sampled_;
};

}  // namespace handsim
