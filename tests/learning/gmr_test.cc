// Gaussian mixture regression against closed forms: on a hand-built mixture it equals the
// conditional Gaussian written out by hand (eq 19-22: weights, mean and covariance); on one
// component fitted by EM it is the least-squares linear regression (normal equations); the
// limited generalisation of eq 24-26 equals plain GMR at a component mean and as c grows, returns
// to m_b far from the data, matches eq 24 written out by hand, and is not unit-invariant while
// plain GMR is.
#include "learning/gmr.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <utility>

#include "learning/cholesky_stiffness.h"
#include "sampling.h"

using namespace handsim::learning;
using handsim_test::Mat;
using handsim_test::Vec;

namespace {

double Normal1(double x, double mean, double variance) {
  return std::exp(-0.5 * (x - mean) * (x - mean) / variance) / std::sqrt(2 * std::numbers::pi * variance);
}

// A hand-built (x, y) mixture in 2-D: component k has mean (mx, my), covariance [sxx sxy; sxy syy].
struct Hand {
  double w, mx, my, sxx, sxy, syy;
};
const Hand kHand[2] = {{0.4, 0.0, 1.0, 0.5, 0.2, 0.4}, {0.6, 2.0, -1.0, 1.0, -0.6, 0.9}};

GaussianMixture HandMixture() {
  std::vector<double> w;
  std::vector<Eigen::VectorXd> m;
  std::vector<Eigen::MatrixXd> c;
  for (const Hand& h : kHand) {
    w.push_back(h.w);
    m.push_back(Vec({h.mx, h.my}));
    c.push_back(Mat(2, 2, {h.sxx, h.sxy, h.sxy, h.syy}));
  }
  return GaussianMixture(w, m, c);
}

}  // namespace

TEST_CASE("GMR on a hand-built mixture equals the closed-form conditional Gaussian") {
  const GaussianMixtureRegression gmr(HandMixture(), 1);
  for (double x : {-1.0, 0.3, 1.0, 2.5, 4.0}) {
    // Closed form: weights pi_k N(x; mx, sxx) normalised; means my + sxy / sxx (x - mx); variances
    // syy - sxy^2 / sxx; the mixture's variance sum w (v + mu^2) - mean^2.
    double a[2], mu[2], v[2];
    for (int k = 0; k < 2; ++k) {
      a[k] = kHand[k].w * Normal1(x, kHand[k].mx, kHand[k].sxx);
      mu[k] = kHand[k].my + kHand[k].sxy / kHand[k].sxx * (x - kHand[k].mx);
      v[k] = kHand[k].syy - kHand[k].sxy * kHand[k].sxy / kHand[k].sxx;
    }
    const double w0 = a[0] / (a[0] + a[1]), w1 = a[1] / (a[0] + a[1]);
    const double mean = w0 * mu[0] + w1 * mu[1];
    const double variance = w0 * (v[0] + mu[0] * mu[0]) + w1 * (v[1] + mu[1] * mu[1]) - mean * mean;
    Eigen::VectorXd weights(2), y(1);
    Eigen::MatrixXd cov(1, 1);
    gmr.ComponentWeights(Vec({x}), weights);
    CHECK(weights[0] == Approx(w0).epsilon(1e-12));
    gmr.PredictWithCovariance(Vec({x}), y, cov);
    CHECK(y[0] == Approx(mean).epsilon(1e-12).margin(1e-14));
    CHECK(cov(0, 0) == Approx(variance).epsilon(1e-12));
    Eigen::VectorXd y_only(1);
    gmr.Predict(Vec({x}), y_only);
    CHECK(y_only[0] == Approx(mean).epsilon(1e-12).margin(1e-14));
  }
}

TEST_CASE("GMR on one component fitted by EM is least-squares linear regression") {
  // y = B x + b + noise, x in R^2, y in R^2.
  std::mt19937_64 rng(8);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 500;
  Eigen::MatrixXd data(n, 4);
  for (int i = 0; i < n; ++i) {
    const double x0 = normal(rng), x1 = 2.0 * normal(rng);
    data.row(i) << x0, x1, 1.5 * x0 - 0.5 * x1 + 0.3 + 0.2 * normal(rng),
        -x0 + 0.1 * x1 - 2.0 + 0.1 * normal(rng);
  }
  EmOptions options;
  options.components = 1;
  options.covariance_floor = 0.0;
  const GaussianMixtureRegression gmr(FitGaussianMixture(data, options).model, 2);
  // Ordinary least squares with an intercept, by the normal equations.
  Eigen::MatrixXd design(n, 3);
  design << Eigen::VectorXd::Ones(n), data.leftCols(2);
  const Eigen::MatrixXd beta =
      (design.transpose() * design).ldlt().solve(design.transpose() * data.rightCols(2));
  for (const Eigen::VectorXd& x : {Vec({0.0, 0.0}), Vec({1.0, -2.0}), Vec({10.0, 30.0})}) {
    Eigen::VectorXd y(2);
    gmr.Predict(x, y);
    const Eigen::VectorXd expected = beta.row(0).transpose() + beta.bottomRows(2).transpose() * x;
    CHECK((y - expected).norm() < 1e-10 * (1 + expected.norm()));
  }
}

TEST_CASE("limited generalisation equals eq 24 written out for one component") {
  // One component in 2-D (x, y): p' = a / (a + 1 - exp(-q / (2c))), a = N(x; mx, sxx) [1/m].
  const GaussianMixture model({1.0}, {Vec({0.1, 5.0})}, {Mat(2, 2, {0.04, 0.02, 0.02, 1.0})});
  const GaussianMixtureRegression gmr(model, 1);
  const double c = 2.0, x = 0.5, m_b = -3.0;
  const double a = Normal1(x, 0.1, 0.04);
  const double q = (x - 0.1) * (x - 0.1) / 0.04;
  const double weight = a / (a + 1.0 - std::exp(-q / (2 * c)));
  const double local = 5.0 + 0.02 / 0.04 * (x - 0.1);
  Eigen::VectorXd weights(1), y(1);
  gmr.LimitedComponentWeights(Vec({x}), c, weights);
  CHECK(weights[0] == Approx(weight).epsilon(1e-12));
  gmr.PredictLimited(Vec({x}), c, Vec({m_b}), y);
  CHECK(y[0] == Approx(weight * local + (1 - weight) * m_b).epsilon(1e-12));
  CHECK(weight < 1.0);  // the basic distribution takes a share away from the mean
}

TEST_CASE("limited generalisation equals plain GMR at a component mean and as c grows") {
  const GaussianMixtureRegression gmr(HandMixture(), 1);
  const Eigen::VectorXd m_b = Vec({10.0});
  Eigen::VectorXd plain(1), limited(1);
  for (double c : {0.01, 1.0, 100.0}) {  // at a mean, g = 1 for any c: p' = p exactly
    for (const Hand& h : kHand) {
      gmr.Predict(Vec({h.mx}), plain);
      gmr.PredictLimited(Vec({h.mx}), c, m_b, limited);
      CHECK(limited[0] == Approx(plain[0]).epsilon(1e-14));
    }
  }
  // Away from the means the difference shrinks as c grows (1 - g ~ q / (2c)).
  double previous = std::numeric_limits<double>::infinity();
  for (double c : {1.0, 10.0, 1e2, 1e4, 1e8}) {
    gmr.Predict(Vec({3.0}), plain);
    gmr.PredictLimited(Vec({3.0}), c, m_b, limited);
    const double difference = std::abs(limited[0] - plain[0]);
    CHECK(difference < previous);
    previous = difference;
  }
  CHECK(previous < 1e-6);
  CHECK(GaussianMixtureRegression::GeneralisationFromZ(0.0) == 0.0);  // eq 25
  CHECK(GaussianMixtureRegression::GeneralisationFromZ(0.5) == Approx(std::numbers::e - 1));
}

TEST_CASE("far from every component the limited regression returns to m_b, plain GMR extrapolates") {
  const GaussianMixtureRegression gmr(HandMixture(), 1);
  const Eigen::VectorXd m_b = Vec({10.0});
  Eigen::VectorXd plain(1), limited(1);
  gmr.Predict(Vec({40.0}), plain);
  gmr.PredictLimited(Vec({40.0}), 1.0, m_b, limited);
  CHECK(std::abs(plain[0] - 10.0) > 10.0);  // the local trend -0.6 (x - 2) - 1 carried out
  CHECK(limited[0] == Approx(10.0).epsilon(1e-12));
  gmr.PredictLimited(Vec({-1e6}), 1.0, m_b, limited);
  CHECK(limited[0] == 10.0);
}

TEST_CASE("plain GMR is unit-invariant, the limited regression is not: its inputs are in SI units") {
  // The same model with x in m and in mm (x_mm = 1000 x_m: mean x1000, variances x1e6).
  const GaussianMixture metres({1.0}, {Vec({0.0, 1.0})}, {Mat(2, 2, {0.01, 0.005, 0.005, 0.04})});
  const GaussianMixture millimetres({1.0}, {Vec({0.0, 1.0})},
                                    {Mat(2, 2, {1e4, 5.0, 5.0, 0.04})});
  const GaussianMixtureRegression in_m(metres, 1), in_mm(millimetres, 1);
  Eigen::VectorXd a(1), b(1);
  in_m.Predict(Vec({0.05}), a);
  in_mm.Predict(Vec({50.0}), b);
  CHECK(a[0] == Approx(b[0]).epsilon(1e-12));
  in_m.PredictLimited(Vec({0.05}), 1.0, Vec({0.0}), a);
  in_mm.PredictLimited(Vec({50.0}), 1.0, Vec({0.0}), b);
  // The density is 1000 times smaller in 1/mm than in 1/m, the 1 - g term the same.
  CHECK(std::abs(a[0] - b[0]) > 0.1);
}

TEST_CASE("a stiffness regressed through Cholesky vectors is SPD and recovers K(x) near the data") {
  // Stiffness that grows steeply with x (the kind of trend plain GMR carries far out): data
  // (x, l(x)) with l of K(x) = R diag(max(500 + 4000 x, 50), 200, 300) R^T [N/m], x [m].
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 400;
  Eigen::MatrixXd data(n, 7);
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  auto true_stiffness = [&](double x) -> Eigen::Matrix3d {
    return rotation * Eigen::Vector3d(500 + 4000 * x, 200, 300).cwiseMax(50.0).asDiagonal() *
           rotation.transpose();
  };
  for (int i = 0; i < n; ++i) {
    const double x = 0.1 * normal(rng);
    data(i, 0) = x;
    data.row(i).tail(6) = CholeskyVectorFromStiffness(true_stiffness(x)).transpose();
  }
  EmOptions options;
  options.components = 2;
  const GaussianMixtureRegression gmr(FitGaussianMixture(data, options).model, 1);
  Eigen::VectorXd l(6);
  for (double x : {-5.0, -1.0, -0.3, 0.0, 0.2, 1.0, 5.0}) {  // far outside the data too
    gmr.Predict(Vec({x}), l);
    const Eigen::Matrix3d k = StiffnessFromCholeskyVector(l);
    CHECK((k - k.transpose()).norm() == 0.0);
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(k).eigenvalues().minCoeff() > 0.0);
  }
  // The independent truth: within one standard deviation of the data (|x| <= 0.1 m) the regressed
  // K(x) is the K(x) the data came from. Two linear pieces in l approximate l(x), which is not
  // linear in x (square roots of K's entries): the stated bound on |K - K(x)| / |K(x)|
  // (Frobenius) is 5 %, and 15 % at x = -0.1 m, where K's first eigenvalue falls to 100 N/m and
  // l(x) curves most.
  for (const auto& [x, tolerance] :
       {std::pair{-0.1, 0.15}, std::pair{-0.05, 0.05}, std::pair{0.0, 0.05}, std::pair{0.03, 0.05},
        std::pair{0.07, 0.05}, std::pair{0.1, 0.05}}) {
    gmr.Predict(Vec({x}), l);
    const Eigen::Matrix3d truth = true_stiffness(x);
    const double error = (StiffnessFromCholeskyVector(l) - truth).norm() / truth.norm();
    INFO("x = " << x << " m: relative error " << error);
    CHECK(error < tolerance);
  }
}
