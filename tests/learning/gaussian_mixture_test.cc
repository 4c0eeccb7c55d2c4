// Gaussian mixtures against independent truths: EM on samples of known two- and three-component
// mixtures recovers weights, means and covariances within sampling error (standard errors of the
// per-component sample statistics); the log-likelihood never decreases (EM's monotonicity, with
// the covariance floor at 0); the density equals the hand-written Gaussian formula; BIC picks
// the true number of components; the coverage threshold matches the chi-square quantile of a
// Gaussian, and its log form moves by -d log s under a change of units by s (32 dimensions, where
// the density itself overflows); bad input is refused with a message naming the learner and the
// data.
#include <catch2/catch.hpp>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <numbers>

#include "learning/gaussian_mixture.h"
#include "learning/kmeans_init.h"
#include "sampling.h"

using namespace handsim::learning;
using handsim_test::Mat;
using handsim_test::TrueComponent;
using handsim_test::Vec;
using Catch::Contains;

namespace {

// Index of the fitted component whose mean is closest to `mean`.
int Closest(const GaussianMixture& model, const Eigen::VectorXd& mean) {
  int best = 0;
  for (int k = 1; k < model.num_components(); ++k) {
    if ((model.mean(k) - mean).norm() < (model.mean(best) - mean).norm()) best = k;
  }
  return best;
}

// Every parameter within 5 standard errors of the truth: weight sqrt(w (1 - w) / n), mean element
// sqrt(C_jj / (n w)), covariance element sqrt((C_ii C_jj + C_ij^2) / (n w)) (Gaussian sampling
// theory for a component's share of n samples).
void CheckRecovered(const GaussianMixture& model, const std::vector<TrueComponent>& truth, int n) {
  REQUIRE(model.num_components() == static_cast<int>(truth.size()));
  std::vector<bool> used(truth.size(), false);
  for (const TrueComponent& t : truth) {
    const int k = Closest(model, t.mean);
    REQUIRE_FALSE(used[static_cast<std::size_t>(k)]);
    used[static_cast<std::size_t>(k)] = true;
    const double n_k = n * t.weight;
    CHECK(std::abs(model.weight(k) - t.weight) < 5.0 * std::sqrt(t.weight * (1 - t.weight) / n));
    for (Eigen::Index i = 0; i < t.mean.size(); ++i) {
      CHECK(std::abs(model.mean(k)[i] - t.mean[i]) < 5.0 * std::sqrt(t.covariance(i, i) / n_k));
      for (Eigen::Index j = 0; j < t.mean.size(); ++j) {
        const double se = std::sqrt((t.covariance(i, i) * t.covariance(j, j) +
                                     t.covariance(i, j) * t.covariance(i, j)) / n_k);
        CHECK(std::abs(model.covariance(k)(i, j) - t.covariance(i, j)) < 5.0 * se);
      }
    }
  }
}

}  // namespace

TEST_CASE("EM recovers a known two-component mixture within sampling error") {
  const std::vector<TrueComponent> truth = {
      {0.3, Vec({0.0, 0.0}), Mat(2, 2, {1.0, 0.5, 0.5, 2.0})},
      {0.7, Vec({6.0, 4.0}), Mat(2, 2, {0.5, -0.2, -0.2, 0.3})}};
  const int n = 20000;
  const Eigen::MatrixXd x = handsim_test::SampleMixture(truth, n, 11);
  EmOptions options;
  options.components = 2;
  const EmResult fit = FitGaussianMixture(x, options);
  CHECK(fit.converged);
  CheckRecovered(fit.model, truth, n);
}

TEST_CASE("EM recovers a known three-component mixture in 3-D within sampling error") {
  const std::vector<TrueComponent> truth = {
      {0.2, Vec({0.0, 0.0, 0.0}), Mat(3, 3, {1.0, 0.3, 0.0, 0.3, 1.0, 0.2, 0.0, 0.2, 0.5})},
      {0.5, Vec({8.0, 0.0, 2.0}), Mat(3, 3, {2.0, -0.5, 0.1, -0.5, 1.0, 0.0, 0.1, 0.0, 0.3})},
      {0.3, Vec({0.0, 8.0, -3.0}), Mat(3, 3, {0.4, 0.0, 0.0, 0.0, 0.9, -0.3, 0.0, -0.3, 1.5})}};
  const int n = 30000;
  const Eigen::MatrixXd x = handsim_test::SampleMixture(truth, n, 5);
  EmOptions options;
  options.components = 3;
  options.seed = 2;
  const EmResult fit = FitGaussianMixture(x, options);
  CHECK(fit.converged);
  CheckRecovered(fit.model, truth, n);
}

TEST_CASE("the EM log-likelihood never decreases over iterations") {
  // Overlapping components: EM needs many iterations, each of which must not lower log L.
  const std::vector<TrueComponent> truth = {
      {0.5, Vec({0.0, 0.0}), Mat(2, 2, {1.0, 0.0, 0.0, 1.0})},
      {0.5, Vec({1.5, 0.5}), Mat(2, 2, {0.6, 0.3, 0.3, 1.2})}};
  const Eigen::MatrixXd x = handsim_test::SampleMixture(truth, 3000, 3);
  EmOptions options;
  options.components = 2;
  options.covariance_floor = 0.0;  // plain maximum likelihood: EM's monotonicity holds exactly
  options.relative_tolerance = 1e-12;
  const EmResult fit = FitGaussianMixture(x, options);
  REQUIRE(fit.log_likelihood_history.size() > 10);
  for (std::size_t i = 1; i < fit.log_likelihood_history.size(); ++i) {
    const double before = fit.log_likelihood_history[i - 1];
    CHECK(fit.log_likelihood_history[i] >= before - 1e-12 * std::abs(before));
  }
  // The last entry is the returned model's log-likelihood.
  CHECK(fit.model.LogLikelihood(x) ==
        Approx(fit.log_likelihood_history.back()).epsilon(1e-12));
}

TEST_CASE("EM is deterministic for a given seed") {
  const std::vector<TrueComponent> truth = {
      {0.5, Vec({0.0, 0.0}), Mat(2, 2, {1.0, 0.0, 0.0, 1.0})},
      {0.5, Vec({3.0, 0.0}), Mat(2, 2, {1.0, 0.0, 0.0, 1.0})}};
  const Eigen::MatrixXd x = handsim_test::SampleMixture(truth, 2000, 9);
  EmOptions options;
  options.seed = 42;
  const EmResult a = FitGaussianMixture(x, options);
  const EmResult b = FitGaussianMixture(x, options);
  CHECK(a.log_likelihood_history == b.log_likelihood_history);
  for (int k = 0; k < 2; ++k) CHECK(a.model.covariance(k) == b.model.covariance(k));
}

TEST_CASE("the mixture density equals the hand-written Gaussian formula (paper 002 eq 10)") {
  const Eigen::MatrixXd c0 = Mat(2, 2, {2.0, 0.6, 0.6, 1.0});
  const Eigen::MatrixXd c1 = Mat(2, 2, {0.5, 0.0, 0.0, 3.0});
  const GaussianMixture model({0.25, 0.75}, {Vec({1.0, -1.0}), Vec({0.0, 2.0})}, {c0, c1});
  const Eigen::VectorXd x = Vec({0.4, 0.3});
  // 2-D Gaussian: exp(-q/2) / (2 pi sqrt(det C)), q = d^T C^-1 d with the 2 x 2 inverse by hand.
  auto gaussian = [&](const Eigen::VectorXd& m, double a, double b, double d) {
    const double det = a * d - b * b;
    const double dx = x[0] - m[0], dy = x[1] - m[1];
    const double q = (d * dx * dx - 2 * b * dx * dy + a * dy * dy) / det;
    return std::exp(-0.5 * q) / (2 * std::numbers::pi * std::sqrt(det));
  };
  const double expected = 0.25 * gaussian(Vec({1.0, -1.0}), 2.0, 0.6, 1.0) +
                          0.75 * gaussian(Vec({0.0, 2.0}), 0.5, 0.0, 3.0);
  CHECK(model.Density(x) == Approx(expected).epsilon(1e-13));
  CHECK(model.LogDensity(x) == Approx(std::log(expected)).epsilon(1e-13));
  // Far out the log-density stays finite (log-sum-exp), where the density itself underflows.
  const Eigen::VectorXd far = Vec({1e3, 1e3});
  CHECK(model.Density(far) == 0.0);
  CHECK(std::isfinite(model.LogDensity(far)));
  CHECK(model.LogDensity(far) < -1e5);
}

TEST_CASE("BIC selects the true number of components") {
  const std::vector<TrueComponent> truth = {
      {0.3, Vec({0.0, 0.0}), Mat(2, 2, {1.0, 0.0, 0.0, 1.0})},
      {0.4, Vec({6.0, 0.0}), Mat(2, 2, {1.0, 0.3, 0.3, 1.0})},
      {0.3, Vec({0.0, 6.0}), Mat(2, 2, {0.5, 0.0, 0.0, 1.0})}};
  const Eigen::MatrixXd x = handsim_test::SampleMixture(truth, 3000, 21);
  const BicSelection selection = SelectComponentsByBic(x, 1, 5);
  CHECK(selection.best.model.num_components() == 3);
  CHECK(selection.bic.size() == 5);
  // BIC is -2 log L + p ln n with p = (K - 1) + K d + K d (d + 1) / 2 = 17 for K = 3, d = 2.
  CHECK(selection.best.model.NumFreeParameters() == 17);
  CHECK(selection.bic[2] == Approx(-2 * selection.best.model.LogLikelihood(x) + 17 * std::log(3000.0)));
}

TEST_CASE("the workspace threshold covers 95.45 % of the samples, as the chi-square quantile says") {
  // One 2-D Gaussian: the Mahalanobis distance squared is chi-square(2), so p(x) >= L holds for a
  // fraction 1 - exp(-r^2 / 2) of x, and the 95.45 % level is r^2 = -2 ln(0.0455), L = exp(-r^2 /
  // 2) / (2 pi sqrt(det C)) = 0.0455 / (2 pi sqrt(det C)).
  const Eigen::MatrixXd c = Mat(2, 2, {0.04, 0.01, 0.01, 0.09});  // [m^2]
  const std::vector<TrueComponent> truth = {{1.0, Vec({0.1, 0.2}), c}};
  const Eigen::MatrixXd train = handsim_test::SampleMixture(truth, 20000, 1);
  const GaussianMixture model({1.0}, {Vec({0.1, 0.2})}, {c});
  const double log_threshold = CoverageLogDensityThreshold(model, train, 0.9545);
  const double threshold = CoverageDensityThreshold(model, train, 0.9545);  // the density itself
  const double expected = (1 - 0.9545) / (2 * std::numbers::pi * std::sqrt(c.determinant()));
  // The empirical quantile's error: sd of the covered fraction sqrt(0.9545 0.0455 / n) = 0.0015,
  // i.e. a relative error in L of 0.0015 / 0.0455 = 3.3 % per sd; allow 4 sd.
  CHECK(threshold == Approx(expected).epsilon(0.13));
  CHECK(std::abs(log_threshold - std::log(expected)) < std::log(1.13));
  auto fraction_inside = [&](const Eigen::MatrixXd& samples) {
    int count = 0;
    for (Eigen::Index i = 0; i < samples.rows(); ++i) {
      count += InsideWorkspace(model, samples.row(i).transpose(), log_threshold) ? 1 : 0;
    }
    return count / static_cast<double>(samples.rows());
  };
  const double inside = fraction_inside(train);
  CHECK(inside >= 0.9545);
  CHECK(inside < 0.9545 + 1.0 / 20000 + 1e-12);
  // Fresh samples: inside with probability 0.9545 (+- 4 sd of a binomial proportion).
  const Eigen::MatrixXd test = handsim_test::SampleMixture(truth, 20000, 2);
  const double fresh = fraction_inside(test);
  CHECK(std::abs(fresh - 0.9545) < 4 * std::sqrt(0.9545 * 0.0455 / 20000) + 4 * 0.0015);
}

TEST_CASE("the log-density threshold stays finite where the density overflows a double") {
  // 32 dimensions in units 1e-12 of the data's (x' = s x, s = 1e-12): by the change of variables
  // log p'(x') = log p(x) - d log s, so the threshold moves by -d log s = +884 and exp of it
  // overflows; the set of points inside the workspace is the same.
  const int d = 32;
  const double s = 1e-12;
  Eigen::MatrixXd c = 0.01 * Eigen::MatrixXd::Identity(d, d);  // [m^2]
  c.diagonal().head(d / 2) *= 4.0;
  const Eigen::VectorXd mean = Eigen::VectorXd::LinSpaced(d, -0.5, 0.5);  // [m]
  const Eigen::MatrixXd train = handsim_test::SampleMixture({{1.0, mean, c}}, 2000, 5);
  const GaussianMixture model({1.0}, {mean}, {c});
  const GaussianMixture scaled({1.0}, {s * mean}, {s * s * c});
  const Eigen::MatrixXd scaled_train = s * train;
  const double log_threshold = CoverageLogDensityThreshold(model, train);
  const double scaled_log_threshold = CoverageLogDensityThreshold(scaled, scaled_train);
  CHECK(scaled_log_threshold == Approx(log_threshold - d * std::log(s)).epsilon(1e-10));
  CHECK(std::isinf(CoverageDensityThreshold(scaled, scaled_train)));  // why the log form exists
  int inside = 0, scaled_inside = 0;
  for (Eigen::Index i = 0; i < train.rows(); ++i) {
    inside += InsideWorkspace(model, train.row(i).transpose(), log_threshold) ? 1 : 0;
    scaled_inside +=
        InsideWorkspace(scaled, scaled_train.row(i).transpose(), scaled_log_threshold) ? 1 : 0;
  }
  CHECK(inside == 1909);  // ceil(0.9545 * 2000) of the 2000 (their densities are distinct)
  CHECK(std::abs(scaled_inside - inside) <= 1);  // rounding may move the boundary sample
}

TEST_CASE("k-means++ finds the centers of well-separated clusters, the same for the same seed") {
  const std::vector<TrueComponent> truth = {
      {0.5, Vec({0.0, 0.0}), Mat(2, 2, {0.01, 0.0, 0.0, 0.01})},
      {0.5, Vec({5.0, 5.0}), Mat(2, 2, {0.01, 0.0, 0.0, 0.01})}};
  const Eigen::MatrixXd x = handsim_test::SampleMixture(truth, 1000, 4);
  const KMeansResult a = KMeansPlusPlus(x, 2, 17);
  const KMeansResult b = KMeansPlusPlus(x, 2, 17);
  CHECK(a.centers == b.centers);
  const Eigen::Index first = a.centers(0, 0) < 2.5 ? 0 : 1;
  CHECK((a.centers.col(first) - Vec({0.0, 0.0})).norm() < 0.02);
  CHECK((a.centers.col(1 - first) - Vec({5.0, 5.0})).norm() < 0.02);
}

TEST_CASE("EM refuses bad data with a message naming the learner and the data") {
  EmOptions options;
  options.components = 1;
  // Fewer samples than dimensions + 1.
  const Eigen::MatrixXd few = Eigen::MatrixXd::Random(3, 4);
  CHECK_THROWS_AS(FitGaussianMixture(few, options), std::invalid_argument);
  CHECK_THROWS_WITH(FitGaussianMixture(few, options),
                    Contains("FitGaussianMixture") && Contains("samples") && Contains("3 samples"));
  // NaN.
  Eigen::MatrixXd with_nan = Eigen::MatrixXd::Random(50, 2);
  with_nan(7, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(FitGaussianMixture(with_nan, options),
                    Contains("FitGaussianMixture") && Contains("row 7, column 1"));
  // A constant column: the covariance is singular without a floor.
  Eigen::MatrixXd flat = Eigen::MatrixXd::Random(50, 2);
  flat.col(1).setConstant(0.3);
  options.covariance_floor = 0.0;
  CHECK_THROWS_WITH(FitGaussianMixture(flat, options),
                    Contains("FitGaussianMixture") && Contains("singular") &&
                        Contains("covariance_floor"));
  // With the floor the same data fit, the flat axis's variance being the floor.
  options.covariance_floor = 1e-6;
  CHECK(FitGaussianMixture(flat, options).model.covariance(0)(1, 1) == Approx(1e-6).epsilon(1e-9));
  // A hand-made mixture with a singular covariance.
  CHECK_THROWS_WITH(GaussianMixture({1.0}, {Vec({0.0, 0.0})}, {Mat(2, 2, {1.0, 1.0, 1.0, 1.0})}),
                    Contains("GaussianMixture") && Contains("component 0 covariance"));
}
