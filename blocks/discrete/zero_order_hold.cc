#include "blocks/discrete/zero_order_hold.h"

namespace handsim {

ZeroOrderHold::ZeroOrderHold(double period, int size, double offset) : period_(period) {
  DeclareVectorInputPort("u", size);
  DeclareDiscreteState(size);
  DeclareVectorOutputPort("y", size, &ZeroOrderHold::CalcOutput, DependsOn::NoInputs().Sampled());
  DeclarePeriodicDiscreteUpdateEvent(period, offset, &ZeroOrderHold::Latch);
}

void ZeroOrderHold::Latch(const Context& context, DiscreteValues* next) const {
  next->get_mutable_vector() = EvalVectorInput(context, InputPortIndex{0});
}

void ZeroOrderHold::CalcOutput(const Context& context, VectorView y) const {
  y = context.get_discrete_state();
}

}  // namespace handsim
