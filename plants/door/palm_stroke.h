// The arm's prescribed pull in paper 001's door tries: the palm rests `settle` [s] at the start
// of each try (tries every `try_duration` [s]), then moves along the pull at `speed` [m/s] for
// `stroke` [m] and stops. Shared by the door's plants.
#pragma once

#include <algorithm>
#include <cmath>

#include "framework/context.h"
#include "framework/types.h"

namespace handsim {

struct PalmStroke {
  double try_duration = 2.5;  ///< [s], > settle + stroke / speed
  double settle = 0.1;        ///< [s], >= 0
  double speed = 0.05;        ///< [m/s], > 0
  double stroke = 0.1;        ///< [m], > 0

  /// The palm's travel [m] at time t, and its rate [m/s] into `rate`.
  double Travel(double t, double* rate = nullptr) const {
    const double local = t - try_duration * std::floor(t / try_duration + 1e-12);
    const double moving = local - settle;
    if (rate != nullptr) *rate = moving >= 0 && speed * moving < stroke ? speed : 0.0;
    return std::clamp(speed * moving, 0.0, stroke);
  }
  /// The first time after t at which the palm starts or stops moving (kInfinity: none).
  double NextKink(double t) const {
    const double stop = settle + stroke / speed;
    const double start = try_duration * std::floor(t / try_duration);
    for (int k = 0; k < 2; ++k) {
      const double base = start + k * try_duration;
      if (base + settle > t) return base + settle;
      if (base + stop > t) return base + stop;
    }
    return kInfinity;
  }
};

/// A PalmStroke from a leaf's parameters "settle_time", "pull_speed" and "stroke".
inline PalmStroke ReadPalmStroke(const Context& context, double try_duration, ParameterIndex settle,
                                 ParameterIndex speed, ParameterIndex stroke) {
  PalmStroke p;
  p.try_duration = try_duration;
  p.settle = context.get_numeric_parameter_scalar(settle);
  p.speed = context.get_numeric_parameter_scalar(speed);
  p.stroke = context.get_numeric_parameter_scalar(stroke);
  return p;
}

}  // namespace handsim
