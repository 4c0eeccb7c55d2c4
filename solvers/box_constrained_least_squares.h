// Bounded linear least squares: min ||A x - b||^2 subject to lower <= x <= upper, for small dense
// problems (the step of a box-constrained Levenberg-Marquardt, a fit with physical bounds).
#pragma once

#include <Eigen/Core>

namespace handsim::solvers {

/// min ||A x - b||^2 subject to lower <= x <= upper (element-wise), A of full column rank: an
/// active-set method (Lawson-Hanson's NNLS generalised to two-sided bounds), exact in a finite
/// number of steps. Dense: small problems only. Throws std::invalid_argument for sizes that do
/// not match, a bound with lower > upper, or A without full column rank.
Eigen::VectorXd SolveBoxConstrainedLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                                const Eigen::VectorXd& lower,
                                                const Eigen::VectorXd& upper);

}  // namespace handsim::solvers
