#include "learning/band_pass_filter.h"

#include <cmath>
#include <numbers>
#include <string>

#include "learning/validation.h"

namespace handsim::learning {

namespace {

constexpr const char* kLearner = "BandPassFilter";

// Bilinear transform s = (2/T)(1 - z^-1)/(1 + z^-1) of the analog section
// (n2 s^2 + n1 s + n0) / (s^2 + d1 s + d0).
SecondOrderSection Bilinear(double n2, double n1, double n0, double d1, double d0, double period) {
  const double c = 2.0 / period;
  const double c2 = c * c;
  const double a0 = c2 + d1 * c + d0;
  return {(n2 * c2 + n1 * c + n0) / a0, (2.0 * n0 - 2.0 * n2 * c2) / a0,
          (n2 * c2 - n1 * c + n0) / a0, (2.0 * d0 - 2.0 * c2) / a0, (c2 - d1 * c + d0) / a0};
}

}  // namespace

BandPassFilter::BandPassFilter(const BandPassOptions& options, int channels)
    : options_(options), channels_(channels) {
  RequireInRange(options.sample_period, 1e-9, 1e3, kLearner, "sample_period", "s");
  const double nyquist = 0.5 / options.sample_period;
  RequireInRange(options.low_hz, 1e-9, nyquist, kLearner, "low_hz", "Hz");
  RequireInRange(options.high_hz, options.low_hz * (1.0 + 1e-9), nyquist * (1.0 - 1e-9), kLearner,
                 "high_hz (must exceed low_hz and stay below the Nyquist frequency)", "Hz");
  if (options.sections_per_edge < 1 || options.sections_per_edge > 8) {
    ThrowInvalidInput(kLearner, "sections_per_edge", "must be in [1, 8]");
  }
  if (channels < 1) ThrowInvalidInput(kLearner, "channels", "must be >= 1");
  // Pre-warped analog edges: the bilinear transform maps analog w_a = (2/T) tan(w T / 2) to w.
  const double t = options.sample_period;
  const double w_low = 2.0 / t * std::tan(std::numbers::pi * options.low_hz * t);
  const double w_high = 2.0 / t * std::tan(std::numbers::pi * options.high_hz * t);
  const int order = 2 * options.sections_per_edge;
  for (int i = 0; i < options.sections_per_edge; ++i) {
    // Butterworth pole pair i of order n: damping 2 zeta = 2 sin((2i + 1) pi / (2n)).
    const double two_zeta = 2.0 * std::sin((2.0 * i + 1.0) * std::numbers::pi / (2.0 * order));
    // high-pass s^2 / (s^2 + 2 zeta w s + w^2) and low-pass w^2 / (s^2 + 2 zeta w s + w^2)
    sections_.push_back(Bilinear(1.0, 0.0, 0.0, two_zeta * w_low, w_low * w_low, t));
    sections_.push_back(Bilinear(0.0, 0.0, w_high * w_high, two_zeta * w_high, w_high * w_high, t));
  }
  state_ = Eigen::MatrixXd::Zero(2 * static_cast<Eigen::Index>(sections_.size()), channels_);
}

void BandPassFilter::Reset() { state_.setZero(); }

void BandPassFilter::Step(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y) {
  Step(state_, u, y);
}

void BandPassFilter::Step(Eigen::Ref<Eigen::MatrixXd> state, const Eigen::Ref<const Eigen::VectorXd>& u,
                          Eigen::Ref<Eigen::VectorXd> y) const {
  if (u.size() != channels_ || y.size() != channels_) {
    ThrowInvalidInput(kLearner, "sample", "input and output need " + std::to_string(channels_) + " elements");
  }
  if (state.rows() != state_rows() || state.cols() != channels_) {
    ThrowInvalidInput(kLearner, "state", "needs " + std::to_string(state_rows()) + " x " +
                                             std::to_string(channels_) + " delay values");
  }
  for (int channel = 0; channel < channels_; ++channel) {
    double value = u[channel];
    for (std::size_t s = 0; s < sections_.size(); ++s) {
      const SecondOrderSection& q = sections_[s];
      double& z1 = state(2 * static_cast<Eigen::Index>(s), channel);
      double& z2 = state(2 * static_cast<Eigen::Index>(s) + 1, channel);
      const double out = q.b0 * value + z1;  // direct form II transposed
      z1 = q.b1 * value - q.a1 * out + z2;
      z2 = q.b2 * value - q.a2 * out;
      value = out;
    }
    y[channel] = value;
  }
}

std::complex<double> BandPassFilter::FrequencyResponse(double frequency_hz) const {
  const std::complex<double> z_inverse =
      std::polar(1.0, -2.0 * std::numbers::pi * frequency_hz * options_.sample_period);
  std::complex<double> h = 1.0;
  for (const SecondOrderSection& q : sections_) {
    h *= (q.b0 + z_inverse * (q.b1 + z_inverse * q.b2)) / (1.0 + z_inverse * (q.a1 + z_inverse * q.a2));
  }
  return h;
}

}  // namespace handsim::learning
