// Saturation: clips each element of the input to [lower, upper], the limits of an actuator or a
// sensor. The limits are the parameters "lower" and "upper" (scalars for every element, or one
// per element); either may be infinite for a one-sided limit.
#pragma once

#include <string>

#include "framework/leaf_system.h"

namespace handsim {

class Saturation final : public LeafSystem {
 public:
  /// The same limits for each of `size` elements, in `unit`. Requires lower <= upper.
  Saturation(double lower, double upper, int size = 1, std::string unit = "1");
  /// Per-element limits; the size is that of `lower` and `upper`. Requires lower <= upper.
  Saturation(const Vector& lower, const Vector& upper, std::string unit = "1");

 private:
  void CalcOutput(const Context& context, VectorView y) const;
  ParameterIndex lower_;
  ParameterIndex upper_;
  bool scalar_limits_;
};

}  // namespace handsim
