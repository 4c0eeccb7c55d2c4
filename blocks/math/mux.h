// Mux: concatenates its inputs, of the sizes given, into one output vector (for example, joint
// positions of several fingers into one state vector).
#pragma once

#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

class Mux final : public LeafSystem {
 public:
  /// Inputs "u0", "u1", ... of sizes `input_sizes` (each >= 1); output "y" of their total size,
  /// u0 first.
  explicit Mux(const std::vector<int>& input_sizes);

 private:
  void CalcOutput(const Context& context, VectorView y) const;
};

}  // namespace handsim
