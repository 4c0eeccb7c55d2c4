// Sum: y = s0 u0 + s1 u1 + ..., elementwise over inputs of equal size, each sign s_i +1 or -1
// (Simulink's Sum block with a list of signs such as "+-+").
#pragma once

#include <string_view>
#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

class Sum final : public LeafSystem {
 public:
  /// One input per character of `signs`, each '+' or '-'; inputs "u0", "u1", ... and output "y",
  /// all of `size` elements.
  explicit Sum(std::string_view signs, int size = 1);
  /// One input per element of `signs`, each +1 or -1.
  explicit Sum(const std::vector<int>& signs, int size = 1);

  /// The sign of input `i`: +1 or -1.
  int sign(int i) const { return static_cast<int>(signs_.at(i)); }

 private:
  void CalcOutput(const Context& context, VectorView y) const;
  std::vector<double> signs_;
};

}  // namespace handsim
