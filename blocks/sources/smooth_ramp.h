// SmoothRamp: a demand that moves from one value to another along a half-cosine over a given
// time and then holds, with its first and second derivatives -- the smooth approach of a finger
// to an object (paper 003, case 4: "the finger is controlled via r_d so that it touches the
// object"), whose controller needs r_d, r_d' and r_d''.
#pragma once

#include <string>

#include "framework/leaf_system.h"

namespace handsim {

struct SmoothRampOptions {
  double start = 0;       ///< value before start_time (output unit)
  double end = 1;         ///< value after start_time + duration
  double start_time = 0;  ///< [s], >= 0
  double duration = 1;    ///< [s], > 0
};

class SmoothRamp final : public LeafSystem {
 public:
  /// Outputs "y" [unit], "y_dot" [unit/s], "y_ddot" [unit/s^2]: with tau = (t - t0) / T in
  /// [0, 1], y = start + (end - start) (1 - cos(pi tau)) / 2 and its exact derivatives; constant
  /// outside (the acceleration steps at both ends, the speed is continuous). They are slices of
  /// the output "trajectory" (3) = (y, y_dot, y_ddot), computed once for all three. Parameters
  /// "start", "end" [unit], "start_time", "duration" [s].
  explicit SmoothRamp(const SmoothRampOptions& options, std::string unit = "1");

 private:
  void CalcTrajectory(const Context& context, VectorView y) const;

  ParameterIndex start_, end_, start_time_, duration_;
};

}  // namespace handsim
