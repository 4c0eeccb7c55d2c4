// Product: elementwise product and quotient of inputs of equal size, y = u0 * u1 / u2 ... as given
// by an operator string such as "**/" (Simulink's Product block in elementwise mode).
#pragma once

#include <string_view>
#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

class Product final : public LeafSystem {
 public:
  /// One input per character of `ops`: '*' multiplies by that input, '/' divides by it (a leading
  /// '/' gives the reciprocal 1 / u0). Inputs "u0", "u1", ... and output "y", all of `size`
  /// elements. A division by zero gives inf or NaN, which the framework reports as a
  /// SimulationError naming this output.
  explicit Product(std::string_view ops, int size = 1);
  /// Elementwise product of `num_inputs` inputs.
  explicit Product(int num_inputs, int size = 1);

  bool divides(int i) const { return divides_.at(i) != 0; }

 private:
  void CalcOutput(const Context& context, VectorView y) const;
  std::vector<char> divides_;
};

}  // namespace handsim
