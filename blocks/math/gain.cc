#include "blocks/math/gain.h"

namespace handsim {

Gain::Gain(double k, int size) : scalar_(true) {
  k_ = DeclareNumericParameter("K", k, "1", -kInfinity, kInfinity, "scalar gain");
  DeclareVectorInputPort("u", size);
  DeclareVectorOutputPort("y", size, &Gain::CalcOutput, DependsOn::AllInputs().Sampled());
}

Gain::Gain(const Matrix& k) : scalar_(false) {
  k_ = DeclareNumericParameter({"K", k, "1", -kInfinity, kInfinity, "gain matrix"});
  DeclareVectorInputPort("u", static_cast<int>(k.cols()));
  DeclareVectorOutputPort("y", static_cast<int>(k.rows()), &Gain::CalcOutput,
                          DependsOn::AllInputs().Sampled());
}

void Gain::CalcOutput(const Context& context, VectorView y) const {
  const ConstVectorView u = EvalVectorInput(context, InputPortIndex{0});
  if (scalar_) {
    y = context.get_numeric_parameter_scalar(k_) * u;
  } else {
    y.noalias() = context.get_numeric_parameter_matrix(k_) * u;
  }
}

}  // namespace handsim
