#include "blocks/math/demux.h"

#include <string>

namespace handsim {

Demux::Demux(const std::vector<int>& output_sizes) {
  if (output_sizes.empty()) throw DiagramError("Demux: needs at least one output size");
  int total = 0;
  for (std::size_t i = 0; i < output_sizes.size(); ++i) {
    if (output_sizes[i] < 1)
      throw DiagramError("Demux: output size " + std::to_string(i) + " must be >= 1, not " +
                         std::to_string(output_sizes[i]));
    total += output_sizes[i];
  }
  DeclareVectorInputPort("u", total);
  int start = 0;
  for (std::size_t i = 0; i < output_sizes.size(); ++i) {
    const int size = output_sizes[i];
    DeclareVectorOutputPort(
        "y" + std::to_string(i), size,
        [this, start, size](const Context& context, VectorView y) {
          y = EvalVectorInput(context, InputPortIndex{0}).segment(start, size);
        },
        DependsOn::AllInputs().Sampled());
    start += size;
  }
}

}  // namespace handsim
