// The band-pass filter of paper 004's perturbation interface (section 4.1, Fig 3): only interaction
// between f_low and f_high (0.5-10 Hz by default; 2-10 Hz in Fig 3's example) changes the
// stiffness. The paper gives the band but not the filter; handsim uses a Butterworth high-pass at
// f_low cascaded with a Butterworth low-pass at f_high, each of order 2 * sections_per_edge,
// discretised by the bilinear transform with the edges pre-warped (so the -3 dB points are exact),
// run as second-order sections (direct form II transposed) on every channel.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace handsim::learning {

struct BandPassOptions {
  double low_hz = 0.5;          ///< lower edge f_low [Hz], > 0
  double high_hz = 10.0;        ///< upper edge f_high [Hz], in (f_low, 0.5 / sample_period)
  double sample_period = 0.002; ///< [s], > 0 (paper 004: dt = 0.002 s)
  int sections_per_edge = 2;    ///< [1, 8]: each edge is a Butterworth of order 2 * this
};

/// One biquad, y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) u.
struct SecondOrderSection {
  double b0, b1, b2, a1, a2;
};

class BandPassFilter {
 public:
  BandPassFilter(const BandPassOptions& options, int channels);

  int channels() const { return channels_; }
  const BandPassOptions& options() const { return options_; }
  const std::vector<SecondOrderSection>& sections() const { return sections_; }

  /// Zero state (as if the input had always been 0).
  void Reset();
  /// One sample of every channel: input u, output y (both `channels` long). No allocation.
  void Step(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y);
  /// The same step on a delay state kept elsewhere (a block's discrete state): `state` is
  /// state_rows() x channels, zero for a filter at rest. The filter itself is not changed.
  void Step(Eigen::Ref<Eigen::MatrixXd> state, const Eigen::Ref<const Eigen::VectorXd>& u,
            Eigen::Ref<Eigen::VectorXd> y) const;
  /// Delay values per channel: 2 per second-order section.
  int state_rows() const { return 2 * static_cast<int>(sections_.size()); }
  /// The discrete filter's response H(exp(j 2 pi f T)) at f [Hz], from its coefficients.
  std::complex<double> FrequencyResponse(double frequency_hz) const;

 private:
  BandPassOptions options_;
  int channels_;
  std::vector<SecondOrderSection> sections_;
  Eigen::MatrixXd state_;  // 2 delay values per section (rows) and channel (columns)
};

}  // namespace handsim::learning
