// Integrator: continuous state x with dx/dt = u and output y = x. Its output does not depend on
// its input directly, so it breaks algebraic loops.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

class Integrator final : public LeafSystem {
 public:
  explicit Integrator(int size = 1);
  explicit Integrator(const Vector& initial_value);

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcOutput(const Context& context, VectorView y) const;
};

}  // namespace handsim
