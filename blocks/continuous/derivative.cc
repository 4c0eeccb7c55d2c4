#include "blocks/continuous/derivative.h"

#include <cmath>
#include <limits>
#include <string>

#include "framework/check.h"

namespace handsim {

Derivative::Derivative(double tau, int size) {
  HANDSIM_THROW_UNLESS(
      tau > 0 && std::isfinite(tau), *this,
      "the filter time constant tau must be > 0 s and finite, not " + FormatNumber(tau));
  HANDSIM_THROW_UNLESS(size >= 1, *this, "size must be >= 1, not " + std::to_string(size));
  tau_ = DeclarePositiveParameter("tau", tau, "s",
                                  "time constant of the derivative filter s/(tau s + 1)");
  DeclareVectorInputPort("u", size);
  DeclareContinuousState(size);
  DeclareVectorOutputPort("y", size, &Derivative::CalcOutput, DependsOn::AllInputs());
}

void Derivative::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  const double tau = context.get_numeric_parameter_scalar(tau_);
  derivatives =
      (EvalVectorInput(context, InputPortIndex{0}) - context.get_continuous_state()) / tau;
}

void Derivative::CalcOutput(const Context& context, VectorView y) const {
  const double tau = context.get_numeric_parameter_scalar(tau_);
  y = (EvalVectorInput(context, InputPortIndex{0}) - context.get_continuous_state()) / tau;
}

}  // namespace handsim
