// Paper 002's workspace monitor (WorkspaceMonitor) on a single 2-D Gaussian, whose density is a
// closed form: log p(x) = -log(2 pi) - log(sigma_1 sigma_2) - m^2 / 2 with m the Mahalanobis
// distance, so a point is inside the threshold log p = t exactly where m^2 <= -2 (t + log(2 pi
// sigma_1 sigma_2)); the stiffness scale is checked at hand-placed points of the ramp.
#include "blocks/learning/workspace_monitor.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace handsim;

namespace {

constexpr double kSigma1 = 0.02, kSigma2 = 0.5;  // [m], [rad]: mixed units, as a pose has

std::shared_ptr<const learning::GaussianMixture> OneGaussian() {
  Eigen::VectorXd mean(2);
  mean << 0.1, -0.3;
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(2, 2);
  cov(0, 0) = kSigma1 * kSigma1;
  cov(1, 1) = kSigma2 * kSigma2;
  return std::make_shared<const learning::GaussianMixture>(std::vector<double>{1.0},
                                                           std::vector<Eigen::VectorXd>{mean},
                                                           std::vector<Eigen::MatrixXd>{cov});
}

// The point at Mahalanobis distance m from the mean, along the first axis.
Vector AtDistance(double m) {
  Vector x(2);
  x << 0.1 + m * kSigma1, -0.3;
  return x;
}

double ClosedFormLogDensity(double m) {
  return -std::log(2 * std::numbers::pi * kSigma1 * kSigma2) - 0.5 * m * m;
}

}  // namespace

TEST_CASE("the workspace monitor: eq 10's log-density, inside up to the threshold's distance") {
  // The threshold at two standard deviations: m^2 = 4.
  const double threshold = ClosedFormLogDensity(2.0);
  WorkspaceMonitor monitor(OneGaussian(), threshold);
  auto context = monitor.CreateDefaultContext();
  for (const double m : {0.0, 1.0, 2.0 - 1e-6, 2.0 + 1e-6, 3.5}) {
    INFO("Mahalanobis distance " << m);
    context->FixInputPort(0, AtDistance(m));
    CHECK(monitor.get_output_port("log_density").Eval(*context)[0] ==
          Approx(ClosedFormLogDensity(m)).epsilon(1e-12));
    CHECK(monitor.get_output_port("inside").Eval(*context)[0] == (m < 2 ? 1 : 0));
  }
  // Moving the threshold moves the boundary: at m^2 = 9 the point at 2.5 is inside.
  context->SetNumericParameter(monitor.GetParameterIndex("log_threshold"),
                               ClosedFormLogDensity(3.0));
  context->FixInputPort(0, AtDistance(2.5));
  CHECK(monitor.get_output_port("inside").Eval(*context)[0] == 1);
}

TEST_CASE("the workspace monitor's stiffness scale: 1 well inside, max_scale at the boundary") {
  const double threshold = ClosedFormLogDensity(2.0);
  WorkspaceMonitor monitor(OneGaussian(), threshold);
  auto context = monitor.CreateDefaultContext();
  context->SetNumericParameter(monitor.GetParameterIndex("max_scale"), 5.0);
  auto scale = [&](double m) {
    context->FixInputPort(0, AtDistance(m));
    return monitor.get_output_port("stiffness_scale").Eval(*context)[0];
  };
  // With a margin of 1 in log p the ramp runs from m^2 = 2 (log p = threshold + 1) to m^2 = 4.
  context->SetNumericParameter(monitor.GetParameterIndex("margin"), 1.0);
  CHECK(scale(0.0) == 1.0);
  CHECK(scale(1.0) == 1.0);                     // m^2 = 1 < 2: before the ramp
  CHECK(scale(std::sqrt(3.0)) == Approx(3.0));  // m^2 = 3: half way, 1 + 4 / 2
  CHECK(scale(2.0) == Approx(5.0));             // at the boundary
  CHECK(scale(4.0) == 5.0);                     // beyond it, held
}
