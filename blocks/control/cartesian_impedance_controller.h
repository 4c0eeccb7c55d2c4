// CartesianImpedanceController: the impedance law the papers' arms and hands share,
//
//   tau = J^T (K e - D v) + tau_F,   e = [p_d - p; e_R],   e_R = 2 sign(eta) eps
//
// sampled every `period` and held (a digital controller board), or continuous for period 0 (an
// analogue law: no discrete updates, which an implicit integrator would restart at). p, R (columns
// r_i), the frame's spatial velocity v = [v; w] and its Jacobian J come from one input laid out as
// a RigidBodyTreePlant frame output; e_R is the rotation error in base axes from the unit
// quaternion (eta, eps) of R_d R^T: 2 sin(theta / 2) about the turn's axis, the shorter way
// (angle * axis for small errors, largest at 180 degrees). The gains are inputs, so that a learned
// or scheduled stiffness can drive them.
//
// Two ways to give the gains (CartesianGains):
//  - kDiagonal: K and D diagonal, both inputs, in base axes (papers 002 and 004's lwr_impedance).
//  - kEigenbasis: paper 004 eq 2-4. K = blkdiag(K_P, K_R) with K_P a full symmetric positive
//    semi-definite 3x3 (base axes) and K_R diagonal about the end-effector's own axes (as the
//    paper defines it); D is computed, not given: D_P = Q (nu Lambda^1/2) Q^T from
//    K_P = Q Lambda Q^T (eq 4b), D_R = nu K_R^1/2 (eq 4c), nu a parameter (paper: 2).
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

enum class CartesianGains {
  kDiagonal,    ///< inputs "stiffness" (6) and "damping" (6): diagonals of K and D, base axes
  kEigenbasis,  ///< input "stiffness" (12) = [K_P (9, column-major); k_R (3)]; D from eq 4
};

class CartesianImpedanceController final : public LeafSystem {
 public:
  /// Inputs: "frame" (18 + 6n) = [p (3) [m]; R (9, column-major); v (6) [m/s, rad/s]; J (6 x n,
  /// column-major)], "pose_d" (12) = [p_d (3) [m]; R_d (9, column-major)], then for kDiagonal
  /// "stiffness" (6) = diagonal of K [N/m x3, N*m/rad x3] and "damping" (6) = diagonal of D
  /// [N*s/m x3, N*m*s/rad x3]; for kEigenbasis "stiffness" (12) = [K_P (9, column-major) [N/m];
  /// k_R (3) [N*m/rad], about the end-effector axes] and no damping input; then "feedforward"
  /// (n) [N*m] (tau_F: gravity compensation, a null-space term). Output "torque" (n) [N*m], held
  /// between samples. `period` [s]: > 0 sampled, 0 continuous (the output then depends directly
  /// on the inputs). kEigenbasis has the parameter "nu" [kg^(1/2)], (0, inf), default 2 (paper
  /// 004): D = nu K^1/2 is critical damping of a 1 kg (or 1 kg*m^2) mass for nu = 2. At run time
  /// a K_P that is not symmetric or has a negative eigenvalue, or a negative k_R, is an error
  /// naming the block.
  CartesianImpedanceController(int num_joints, double period,
                               CartesianGains gains = CartesianGains::kDiagonal);

  CartesianGains gains() const { return gains_; }

 private:
  void Update(const Context& context, DiscreteValues* next) const;
  void CalcTorque(const Context& context, VectorView torque) const;
  void CalcLaw(const Context& context, double* tau) const;
  // The wrench F = K e - D v [N, N*m] (base axes) for the chosen gains.
  void DiagonalWrench(const Context& context, const double* e, const double* v, double* F) const;
  void EigenbasisWrench(const Context& context, const double* R, const double* e, const double* v,
                        double* F) const;
  int n_;
  bool sampled_;
  CartesianGains gains_;
  InputPortIndex frame_, pose_d_, stiffness_, damping_, feedforward_;
  ParameterIndex nu_;
};

}  // namespace handsim
