// Gaussian process regression (paper 004 eq 17) against independent truths: noise-free samples
// of sin(t) are interpolated and sin(t) is matched between them to a stated bound; the posterior
// mean for two training points equals the 2 x 2 closed form with the kernel exactly as printed
// (exp(-(t - t')^2 / l^2), which a 2 l^2 kernel would fail); the log marginal likelihood for
// one and two training points equals its closed form (2 x 2 determinant and inverse by hand); the
// fitted hyperparameters maximise the marginal likelihood (no better value nearby) and recover the
// noise level.
#include "learning/gaussian_process.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "sampling.h"

using namespace handsim::learning;
using Catch::Contains;
using handsim_test::Vec;

TEST_CASE("GP on noise-free samples of sin(t) interpolates them and matches sin(t) between") {
  const int n = 21;
  Eigen::VectorXd t(n);
  Eigen::MatrixXd q(n, 1);
  for (int i = 0; i < n; ++i) {
    t[i] = 0.5 * i;  // [s], 0 ... 10
    q(i, 0) = std::sin(t[i]);
  }
  const GaussianProcess gp(t, q, {1.0, 1.5, 0.0});  // sigma_n 1 rad^2, l 1.5 s, no noise
  Eigen::VectorXd mean(1);
  for (int i = 0; i < n; ++i) {
    gp.Predict(t[i], mean);
    CHECK(std::abs(mean[0] - q(i, 0)) < 1e-6);  // interpolation (up to the jitter)
  }
  // Between the samples, inside [1, 9] s (away from the ends, where the prior pulls to 0): the
  // stated bound is 1e-3 rad.
  double worst = 0.0;
  for (double time = 1.0; time <= 9.0; time += 0.01) {
    gp.Predict(time, mean);
    worst = std::max(worst, std::abs(mean[0] - std::sin(time)));
  }
  CHECK(worst < 1e-3);
  CHECK(gp.PredictVariance(0.25) > 0.0);
  CHECK(gp.PredictVariance(2.0) < 1e-6);  // at a training time, no uncertainty left
}

TEST_CASE("the GP posterior mean for two training points equals the closed form") {
  // t = (0, 1) s, q = (1, -0.5); sigma_n = 2, l = 0.8 s, sigma_q = 0.1. A = C + sigma_q I =
  // [2.1, 2e; 2e, 2.1], e = exp(-1 / 0.64); mean(t) = [c1, c2] A^-1 q with the 2 x 2 inverse.
  const GaussianProcess gp(Vec({0.0, 1.0}), Eigen::MatrixXd(Vec({1.0, -0.5})), {2.0, 0.8, 0.1});
  const double e = std::exp(-1.0 / 0.64);
  const double det = 2.1 * 2.1 - 4.0 * e * e;
  const double w1 = (2.1 * 1.0 - 2.0 * e * -0.5) / det;  // A^-1 q
  const double w2 = (-2.0 * e * 1.0 + 2.1 * -0.5) / det;
  for (double time : {-0.5, 0.0, 0.3, 0.5, 1.0, 2.0}) {
    const double c1 = 2.0 * std::exp(-(time - 0.0) * (time - 0.0) / 0.64);
    const double c2 = 2.0 * std::exp(-(time - 1.0) * (time - 1.0) / 0.64);
    Eigen::VectorXd mean(1);
    gp.Predict(time, mean);
    CHECK(mean[0] == Approx(c1 * w1 + c2 * w2).epsilon(1e-13).margin(1e-15));
  }
  CHECK(SquaredExponential(0.0, 0.8, {2.0, 0.8, 0.1}) == Approx(2.0 * std::exp(-1.0)));
}

// The time derivative of the posterior mean, for the two points above, by hand: d/dt of
// c_i(t) = 2 exp(-(t - t_i)^2 / 0.64) is -2 (t - t_i) / 0.64 c_i(t); and on sin(t) the derivative
// matches cos(t) between the samples.
TEST_CASE("the GP mean's time derivative equals the closed form and cos(t) for sin(t)") {
  const GaussianProcess gp(Vec({0.0, 1.0}), Eigen::MatrixXd(Vec({1.0, -0.5})), {2.0, 0.8, 0.1});
  const double e = std::exp(-1.0 / 0.64);
  const double det = 2.1 * 2.1 - 4.0 * e * e;
  const double w1 = (2.1 * 1.0 - 2.0 * e * -0.5) / det;
  const double w2 = (-2.0 * e * 1.0 + 2.1 * -0.5) / det;
  for (double time : {-0.5, 0.0, 0.3, 0.5, 1.0, 2.0}) {
    const double c1 = 2.0 * std::exp(-(time - 0.0) * (time - 0.0) / 0.64);
    const double c2 = 2.0 * std::exp(-(time - 1.0) * (time - 1.0) / 0.64);
    const double rate = -2 * time / 0.64 * c1 * w1 - 2 * (time - 1.0) / 0.64 * c2 * w2;
    Eigen::VectorXd d(1);
    gp.PredictDerivative(time, d);
    CHECK(d[0] == Approx(rate).epsilon(1e-12).margin(1e-14));
  }
  const int n = 21;
  Eigen::VectorXd t(n);
  Eigen::MatrixXd q(n, 1);
  for (int i = 0; i < n; ++i) t[i] = 0.5 * i, q(i, 0) = std::sin(t[i]);
  const GaussianProcess sine(t, q, {1.0, 1.5, 0.0});
  double worst = 0.0;
  Eigen::VectorXd d(1);
  for (double time = 1.0; time <= 9.0; time += 0.01) {
    sine.PredictDerivative(time, d);
    worst = std::max(worst, std::abs(d[0] - std::cos(time)));
  }
  CHECK(worst < 1e-2);
  Eigen::VectorXd wrong(2);
  CHECK_THROWS_WITH(sine.PredictDerivative(1.0, wrong), Contains("1 elements"));
}

TEST_CASE("the GP log marginal likelihood equals the closed form for one and two training points") {
  // log p(q | t) = -1/2 q^T A^-1 q - 1/2 log det A - N/2 log(2 pi), A = C + sigma_q I, summed over
  // the outputs. sigma_n = 2, l = 0.8 s, sigma_q = 0.1.
  const GaussianProcessHyperparameters h{2.0, 0.8, 0.1};
  const double log_2pi = std::log(2.0 * std::numbers::pi);
  // N = 1: A = sigma_n + sigma_q = 2.1 (a scalar); q = 0.7 and -1.2 (two outputs).
  Eigen::MatrixXd one(1, 2);
  one << 0.7, -1.2;
  const double a1 = 2.1;
  const double expected1 = (-0.5 * 0.7 * 0.7 / a1 - 0.5 * std::log(a1) - 0.5 * log_2pi) +
                           (-0.5 * 1.2 * 1.2 / a1 - 0.5 * std::log(a1) - 0.5 * log_2pi);
  CHECK(GaussianProcess(Vec({0.3}), one, h).LogMarginalLikelihood() ==
        Approx(expected1).epsilon(1e-13));
  // N = 2 at t = (0, 1) s: A = [a b; b a], a = 2.1, b = 2 exp(-1 / 0.64); det A = a^2 - b^2,
  // A^-1 = [a -b; -b a] / det A. Outputs (1, -0.5) and (0.2, 0.4).
  const double a = 2.1, b = 2.0 * std::exp(-1.0 / 0.64), det = a * a - b * b;
  auto quadratic = [&](double q1, double q2) {
    return (a * q1 * q1 - 2 * b * q1 * q2 + a * q2 * q2) / det;
  };
  Eigen::MatrixXd two(2, 2);
  two << 1.0, 0.2, -0.5, 0.4;
  const double expected2 = (-0.5 * quadratic(1.0, -0.5) - 0.5 * std::log(det) - log_2pi) +
                           (-0.5 * quadratic(0.2, 0.4) - 0.5 * std::log(det) - log_2pi);
  CHECK(GaussianProcess(Vec({0.0, 1.0}), two, h).LogMarginalLikelihood() ==
        Approx(expected2).epsilon(1e-13));
}

TEST_CASE("fitted GP hyperparameters maximise the marginal likelihood and find the noise level") {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> normal(0.0, 0.05);  // noise sd 0.05 rad: variance 2.5e-3
  const int n = 80;
  Eigen::VectorXd t(n);
  Eigen::MatrixXd q(n, 2);
  for (int i = 0; i < n; ++i) {
    t[i] = 10.0 * i / (n - 1);
    q(i, 0) = std::sin(t[i]) + normal(rng);
    q(i, 1) = 0.5 * std::cos(0.7 * t[i]) + normal(rng);
  }
  const GaussianProcessHyperparameters fitted = FitGaussianProcessHyperparameters(t, q);
  const double best = GaussianProcess(t, q, fitted).LogMarginalLikelihood();
  // No better point nearby: +-10 % in each hyperparameter lowers the marginal likelihood.
  for (int which = 0; which < 3; ++which) {
    for (double factor : {0.9, 1.1}) {
      GaussianProcessHyperparameters h = fitted;
      (which == 0 ? h.signal_variance : which == 1 ? h.length_scale : h.noise_variance) *= factor;
      CHECK(GaussianProcess(t, q, h).LogMarginalLikelihood() < best);
    }
  }
  // The noise variance within a factor 1.5 of the truth (160 residuals: sd of its estimate ~11 %).
  CHECK(fitted.noise_variance > 2.5e-3 / 1.5);
  CHECK(fitted.noise_variance < 2.5e-3 * 1.5);
}

TEST_CASE("GP refuses bad data naming the learner and the data") {
  Eigen::VectorXd t = Vec({0.0, 1.0, 2.0});
  Eigen::MatrixXd q = Eigen::MatrixXd(Vec({0.0, 1.0, 0.0}));
  t[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(GaussianProcess(t, q, {}), Contains("GaussianProcess") && Contains("times"));
  t[1] = 1.0;
  CHECK_THROWS_WITH(GaussianProcess(t, q, {1.0, 0.0, 0.0}), Contains("length_scale"));
  CHECK_THROWS_WITH(GaussianProcess(Vec({0.0, 1.0}), q, {}), Contains("outputs"));
}
