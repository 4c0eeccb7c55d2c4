#include "blocks/sources/constant.h"

namespace handsim {

Constant::Constant(const Vector& value, std::string unit) {
  value_ = DeclareNumericParameter(
      {"value", value, std::move(unit), -kInfinity, kInfinity, "the constant output"});
  DeclareVectorOutputPort("y", static_cast<int>(value.size()), &Constant::CalcOutput,
                          DependsOn::NoInputs().Sampled());
}

void Constant::CalcOutput(const Context& context, VectorView y) const {
  y = context.get_numeric_parameter(value_);
}

}  // namespace handsim
