#include "blocks/continuous/integrator.h"

namespace handsim {

Integrator::Integrator(int size) : Integrator(Vector::Zero(size)) {}

Integrator::Integrator(const Vector& initial_value) {
  const int n = static_cast<int>(initial_value.size());
  DeclareVectorInputPort("u", n);
  DeclareContinuousState(initial_value);
  DeclareVectorOutputPort("y", n, &Integrator::CalcOutput, DependsOn::NoInputs());
}

void Integrator::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  derivatives = EvalVectorInput(context, InputPortIndex{0});
}

void Integrator::CalcOutput(const Context& context, VectorView y) const {
  y = context.get_continuous_state();
}

}  // namespace handsim
