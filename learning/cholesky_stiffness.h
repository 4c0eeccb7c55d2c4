// The Cholesky vector of a 3 x 3 stiffness (paper 004 eq 15): K = L^T L with L upper triangular,
//   L = [L1 L2 L3; 0 L4 L5; 0 0 L6],  l = [L1, ..., L6]^T.
// Regressing l instead of K's entries makes every regressed stiffness symmetric positive
// semidefinite by construction (positive definite when L1, L4, L6 are nonzero). Units: K in N/m
// (or N*m/rad), l in sqrt(N/m).
#pragma once

#include <Eigen/Core>

namespace handsim::learning {

using CholeskyVector = Eigen::Matrix<double, 6, 1>;

/// l of a symmetric positive definite K (diagonal of L positive, so l is unique). Throws
/// std::invalid_argument if K is not symmetric positive definite.
CholeskyVector CholeskyVectorFromStiffness(const Eigen::Matrix3d& stiffness);

/// K = L^T L (paper 004 eq 15) for any l. No allocation.
Eigen::Matrix3d StiffnessFromCholeskyVector(const Eigen::Ref<const Eigen::VectorXd>& l);

}  // namespace handsim::learning
