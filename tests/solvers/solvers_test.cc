// The general solvers (solvers/): bounded linear least squares on problems worked out by hand,
// and the box-constrained Levenberg-Marquardt on Rosenbrock's problem, whose minima with and
// without a bound are known in closed form.
#include <catch2/catch.hpp>
#include <stdexcept>

#include "solvers/box_constrained_least_squares.h"
#include "solvers/levenberg_marquardt.h"

namespace handsim::solvers {
namespace {

// r(u) = (10 (u2 - u1^2), 1 - u1): 0.5 |r|^2 is Rosenbrock's function / 2, minimum 0 at (1, 1).
struct Rosenbrock {
  Eigen::Vector2d Residual(const Eigen::VectorXd& u,
                           Eigen::Matrix<double, 2, Eigen::Dynamic>* jac) const {
    if (jac != nullptr) {
      jac->resize(2, 2);
      *jac << -20 * u[0], 10, -1, 0;
    }
    return {10 * (u[1] - u[0] * u[0]), 1 - u[0]};
  }
};

}  // namespace

TEST_CASE("bounded least squares solves small problems worked out by hand") {
  // min (x1 - 2)^2 + (x2 + 1)^2 + (x1 + x2 - 3)^2: unconstrained at (8/3, -1/3).
  Eigen::MatrixXd A(3, 2);
  A << 1, 0, 0, 1, 1, 1;
  const Eigen::Vector3d b(2, -1, 3);
  Eigen::VectorXd x =
      SolveBoxConstrainedLeastSquares(A, b, Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, 10));
  CHECK(x[0] == Approx(8.0 / 3));
  CHECK(x[1] == Approx(-1.0 / 3));
  // In [0, 1]^2: x1 = 1 at its bound, then x2 minimises (x2 + 1)^2 + (x2 - 2)^2: x2 = 1/2.
  x = SolveBoxConstrainedLeastSquares(A, b, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  CHECK(x[0] == Approx(1.0));
  CHECK(x[1] == Approx(0.5));
  // x2 >= 0 only: x2 = 0 at its bound, x1 minimises (x1 - 2)^2 + (x1 - 3)^2: x1 = 5/2.
  x = SolveBoxConstrainedLeastSquares(A, b, Eigen::Vector2d(-10, 0), Eigen::Vector2d(10, 10));
  CHECK(x[0] == Approx(2.5));
  CHECK(x[1] == Approx(0.0).margin(1e-15));
}

TEST_CASE("bounded least squares refuses mismatched sizes, crossed bounds and rank deficiency") {
  Eigen::MatrixXd A(2, 2);
  A << 1, 1, 1, 1;  // rank 1
  const Eigen::Vector2d b(1, 2), lo(-1, -1), hi(1, 1);
  CHECK_THROWS_WITH(SolveBoxConstrainedLeastSquares(A, b, lo, hi),
                    Catch::Contains("full column rank"));
  CHECK_THROWS_WITH(SolveBoxConstrainedLeastSquares(Eigen::MatrixXd::Identity(2, 2), b, hi, lo),
                    Catch::Contains("lower 1 > upper -1"));
  CHECK_THROWS_AS(SolveBoxConstrainedLeastSquares(Eigen::MatrixXd::Identity(3, 2), b, lo, hi),
                  std::invalid_argument);
}

TEST_CASE("Levenberg-Marquardt finds Rosenbrock's minimum, and the bound's minimum with a bound") {
  const Rosenbrock problem;
  const LevenbergMarquardtOptions options{500, 1e-15};
  LevenbergMarquardtResult r = MinimiseLeastSquares<2>(
      problem, Eigen::Vector2d(-1.2, 1), Eigen::Vector2d(-5, -5), Eigen::Vector2d(5, 5), options);
  CHECK(r.converged);
  CHECK(r.u[0] == Approx(1).epsilon(1e-8));
  CHECK(r.u[1] == Approx(1).epsilon(1e-8));
  CHECK(r.cost < 1e-20);
  // With u1 <= 0.5 the cost is at least (1 - u1)^2 / 2 >= 0.125, reached at (0.5, 0.25) only.
  r = MinimiseLeastSquares<2>(problem, Eigen::Vector2d(-1.2, 1), Eigen::Vector2d(-5, -5),
                              Eigen::Vector2d(0.5, 5), options);
  CHECK(r.converged);
  CHECK(r.u[0] == 0.5);
  CHECK(r.u[1] == Approx(0.25).epsilon(1e-8));
  CHECK(r.cost == Approx(0.125).epsilon(1e-10));
}

}  // namespace handsim::solvers
