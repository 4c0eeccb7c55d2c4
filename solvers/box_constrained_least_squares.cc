#include "solvers/box_constrained_least_squares.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/QR>

namespace handsim::solvers {
namespace {

[[noreturn]] void Fail(const std::string& what) {
  throw std::invalid_argument("handsim::solvers::SolveBoxConstrainedLeastSquares: " + what);
}

std::string Number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

Eigen::VectorXd SolveBoxConstrainedLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                                const Eigen::VectorXd& lower,
                                                const Eigen::VectorXd& upper) {
  const Eigen::Index n = A.cols();
  if (b.size() != A.rows() || lower.size() != n || upper.size() != n)
    Fail("A is " + std::to_string(A.rows()) + " x " + std::to_string(n) + " but b has " +
                std::to_string(b.size()) + " rows and the bounds " + std::to_string(lower.size()) +
                ", " + std::to_string(upper.size()));
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(lower[i] <= upper[i]))
      Fail("bound " + std::to_string(i) + ": lower " + Number(lower[i]) + " > upper " +
                  Number(upper[i]));
  enum State { kFree, kAtLower, kAtUpper };
  std::vector<State> state(n, kFree);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  {  // Start from the unconstrained solution clipped to the box.
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if (qr.rank() < n) Fail("A must have full column rank");
    x = qr.solve(b);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (x[i] <= lower[i]) {
      x[i] = lower[i];
      state[i] = kAtLower;
    } else if (x[i] >= upper[i]) {
      x[i] = upper[i];
      state[i] = kAtUpper;
    }
  }
  const double gradient_tolerance = 1e-13 * (A.norm() * (b.norm() + A.norm() * x.norm()) + 1e-300);
  const int max_steps = static_cast<int>(20 * n + 20);
  for (int step = 0; step < max_steps; ++step) {
    // Minimise over the free variables with the bound ones held; step back into the box when
    // the minimiser leaves it, binding the variable that hits its bound first.
    for (int inner = 0; inner <= n; ++inner) {
      std::vector<Eigen::Index> free;
      for (Eigen::Index i = 0; i < n; ++i)
        if (state[i] == kFree) free.push_back(i);
      if (free.empty()) break;
      Eigen::VectorXd rhs = b;
      for (Eigen::Index i = 0; i < n; ++i)
        if (state[i] != kFree) rhs -= A.col(i) * x[i];
      Eigen::MatrixXd A_free(A.rows(), static_cast<Eigen::Index>(free.size()));
      for (std::size_t k = 0; k < free.size(); ++k) A_free.col(k) = A.col(free[k]);
      const Eigen::VectorXd z = A_free.colPivHouseholderQr().solve(rhs);
      double alpha = 1;
      Eigen::Index blocking = -1;
      for (std::size_t k = 0; k < free.size(); ++k) {
        const Eigen::Index i = free[k];
        const double d = z[k] - x[i];
        double a = 1;
        if (z[k] < lower[i]) a = (lower[i] - x[i]) / d;
        if (z[k] > upper[i]) a = (upper[i] - x[i]) / d;
        if (a < alpha) {
          alpha = std::max(a, 0.0);
          blocking = i;
        }
      }
      for (std::size_t k = 0; k < free.size(); ++k) x[free[k]] += alpha * (z[k] - x[free[k]]);
      if (blocking < 0) break;
      x[blocking] =
          z[std::find(free.begin(), free.end(), blocking) - free.begin()] < lower[blocking]
              ? lower[blocking]
              : upper[blocking];
      state[blocking] = x[blocking] == lower[blocking] ? kAtLower : kAtUpper;
    }
    // Optimality: no bound variable wants to move into the box.
    const Eigen::VectorXd descent = A.transpose() * (b - A * x);  // minus the gradient / 2
    Eigen::Index worst = -1;
    double worst_violation = gradient_tolerance;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (lower[i] == upper[i]) continue;
      const double v = state[i] == kAtLower ? descent[i] : state[i] == kAtUpper ? -descent[i] : 0;
      if (v > worst_violation) {
        worst_violation = v;
        worst = i;
      }
    }
    if (worst < 0) break;
    state[worst] = kFree;
  }
  return x;
}

}  // namespace handsim::solvers
