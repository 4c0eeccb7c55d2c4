// Gain: y = K u, with K a scalar (any input size) or a matrix (size rows x cols). K is the
// parameter "K".
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

class Gain final : public LeafSystem {
 public:
  /// Scalar gain on a vector of `size` elements.
  Gain(double k, int size = 1);
  /// Matrix gain: u has K.cols() elements, y has K.rows().
  explicit Gain(const Matrix& k);

 private:
  void CalcOutput(const Context& context, VectorView y) const;
  ParameterIndex k_;
  bool scalar_;
};

}  // namespace handsim
