// Constant: outputs a fixed vector, held as the parameter "value" so that it can be changed by
// name without rebuilding the diagram.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

class Constant final : public LeafSystem {
 public:
  /// `unit` is the SI unit of the value, for parameter listings.
  explicit Constant(const Vector& value, std::string unit = "1");
  explicit Constant(double value, std::string unit = "1")
      : Constant(Vector::Constant(1, value), std::move(unit)) {}

 private:
  void CalcOutput(const Context& context, VectorView y) const;
  ParameterIndex value_;
};

}  // namespace handsim
