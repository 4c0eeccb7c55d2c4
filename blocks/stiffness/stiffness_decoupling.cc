#include "blocks/stiffness/stiffness_decoupling.h"

namespace handsim {

StiffnessDecoupling::StiffnessDecoupling() {
  DeclareVectorInputPort("u", 36);
  DeclareVectorOutputPort("y", 36, &StiffnessDecoupling::CalcOutput,
                          DependsOn::AllInputs().Sampled());
}

void StiffnessDecoupling::CalcOutput(const Context& context, VectorView y) const {
  const ConstVectorView u = EvalVectorInput(context, InputPortIndex{0});
  for (int row = 0; row < 6; ++row)
    for (int col = 0; col < 6; ++col)
      y[6 * row + col] = (row < 3) == (col < 3) ? u[6 * row + col] : 0.0;
}

}  // namespace handsim
