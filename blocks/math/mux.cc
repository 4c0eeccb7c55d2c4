#include "blocks/math/mux.h"

#include <string>

namespace handsim {

Mux::Mux(const std::vector<int>& input_sizes) {
  if (input_sizes.empty()) throw DiagramError("Mux: needs at least one input size");
  int total = 0;
  for (std::size_t i = 0; i < input_sizes.size(); ++i) {
    if (input_sizes[i] < 1)
      throw DiagramError("Mux: input size " + std::to_string(i) + " must be >= 1, not " +
                         std::to_string(input_sizes[i]));
    DeclareVectorInputPort("u" + std::to_string(i), input_sizes[i]);
    total += input_sizes[i];
  }
  DeclareVectorOutputPort("y", total, &Mux::CalcOutput, DependsOn::AllInputs().Sampled());
}

void Mux::CalcOutput(const Context& context, VectorView y) const {
  Eigen::Index start = 0;
  for (int i = 0; i < num_input_ports(); ++i) {
    const ConstVectorView u = EvalVectorInput(context, InputPortIndex(i));
    y.segment(start, u.size()) = u;
    start += u.size();
  }
}

}  // namespace handsim
