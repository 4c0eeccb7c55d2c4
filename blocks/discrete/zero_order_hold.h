// ZeroOrderHold: samples its input every `period` seconds (from `offset`) and holds it; the output
// is the held value, so it does not depend on the input directly.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

class ZeroOrderHold final : public LeafSystem {
 public:
  ZeroOrderHold(double period, int size = 1, double offset = 0);
  double period() const { return period_; }

 private:
  void Latch(const Context& context, DiscreteValues* next) const;
  void CalcOutput(const Context& context, VectorView y) const;
  double period_;
};

}  // namespace handsim
