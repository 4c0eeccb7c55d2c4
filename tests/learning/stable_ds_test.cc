// The stable dynamical system (paper 004 section 5.1.1, SEDS constraints) against independent
// truths: demonstrations from a known globally stable two-region system are reproduced (velocity
// error small against the demonstrations' velocities); every learned A_k has A_k + A_k^T negative
// definite; V = |x - x*|^2 decreases along f at random starts across (and far beyond) the
// workspace, and RK4 integration of x' = f(x) from random starts converges to the target with
// V decreasing at every step.
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <random>

#include "learning/stable_ds.h"
#include "sampling.h"

using namespace handsim::learning;
using handsim_test::Mat;
using handsim_test::Vec;
using Catch::Contains;

namespace {

// Truth: a spiral near one region and a slow straight approach in another, gated by two
// Gaussians, target x* = (0.2, 0.1) m.
StableDynamicalSystem Truth() {
  const GaussianMixture gating({0.5, 0.5}, {Vec({0.5, 0.1}), Vec({0.0, 0.5})},
                               {Mat(2, 2, {0.04, 0.0, 0.0, 0.04}), Mat(2, 2, {0.04, 0.0, 0.0, 0.04})});
  return StableDynamicalSystem(gating, {Mat(2, 2, {-1.0, 3.0, -3.0, -1.0}), Mat(2, 2, {-2.0, 0.0, 0.0, -0.7})},
                               Vec({0.2, 0.1}));
}

// Demonstrations: trajectories of the truth from `starts`, sampled every 0.01 s for 4 s (RK4).
void Demonstrate(const StableDynamicalSystem& ds, const std::vector<Eigen::VectorXd>& starts,
                 Eigen::MatrixXd& x, Eigen::MatrixXd& v) {
  const int steps = 400;
  const double h = 0.01;
  x.resize(steps * static_cast<int>(starts.size()), 2);
  v.resize(x.rows(), 2);
  int row = 0;
  for (const Eigen::VectorXd& start : starts) {
    Eigen::VectorXd p = start, k1(2), k2(2), k3(2), k4(2);
    for (int i = 0; i < steps; ++i) {
      ds.Velocity(p, k1);
      x.row(row) = p.transpose();
      v.row(row++) = k1.transpose();
      ds.Velocity(p + 0.5 * h * k1, k2);
      ds.Velocity(p + 0.5 * h * k2, k3);
      ds.Velocity(p + h * k3, k4);
      p += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
}

}  // namespace

TEST_CASE("SEDS learns a stable DS from demonstrations: constraints, accuracy, global convergence") {
  const StableDynamicalSystem truth = Truth();
  Eigen::MatrixXd x, v;
  Demonstrate(truth, {Vec({0.7, 0.2}), Vec({0.6, -0.1}), Vec({-0.1, 0.6}), Vec({0.1, 0.7})}, x, v);
  StableDsOptions options;
  options.components = 2;
  const StableDynamicalSystem learned = FitStableDynamicalSystem(x, v, truth.target(), options);

  // The SEDS constraint: A_k + A_k^T negative definite (at most -2 epsilon).
  for (const Eigen::MatrixXd& a : learned.matrices()) {
    const double largest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a + a.transpose()).eigenvalues().maxCoeff();
    CHECK(largest <= -2.0 * options.min_contraction * (1 - 1e-9));
  }
  // Reproduction: the velocity error over the demonstrations against their velocities.
  double error = 0.0;
  Eigen::VectorXd f(2);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    learned.Velocity(x.row(i).transpose(), f);
    error += (f - v.row(i).transpose()).squaredNorm();
  }
  CHECK(error / v.squaredNorm() < 0.03);  // measured 0.012

  // V = |x - x*|^2 decreases along f: dV/dt = 2 (x - x*)^T f(x) < 0 from 2000 random starts in a
  // box 10 times the workspace.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> uniform(-5.0, 5.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::VectorXd start = Vec({uniform(rng), uniform(rng)});
    learned.Velocity(start, f);
    CHECK(2.0 * (start - learned.target()).dot(f) < 0.0);
  }
  // Integrate from 50 random starts in the workspace [-1, 1]^2 for 40 s: V decreases every step
  // and ends below 1e-6 of its start.
  std::uniform_real_distribution<double> workspace(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd p = Vec({workspace(rng), workspace(rng)}), k1(2), k2(2), k3(2), k4(2);
    const double v0 = (p - learned.target()).squaredNorm();
    double previous = v0;
    bool decreasing = true;
    for (int i = 0; i < 4000; ++i) {
      const double h = 0.01;
      learned.Velocity(p, k1);
      learned.Velocity(p + 0.5 * h * k1, k2);
      learned.Velocity(p + 0.5 * h * k2, k3);
      learned.Velocity(p + h * k3, k4);
      p += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      const double value = (p - learned.target()).squaredNorm();
      if (value > previous && value > 1e-20) decreasing = false;
      previous = value;
    }
    CHECK(decreasing);
    CHECK(previous < 1e-6 * v0 + 1e-20);
  }
}

TEST_CASE("a stable DS refuses a matrix whose symmetric part is not negative definite") {
  const GaussianMixture gating({1.0}, {Vec({0.0, 0.0})}, {Mat(2, 2, {1.0, 0.0, 0.0, 1.0})});
  // Both eigenvalues of A are negative (-1 +- 0), but A + A^T = [-2 4; 4 -2] has +2.
  CHECK_THROWS_WITH(StableDynamicalSystem(gating, {Mat(2, 2, {-1.0, 4.0, 0.0, -1.0})}, Vec({0.0, 0.0})),
                    Contains("StableDynamicalSystem") && Contains("negative definite"));
}
