// The run-time queries of learned models allocate nothing: GMR (plain and with limited
// generalisation), the mixture density, the Cholesky stiffness and the band-pass filter step.
#include <catch2/catch.hpp>

#include "../../allocation_counter.h"
#include "learning/band_pass_filter.h"
#include "learning/cholesky_stiffness.h"
#include "learning/gmr.h"

using namespace handsim::learning;

TEST_CASE("GMR queries, densities and filter steps allocate nothing") {
  std::vector<Eigen::VectorXd> means = {Eigen::VectorXd::Zero(9), Eigen::VectorXd::Ones(9)};
  std::vector<Eigen::MatrixXd> covariances = {Eigen::MatrixXd::Identity(9, 9),
                                              2.0 * Eigen::MatrixXd::Identity(9, 9)};
  covariances[1](0, 5) = covariances[1](5, 0) = 0.5;
  const GaussianMixture model({0.4, 0.6}, means, covariances);
  const GaussianMixtureRegression gmr(model, 3);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 0.2), l(6), m_b = Eigen::VectorXd::Ones(6);
  Eigen::MatrixXd covariance(6, 6);
  Eigen::VectorXd xi = Eigen::VectorXd::Constant(9, 0.1);
  BandPassFilter filter(BandPassOptions{}, 3);
  Eigen::VectorXd u = Eigen::VectorXd::Ones(3), y(3);
  const long before = handsim_test::g_allocations.load();
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) {
    gmr.Predict(x, l);
    gmr.PredictLimited(x, 0.5, m_b, l);
    gmr.PredictWithCovariance(x, l, covariance);
    sum += model.LogDensity(xi) + StiffnessFromCholeskyVector(l)(0, 0);
    filter.Step(u, y);
  }
  CHECK(handsim_test::g_allocations.load() == before);
  CHECK(std::isfinite(sum));
}
