// bench/learning: the cost of learning and using paper 004's stiffness model. EM fits a
// full-covariance mixture with K = 2 to 10,000 points in 9-D -- the paper's xi = (x, l): the
// position relative to the glass [m] and the stiffness's Cholesky vector [sqrt(N/m)] -- drawn
// from a known two-component mixture (median wall time of 5 fits, k-means++ start included:
// em_ms, target < 200). Then the model's run-time use: GMR with limited generalisation (eq 26,
// the query a 1 kHz controller makes each sample) from x to l at 1,000,000 query points spread
// over and around the training range (median of 5 passes: gmr_queries_per_second, target >= 1e6,
// i.e. a 1 kHz controller spends under 0.1 % of its time on it). Last line: name=value.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "learning/gaussian_mixture.h"
#include "learning/gmr.h"

namespace {

using namespace handsim::learning;
using Clock = std::chrono::steady_clock;

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// 10,000 samples of a two-component 9-D mixture, near the glass (stiffer) and farther (softer),
// overlapping, so that EM needs tens of iterations rather than converging from k-means at once.
Eigen::MatrixXd PouringData(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd data(n, 9);
  for (int i = 0; i < n; ++i) {
    const bool near = i % 3 == 0;
    Eigen::VectorXd z(9);
    for (int j = 0; j < 9; ++j) z[j] = normal(rng);
    Eigen::VectorXd row(9);
    // position [m]: near the glass within ~3 cm, far ones ~20 cm away
    row.head(3) = near ? Eigen::Vector3d(0.03 * z[0], 0.03 * z[1], 0.02 * z[2])
                       : Eigen::Vector3d(0.08 + 0.06 * z[0], 0.04 + 0.06 * z[1], 0.03 + 0.03 * z[2]);
    // Cholesky vector [sqrt(N/m)]: stiffer (~24, K ~ 580 N/m) near, softer (~20) far, with a
    // position-dependent trend so that the regression is not trivial
    const double scale = near ? 24.0 : 20.0;
    row.tail(6) << scale + 2.0 * z[3] - 50.0 * row[0], 0.5 * z[4], 0.5 * z[5],
        scale + 2.0 * z[6] - 30.0 * row[1], 0.5 * z[7], scale + 2.0 * z[8];
    data.row(i) = row.transpose();
  }
  return data;
}

}  // namespace

int main() {
  const Eigen::MatrixXd data = PouringData(10000, 7);
  EmOptions options;
  options.components = 2;
  options.relative_tolerance = 1e-10;
  options.seed = 3;
  std::vector<double> em_times;
  GaussianMixture model({1.0}, {Eigen::VectorXd::Zero(1)}, {Eigen::MatrixXd::Identity(1, 1)});
  int iterations = 0;
  for (int run = 0; run < 5; ++run) {
    const auto start = Clock::now();
    EmResult fit = FitGaussianMixture(data, options);
    em_times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    iterations = fit.iterations;
    model = fit.model;
  }
  std::printf("em: %d x %d samples, K = 2, %d iterations\n", static_cast<int>(data.rows()),
              static_cast<int>(data.cols()), iterations);
  std::printf("em_ms=%.2f\n", Median(em_times));

  const GaussianMixtureRegression regression(model, 3);
  Eigen::VectorXd default_output(6);
  default_output << 13.0, 0.0, 0.0, 13.0, 0.0, 13.0;
  const double c = GaussianMixtureRegression::GeneralisationFromZ(0.5);
  constexpr int kQueries = 1000000;
  // Query points: a 100 x 100 x 100 grid over [-0.2, 0.5] x [-0.2, 0.4] x [-0.1, 0.3] m.
  std::vector<double> rates;
  Eigen::VectorXd x(3), l(6);
  double checksum = 0.0;
  for (int pass = 0; pass < 5; ++pass) {
    const auto start = Clock::now();
    for (int q = 0; q < kQueries; ++q) {
      x << -0.2 + 0.007 * (q % 100), -0.2 + 0.006 * ((q / 100) % 100), -0.1 + 0.004 * (q / 10000);
      regression.PredictLimited(x, c, default_output, l);
      checksum += l[0];
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    rates.push_back(kQueries / seconds);
  }
  std::printf("gmr: 3 -> 6, K = 2, limited generalisation c = %.3f (checksum %.6g)\n", c, checksum);
  std::printf("gmr_queries_per_second=%.0f\n", Median(rates));
  return 0;
}
