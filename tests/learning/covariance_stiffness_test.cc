// Stiffness from perturbation covariance (paper 002 eq 9) against a hand computation and against
// sampling theory: the displacements of a damped spring with a known anisotropic K under white-
// noise forces have the stationary covariance (q / (2 d)) K^-1, so eq 9 with alpha = q / (2 d) must
// return K (within 5 %, the order of its axes exactly).
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <limits>
#include <random>

#include "learning/covariance_stiffness.h"
#include "sampling.h"

using namespace handsim::learning;
using handsim_test::Mat;
using handsim_test::Vec;
using Catch::Contains;

namespace {

// The overdamped spring d x' = -K x + w (inertia negligible), w white noise of intensity q
// [N^2 s], sampled every h seconds with the exact discretisation: x_{n+1} = Phi x_n + e_n,
// Phi = exp(-A h), A = K / d, Cov e = (q / d^2) (2 A)^-1 (I - Phi^2) (closed form since A is
// symmetric). Its stationary covariance is (q / d^2) (2 A)^-1 = (q / (2 d)) K^-1.
Eigen::MatrixXd SpringDisplacements(const Eigen::Matrix3d& k, double d, double q, double h, int n,
                                    std::uint64_t seed) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(k / d);
  const Eigen::Matrix3d v = eigen.eigenvectors();
  const Eigen::Array3d lambda = eigen.eigenvalues().array();
  const Eigen::Matrix3d phi = v * (-lambda * h).exp().matrix().asDiagonal() * v.transpose();
  const Eigen::Array3d noise_variance = q / (d * d) / (2.0 * lambda) * (1.0 - (-2.0 * lambda * h).exp());
  const Eigen::Matrix3d noise_factor = v * noise_variance.sqrt().matrix().asDiagonal();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::MatrixXd samples(n, 3);
  for (int i = -100; i < n; ++i) {  // 100 steps of burn-in from rest
    const Eigen::Vector3d z(normal(rng), normal(rng), normal(rng));
    x = phi * x + noise_factor * z;
    if (i >= 0) samples.row(i) = x.transpose();
  }
  return samples;
}

}  // namespace

TEST_CASE("the covariance is taken about x_r, not the sample mean (hand computation)") {
  // Samples (1,0) (3,0) (2,1) (2,-1): about their mean (2,0) the covariance is diag(0.5, 0.5);
  // about x_r = (0,0): xx = (1 + 9 + 4 + 4) / 4 = 4.5, xy = (0 + 0 + 2 - 2) / 4 = 0, yy = 0.5.
  const Eigen::MatrixXd x = Mat(4, 2, {1, 0, 3, 0, 2, 1, 2, -1});
  CHECK((CovarianceAbout(x, Vec({0, 0})) - Mat(2, 2, {4.5, 0, 0, 0.5})).norm() < 1e-15);
  CHECK((CovarianceAbout(x, Vec({2, 0})) - Mat(2, 2, {0.5, 0, 0, 0.5})).norm() < 1e-15);
  const Eigen::MatrixXd k = StiffnessFromPerturbations(x, Vec({0, 0}), 3.0, StiffnessForm::kFull);
  CHECK((k - Mat(2, 2, {3.0 / 4.5, 0, 0, 6.0})).norm() < 1e-14);
}

TEST_CASE("a simulated spring under white-noise forces gives K / alpha within 5 % (full matrix)") {
  // Anisotropic K [N/m] with rotated principal axes 800 > 300 > 60.
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  const Eigen::Matrix3d k = rotation * Eigen::Vector3d(800, 300, 60).asDiagonal() * rotation.transpose();
  const double d = 20.0, q = 0.5;  // damping [N s/m], force noise intensity [N^2 s]
  // h = 0.2 s: 0.6 of the slowest time constant d / 60, so the samples are nearly independent.
  const Eigen::MatrixXd x = SpringDisplacements(k, d, q, 0.2, 100000, 3);
  const double alpha = q / (2.0 * d);  // [J]
  const Eigen::MatrixXd estimate = StiffnessFromPerturbations(x, Eigen::Vector3d::Zero(), alpha,
                                                             StiffnessForm::kFull);
  CHECK((estimate - k).norm() < 0.05 * k.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(estimate);
  const Eigen::Vector3d expected_eigenvalues(60, 300, 800);
  for (int i = 0; i < 3; ++i) {
    CHECK(eigen.eigenvalues()[i] == Approx(expected_eigenvalues[i]).epsilon(0.05));
    // the same axes, in the same order: the i-th eigenvector of the estimate against the truth's
    const Eigen::Vector3d axis = rotation.col(2 - i);
    CHECK(std::abs(eigen.eigenvectors().col(i).dot(axis)) > 0.99);
  }
}

TEST_CASE("diagonal in the object frame: per-axis K_jj / alpha within 5 %, axes in order") {
  const Eigen::Matrix3d k = Eigen::Vector3d(20, 240, 30).asDiagonal();  // paper 002's glass, N/m
  const double d = 4.0, q = 0.2;
  const Eigen::MatrixXd x = SpringDisplacements(k, d, q, 0.3, 100000, 8);
  const Eigen::MatrixXd estimate =
      StiffnessFromPerturbations(x, Eigen::Vector3d::Zero(), q / (2.0 * d), StiffnessForm::kDiagonal);
  CHECK(estimate(0, 1) == 0.0);
  for (int i = 0; i < 3; ++i) CHECK(estimate(i, i) == Approx(k(i, i)).epsilon(0.05));
  CHECK(estimate(1, 1) > estimate(2, 2));
  CHECK(estimate(2, 2) > estimate(0, 0));
}

TEST_CASE("covariance stiffness refuses bad data naming the learner and the data") {
  CHECK_THROWS_WITH(StiffnessFromPerturbations(Mat(2, 3, {1, 2, 3, 4, 5, 6}), Vec({0, 0, 0}), 1.0),
                    Contains("StiffnessFromPerturbations") && Contains("displacements") &&
                        Contains("2 samples"));
  Eigen::MatrixXd planar = Eigen::MatrixXd::Random(100, 3);
  planar.col(2).setZero();  // never perturbed along z
  CHECK_THROWS_WITH(StiffnessFromPerturbations(planar, Vec({0, 0, 0}), 1.0),
                    Contains("singular") && Contains("displacements"));
  planar(4, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(StiffnessFromPerturbations(planar, Vec({0, 0, 0}), 1.0), Contains("row 4"));
  CHECK_THROWS_WITH(StiffnessFromPerturbations(Eigen::MatrixXd::Random(10, 2), Vec({0, 0}), -1.0),
                    Contains("alpha"));
}
