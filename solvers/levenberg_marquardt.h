// Levenberg-Marquardt for a nonlinear least-squares problem with box bounds: min 0.5 ||r(u)||^2
// subject to lower <= u <= upper, each step a bounded linear least-squares problem. A template
// over the residual's size, so that a problem with a fixed number of residuals keeps fixed-size
// Eigen arithmetic (the paper-000 inverse stiffness model: 21 residuals, one per entry of a
// symmetric 6 x 6 matrix). NLopt offers no Levenberg-Marquardt, and its bounded least-squares
// would not use the exact Jacobian the problems here have.
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "solvers/box_constrained_least_squares.h"

namespace handsim::solvers {

struct LevenbergMarquardtOptions {
  int max_iterations = 200;  ///< >= 1
  double tolerance = 1e-12;  ///< stop when a step lowers the cost by less than this, relative
};

struct LevenbergMarquardtResult {
  Eigen::VectorXd u;  ///< the minimiser found, within the bounds
  double cost = 0;    ///< 0.5 ||r(u)||^2 there
  int iterations = 0;
  bool converged = false;  ///< a stationary point within the box, or no step lowers the cost
};

/// Minimises 0.5 ||r(u)||^2 within lower <= u <= upper from `u`. `problem.Residual(u, jac)`
/// returns r(u) as an Eigen::Matrix<double, kResiduals, 1> and, when `jac` is not null, writes
/// dr/du (kResiduals x u.size()) into it. Steps are damped by lambda diag(J^T J) (Marquardt's
/// scaling), lambda / 3 after an accepted step and x 4 after a rejected one.
template <int kResiduals, class Problem>
LevenbergMarquardtResult MinimiseLeastSquares(const Problem& problem, Eigen::VectorXd u,
                                              const Eigen::VectorXd& lower,
                                              const Eigen::VectorXd& upper,
                                              const LevenbergMarquardtOptions& options) {
  using Residual = Eigen::Matrix<double, kResiduals, 1>;
  using Jacobian = Eigen::Matrix<double, kResiduals, Eigen::Dynamic>;
  const auto m = u.size();
  Jacobian jac;
  Residual r = problem.Residual(u, &jac);
  const auto n_residuals = r.size();
  LevenbergMarquardtResult result;
  double cost = 0.5 * r.squaredNorm();
  double lambda = -1;
  for (int it = 0; it < options.max_iterations; ++it) {
    result.iterations = it + 1;
    // Stationary within the box: the projected gradient step is (numerically) zero.
    const Eigen::VectorXd gradient = jac.transpose() * r;
    const Eigen::VectorXd projected = (u - gradient).cwiseMax(lower).cwiseMin(upper) - u;
    if (cost < 1e-30 || projected.template lpNorm<Eigen::Infinity>() <= 1e-14 * (1 + cost)) {
      result.converged = true;
      break;
    }
    const Eigen::VectorXd scale =
        (jac.colwise().squaredNorm().transpose().array() + 1e-12).matrix();
    if (lambda < 0) lambda = 1e-3;
    bool accepted = false;
    while (!accepted && lambda < 1e16) {
      Eigen::MatrixXd A(n_residuals + m, m);
      A.topRows(n_residuals) = jac;
      A.bottomRows(m) = (lambda * scale).cwiseSqrt().asDiagonal();
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n_residuals + m);
      rhs.head(n_residuals) = -r;
      const Eigen::VectorXd step = SolveBoxConstrainedLeastSquares(A, rhs, lower - u, upper - u);
      const Eigen::VectorXd u_try = (u + step).cwiseMax(lower).cwiseMin(upper);
      Jacobian jac_try;
      const Residual r_try = problem.Residual(u_try, &jac_try);
      const double cost_try = 0.5 * r_try.squaredNorm();
      if (cost_try < cost) {
        const double decrease = cost - cost_try;
        u = u_try;
        r = r_try;
        jac = jac_try;
        lambda = std::max(lambda / 3, 1e-12);
        accepted = true;
        if (decrease <= options.tolerance * cost_try || cost_try < 1e-30) {
          cost = cost_try;
          result.converged = true;
          break;
        }
        cost = cost_try;
      } else {
        lambda *= 4;
      }
    }
    if (result.converged) break;
    if (!accepted) {  // no step lowers the cost: a (numerical) minimum
      result.converged = true;
      break;
    }
  }
  result.u = u;
  result.cost = cost;
  return result;
}

}  // namespace handsim::solvers
