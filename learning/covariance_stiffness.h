// Stiffness from perturbation covariance (paper 002 eq 9):
//   K = alpha { 1/N sum_i (x^i - x_r)(x^i - x_r)^T }^-1,
// the covariance taken about the reference x_r (the object's initial and desired pose), NOT about
// the samples' mean: a displacement that persists (a steady push) counts as compliance too.
//
// Units: x in m (translations) and rad (rotations); the covariance in m^2, m*rad, rad^2; alpha in
// J (= N*m, the ratio has the units of energy) so that K comes out in N/m, N/rad, N*m/rad. The
// stiffness is "relative": alpha is set by hand (paper 002 section IV.A).
#pragma once

#include <Eigen/Core>

namespace handsim::learning {

enum class StiffnessForm {
  kFull,      ///< alpha Sigma^-1, principal directions included
  kDiagonal,  ///< K_jj = alpha / Sigma_jj: diagonal in the data's (object) frame, as paper 002 uses
};

/// 1/N sum_i (x^i - x_r)(x^i - x_r)^T. `displacements`: one pose per row (N x d, N >= d), finite.
Eigen::MatrixXd CovarianceAbout(const Eigen::Ref<const Eigen::MatrixXd>& displacements,
                                const Eigen::Ref<const Eigen::VectorXd>& reference);

/// Paper 002 eq 9. alpha > 0 [J]. Throws std::invalid_argument naming the data if there are fewer
/// samples than dimensions, a NaN, or no perturbation along some direction (singular covariance).
Eigen::MatrixXd StiffnessFromPerturbations(const Eigen::Ref<const Eigen::MatrixXd>& displacements,
                                           const Eigen::Ref<const Eigen::VectorXd>& reference,
                                           double alpha, StiffnessForm form = StiffnessForm::kDiagonal);

}  // namespace handsim::learning
