// Derivative: a filtered (realisable) derivative y = s/(tau s + 1) u, element by element. For
// rates of measured signals; tau [s] bounds the bandwidth and so the noise gain (at most 1/tau).
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

class Derivative final : public LeafSystem {
 public:
  /// Realised as x' = (u - x)/tau, y = (u - x)/tau: x is u lagged by tau, so the output depends
  /// on u directly. The state starts at zero, so a nonzero u(0) gives y(0) = u(0)/tau (the
  /// filtered derivative of a step from zero at t = 0); set the state in the Context to u(0) to
  /// start without that kick. The parameter "tau" [s] must be > 0.
  explicit Derivative(double tau, int size = 1);

  ParameterIndex tau_index() const { return tau_; }

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcOutput(const Context& context, VectorView y) const;
  ParameterIndex tau_;
};

}  // namespace handsim
