// Teaching signals (paper 004 eq 7-12, Fig 3) against independent truths: the band-pass
// filter's gain and phase, measured by fitting a sinusoid to its simulated steady-state output,
// against the analytic Butterworth transfer function (written from its poles) at the bilinear
// transform's pre-warped frequency; Fig 3's sinusoid 3 -> 12 -> 6 -> 1 Hz through the 2-10 Hz
// band gives a stiffness that drops only while the frequency is in band; the windowed covariance
// and the stiffness maps of eq 8 (as corrected), 10, 11 and 12 against hand computations.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <complex>
#include <numbers>

#include "learning/band_pass_filter.h"
#include "learning/teaching_stiffness.h"
#include "sampling.h"

using namespace handsim::learning;
using handsim_test::Mat;
using handsim_test::Vec;
using Catch::Contains;

namespace {

constexpr double kPi = std::numbers::pi;

// Butterworth of order n, cutoff wc [rad/s], from its poles p_k = wc exp(j pi (2k + n + 1) / (2n)):
// low-pass wc^n / prod (s - p_k), high-pass s^n / prod (s - p_k).
std::complex<double> Butterworth(std::complex<double> s, double wc, int n, bool high_pass) {
  std::complex<double> denominator = 1.0;
  for (int k = 0; k < n; ++k) {
    denominator *= s - std::polar(wc, kPi * (2.0 * k + n + 1) / (2.0 * n));
  }
  return (high_pass ? std::pow(s, n) : std::complex<double>(std::pow(wc, n))) / denominator;
}

// The analog band-pass the filter is designed from, at the analog frequency that the bilinear
// transform maps to f: w_a = (2/T) tan(pi f T), edges pre-warped the same way.
std::complex<double> AnalogResponse(double f, const BandPassOptions& o) {
  const double t = o.sample_period;
  auto warp = [t](double hz) { return 2.0 / t * std::tan(kPi * hz * t); };
  const std::complex<double> s(0.0, warp(f));
  const int n = 2 * o.sections_per_edge;
  return Butterworth(s, warp(o.low_hz), n, true) * Butterworth(s, warp(o.high_hz), n, false);
}

// Gain and phase of the filter at f, measured: run a unit sinusoid for `seconds`, fit
// y = a sin + b cos over the last whole periods (least squares).
std::complex<double> MeasuredResponse(double f, const BandPassOptions& o, double seconds) {
  BandPassFilter filter(o, 1);
  const int steps = static_cast<int>(seconds / o.sample_period);
  const int periods_kept = std::max(1, static_cast<int>(0.3 * seconds * f));
  const int kept = static_cast<int>(std::round(periods_kept / f / o.sample_period));
  Eigen::MatrixXd design(kept, 2);
  Eigen::VectorXd output(kept);
  Eigen::VectorXd u(1), y(1);
  for (int i = 0; i < steps; ++i) {
    const double phase = 2 * kPi * f * i * o.sample_period;
    u[0] = std::sin(phase);
    filter.Step(u, y);
    const int row = i - (steps - kept);
    if (row >= 0) {
      design.row(row) << std::sin(phase), std::cos(phase);
      output[row] = y[0];
    }
  }
  const Eigen::Vector2d ab = design.colPivHouseholderQr().solve(output);
  // a sin + b cos = Im{(a + j b) exp(j phase)}: the response is a + j b.
  return {ab[0], ab[1]};
}

}  // namespace

TEST_CASE("band-pass gain and phase at 0.1, 2, 5, 20 Hz match the analytic transfer function") {
  BandPassOptions options;  // 0.5-10 Hz, T = 0.002 s, two sections per edge (order 4 each)
  for (double f : {0.1, 2.0, 5.0, 20.0}) {
    const std::complex<double> analytic = AnalogResponse(f, options);
    const std::complex<double> measured = MeasuredResponse(f, options, f < 1.0 ? 300.0 : 40.0);
    INFO("f = " << f << " Hz: analytic " << analytic << ", measured " << measured);
    CHECK(std::abs(measured) == Approx(std::abs(analytic)).epsilon(2e-3));
    CHECK(std::abs(std::arg(measured / analytic)) < 2e-3);
    // The coefficients' own response is the analog one at the warped frequency, to rounding.
    CHECK(std::abs(BandPassFilter(options, 1).FrequencyResponse(f) - analytic) <
          1e-9 * std::max(1.0, std::abs(analytic)));
  }
  // Butterworth magnitudes: 1 / sqrt(1 + (wl/w)^2n) / sqrt(1 + (w/wh)^2n), order n = 4; at the
  // edges -3 dB of each (pre-warping makes them exact).
  const BandPassFilter filter(options, 1);
  CHECK(std::abs(filter.FrequencyResponse(0.5)) ==
        Approx(1.0 / std::sqrt(2.0) / std::sqrt(1.0 + std::pow(0.5 / 10.0, 8))).epsilon(1e-4));
  CHECK(std::abs(filter.FrequencyResponse(3.0)) > 0.99);
  CHECK(std::abs(filter.FrequencyResponse(0.1)) < 2e-3);  // (0.1 / 0.5)^4 = 1.6e-3
}

TEST_CASE("Fig 3: the stiffness drops only while the sinusoid's frequency is in the 2-10 Hz band") {
  BandPassOptions options;
  options.low_hz = 2.0;
  options.high_hz = 10.0;
  options.sample_period = 0.002;
  BandPassFilter filter(options, 1);
  const int window = 250;  // S = 0.5 s
  WindowedCovariance covariance(1, window);
  const double amplitude = 0.01;  // [m]; in band the filtered variance is amplitude^2 / 2
  PerturbationStiffnessMap map;   // k_min 70, k_max 1000 N/m
  map.lambda_low = 0.35 * amplitude * amplitude / 2;
  map.lambda_high = 0.75 * amplitude * amplitude / 2;
  // 3 s each at 3, 12, 6 and 1 Hz, phase-continuous.
  const double frequencies[4] = {3.0, 12.0, 6.0, 1.0};
  double phase = 0.0;
  Eigen::VectorXd u(1), y(1);
  std::vector<double> stiffness;
  for (double f : frequencies) {
    for (int i = 0; i < 1500; ++i) {
      phase += 2 * kPi * f * options.sample_period;
      u[0] = amplitude * std::sin(phase);
      filter.Step(u, y);
      covariance.Push(y);
      stiffness.push_back(CartesianStiffnessFromCovariance(covariance.Covariance(), map)(0, 0));
    }
  }
  // The last 2 s of each segment (filter and window settled): in band (3, 6 Hz) the stiffness is
  // at k_min; out of band (12 Hz above, 1 Hz below) it stays at k_max.
  auto segment_range = [&](int segment) {
    double low = 1e9, high = -1e9;
    for (int i = segment * 1500 + 500; i < (segment + 1) * 1500; ++i) {
      low = std::min(low, stiffness[static_cast<std::size_t>(i)]);
      high = std::max(high, stiffness[static_cast<std::size_t>(i)]);
    }
    return std::pair{low, high};
  };
  CHECK(segment_range(0) == std::pair{70.0, 70.0});
  CHECK(segment_range(1) == std::pair{1000.0, 1000.0});
  CHECK(segment_range(2) == std::pair{70.0, 70.0});
  CHECK(segment_range(3) == std::pair{1000.0, 1000.0});
}

TEST_CASE("eq 7: the windowed covariance of the last M samples, by hand") {
  WindowedCovariance window(2, 3);
  for (double v : {1.0, 2.0, 3.0, 4.0}) window.Push(Vec({v, -2.0 * v}));
  CHECK(window.full());
  // The last three: (2,-4) (3,-6) (4,-8): mean (3,-6), 1/M sums: xx 2/3, xy -4/3, yy 8/3.
  CHECK((window.Mean() - Vec({3.0, -6.0})).norm() < 1e-14);
  CHECK((window.Covariance() - Mat(2, 2, {2.0 / 3, -4.0 / 3, -4.0 / 3, 8.0 / 3})).norm() < 1e-14);
}

TEST_CASE("eq 8 (corrected), eq 10, eq 11 and eq 12 (clipped) by hand") {
  PerturbationStiffnessMap map;  // k 70..1000
  map.lambda_low = 1.0;
  map.lambda_high = 3.0;
  CHECK(PerturbationStiffness(0.5, map) == 1000.0);
  CHECK(PerturbationStiffness(2.0, map) == Approx(1000.0 - 930.0 / 2.0));  // 535
  CHECK(PerturbationStiffness(2.5, map) == Approx(1000.0 - 930.0 * 0.75));
  CHECK(PerturbationStiffness(4.0, map) == 70.0);
  // eq 10: K has Sigma's eigenvectors, eigenvalues mapped by eq 8.
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(0.4).toRotationMatrix();
  const Eigen::Matrix2d sigma = r * Eigen::Vector2d(4.0, 2.0).asDiagonal() * r.transpose();
  const Eigen::MatrixXd k = CartesianStiffnessFromCovariance(sigma, map);
  CHECK((k * r.col(0) - 70.0 * r.col(0)).norm() < 1e-10);
  CHECK((k * r.col(1) - 535.0 * r.col(1)).norm() < 1e-10);
  // joint space: the diagonal of Sigma
  const Eigen::VectorXd joints = JointStiffnessFromCovariance(Mat(2, 2, {0.5, 0.3, 0.3, 2.0}), map);
  CHECK(joints[0] == 1000.0);
  CHECK(joints[1] == Approx(535.0));
  // eq 11: both sides within epsilon: the mean of the maxima; otherwise 0.
  CHECK(GraspPressure(Vec({1.0, 3.0}), Vec({2.5}), 1.0) == Approx(2.75));
  CHECK(GraspPressure(Vec({1.0, 3.0}), Vec({2.5}), 0.4) == 0.0);
  // eq 12: k_d + (k_max - k_d) / (psi_h - psi_l) max(psi - psi_l, 0)
  //            - (k_d - k_min) / (lambda_h - lambda_l) max(lambda - lambda_l, 0), clipped.
  PressureStiffnessMap pressure;  // 70, 535, 1000
  pressure.psi_low = 1.0;
  pressure.psi_high = 5.0;
  pressure.lambda_low = 1.0;
  pressure.lambda_high = 3.0;
  CHECK(PressureAndPerturbationStiffness(3.0, 0.0, pressure) == Approx(535.0 + 465.0 / 4.0 * 2.0));
  CHECK(PressureAndPerturbationStiffness(0.0, 2.0, pressure) == Approx(535.0 - 465.0 / 2.0));
  CHECK(PressureAndPerturbationStiffness(3.0, 2.0, pressure) == Approx(535.0 + 232.5 - 232.5));
  CHECK(PressureAndPerturbationStiffness(9.0, 0.0, pressure) == 1000.0);  // clipped above
  CHECK(PressureAndPerturbationStiffness(0.0, 9.0, pressure) == 70.0);    // clipped below
}

TEST_CASE("teaching filters refuse bad parameters naming them") {
  BandPassOptions options;
  options.high_hz = 300.0;  // above the 250 Hz Nyquist frequency at T = 0.002 s
  CHECK_THROWS_WITH(BandPassFilter(options, 1), Contains("BandPassFilter") && Contains("high_hz"));
  options.high_hz = 0.2;  // below low_hz
  CHECK_THROWS_WITH(BandPassFilter(options, 1), Contains("high_hz"));
  CHECK_THROWS_WITH(WindowedCovariance(3, 1), Contains("WindowedCovariance") && Contains("window"));
  PerturbationStiffnessMap map;
  map.lambda_high = map.lambda_low;
  CHECK_THROWS_WITH(PerturbationStiffness(1.0, map), Contains("lambda_high"));
}
