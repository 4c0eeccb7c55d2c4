// PressureSensor: the single-point tactile sensor on a BERUL fingertip (paper 003 Sec 5, ConTacts
// C500): samples the contact force at the controller rate and holds volts = force / gain + noise,
// gain = 4.33 N/V (errata: the paper's force levels all use it; 0.01 V = 0.0433 N).
//
// The noise of sample k is noise_std * n_k with n_k standard normal, a pure function of (seed, k)
// (SignalGenerator::StandardNormalSample), so runs are reproducible and thread-independent.
#pragma once

#include <cstdint>

#include "framework/leaf_system.h"

namespace handsim {

struct PressureSensorParameters {
  double sample_period = 1e-3;  ///< [s], > 0: the paper's 1 kHz loop (fixed at construction)
  double gain = 4.33;           ///< [N/V], > 0: force per output volt
  double noise_std = 0.0;       ///< [V], >= 0: standard deviation of the output noise
  std::uint64_t seed = 0;       ///< [1], in [0, 2^53]: selects the noise sequence
};

class PressureSensor final : public LeafSystem {
 public:
  /// Input "force" (1) [N]; output "volts" (1) [V], the value held since the last sample (no
  /// direct feedthrough; 0 before the first sample at t = 0). Samples at k * sample_period.
  /// Parameters "gain" [N/V], "noise_std" [V], "seed" [1]. Throws DiagramError for a value
  /// outside its range.
  explicit PressureSensor(const PressureSensorParameters& p = {});

  double sample_period() const { return sample_period_; }

 private:
  void Sample(const Context& context, DiscreteValues* next) const;
  void CalcVolts(const Context& context, VectorView y) const;

  double sample_period_;
  ParameterIndex gain_, noise_std_, seed_;
};

}  // namespace handsim
