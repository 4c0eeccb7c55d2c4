#include "blocks/math/product.h"

#include <string>

namespace handsim {

Product::Product(std::string_view ops, int size) {
  if (ops.empty()) throw DiagramError("Product: needs at least one operator (one input)");
  if (size < 1) throw DiagramError("Product: size must be >= 1, not " + std::to_string(size));
  for (std::size_t i = 0; i < ops.size(); ++i) {
    if (ops[i] != '*' && ops[i] != '/')
      throw DiagramError("Product: operators \"" + std::string(ops) +
                         "\" may contain only '*' and '/'");
    divides_.push_back(ops[i] == '/' ? 1 : 0);
    DeclareVectorInputPort("u" + std::to_string(i), size);
  }
  DeclareVectorOutputPort("y", size, &Product::CalcOutput, DependsOn::AllInputs().Sampled());
}

Product::Product(int num_inputs, int size)
    : Product(std::string(num_inputs > 0 ? num_inputs : 0, '*'), size) {}

void Product::CalcOutput(const Context& context, VectorView y) const {
  y.setOnes();
  for (int i = 0; i < static_cast<int>(divides_.size()); ++i) {
    if (divides_[i]) {
      y.array() /= EvalVectorInput(context, InputPortIndex(i)).array();
    } else {
      y.array() *= EvalVectorInput(context, InputPortIndex(i)).array();
    }
  }
}

}  // namespace handsim
