// PerturbationInterface: paper 004's teaching interfaces (section 4, Fig 2-3) as one sampled
// block. Every `sample_period` it band-passes the interaction signal (position error or sensed
// force/torque; learning::BandPassFilter), keeps the last S seconds of it (the window [t - S, t]),
// takes their covariance Sigma (eq 7) and maps it to a stiffness:
//  - Cartesian (3 channels): eq 9-10, K = Q Gamma Q^T with Gamma_i from Sigma's eigenvalues;
//  - joint space (N channels): one stiffness per joint from Sigma's diagonal.
// Gamma_i is eq 8 (wiggling only lowers the stiffness from k_max), or with the grasp pressure
// input, eq 12 (clipped to [k_min, k_max], errata): k_d raised by pressure between psi_low and
// psi_high, lowered by perturbation between lambda_low and lambda_high.
#pragma once

#include <string>

#include "framework/leaf_system.h"
#include "learning/band_pass_filter.h"
#include "learning/teaching_stiffness.h"

namespace handsim {

enum class StiffnessSpace {
  kCartesian,  ///< 3 channels; output K_P (3x3)
  kJoint,      ///< N channels; output diag(K) (N)
};

/// The block's structure (fixed when it is built). Numeric settings are parameters (below).
struct PerturbationInterfaceOptions {
  StiffnessSpace space = StiffnessSpace::kCartesian;
  int channels = 3;                    ///< N: 3 for kCartesian; [1, 64] for kJoint
  double sample_period = 0.002;        ///< [s], (0, 1]; paper 004: dt = 0.002 s
  double band_low = 0.5;               ///< f_low [Hz], (0, band_high); paper 004: 0.5 Hz
  double band_high = 10.0;             ///< f_high [Hz], (band_low, Nyquist); paper 004: 10 Hz
  int sections_per_edge = 2;           ///< [1, 8]: each band edge a Butterworth of order 2 * this
  double window = 0.5;                 ///< S [s]: at least 2 samples, at most 10^5
  bool pressure = false;               ///< add input "grasp_pressure" and use eq 12 instead of eq 8
  std::string interaction_unit = "m";  ///< the unit u of the interaction signal: "m", "N", "N*m"
  // Defaults of the parameters of the same names (paper 004's values where it gives them).
  double k_min = 70.0;       ///< [N/m or N*m/rad]
  double k_max = 1000.0;     ///< [N/m or N*m/rad]
  double lambda_low = 0.0;   ///< [u^2]
  double lambda_high = 1.0;  ///< [u^2]
  double k_d = 535.0;        ///< [N/m or N*m/rad] (pressure only)
  double psi_low = 0.0;      ///< [Pa] (pressure only)
  double psi_high = 1e4;     ///< [Pa] (pressure only)
};

class PerturbationInterface final : public LeafSystem {
 public:
  /// Inputs: "interaction" (N) [u]; with `pressure`, "grasp_pressure" (1) [Pa] (psi of eq 11,
  /// e.g. from ArtificialSkin). Outputs, held between samples: "stiffness" (9, column-major
  /// 3x3 K_P [N/m], kCartesian; or N, diag K [N*m/rad], kJoint), "covariance" (N*N,
  /// column-major) [u^2], the window's Sigma.
  /// Parameters (defaults from the options): "k_min", "k_max" [N/m or N*m/rad], [0, 1e6];
  /// "lambda_low", "lambda_high" [u^2], [0, inf); with `pressure` also "k_d" [N/m or N*m/rad],
  /// [0, 1e6], "psi_low", "psi_high" [Pa], [0, inf). At each sample
  /// k_min <= k_max, lambda_low < lambda_high, k_min <= k_d <= k_max and psi_low < psi_high
  /// must hold, or the run stops with an error naming the block and the parameters.
  /// Throws DiagramError for options outside their ranges, naming the option.
  explicit PerturbationInterface(const PerturbationInterfaceOptions& options = {});

  const PerturbationInterfaceOptions& options() const { return options_; }
  /// The band-pass filter (its coefficients and frequency response); its own state is unused.
  const learning::BandPassFilter& filter() const { return filter_; }
  /// M: samples in the window, S / sample_period rounded.
  int window_samples() const { return window_samples_; }

 private:
  void Update(const Context& context, DiscreteValues* next) const;
  void CalcStiffness(const Context& context, VectorView stiffness) const;
  void CalcCovariance(const Context& context, VectorView covariance) const;
  // The maps of eq 8 and eq 12 from the parameters, read once per sample.
  learning::PerturbationStiffnessMap PerturbationMap(const Context& context) const;
  learning::PressureStiffnessMap PressureMap(const Context& context) const;
  void CheckParameters(const Context& context) const;

  PerturbationInterfaceOptions options_;
  learning::BandPassFilter filter_;
  int n_;
  int window_samples_;
  int stiffness_size_;
  // Layout of the one discrete state group.
  int filter_offset_, ring_offset_, count_offset_, next_offset_, stiffness_offset_,
      covariance_offset_;
  InputPortIndex interaction_, pressure_;
  ParameterIndex k_min_, k_max_, lambda_low_, lambda_high_, k_d_, psi_low_, psi_high_;
};

}  // namespace handsim
