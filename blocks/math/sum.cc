#include "blocks/math/sum.h"

#include <string>

namespace handsim {
namespace {

std::vector<int> ParseSigns(std::string_view signs) {
  std::vector<int> parsed;
  for (const char c : signs) {
    if (c != '+' && c != '-')
      throw DiagramError("Sum: signs \"" + std::string(signs) + "\" may contain only '+' and '-'");
    parsed.push_back(c == '+' ? 1 : -1);
  }
  return parsed;
}

}  // namespace

Sum::Sum(std::string_view signs, int size) : Sum(ParseSigns(signs), size) {}

Sum::Sum(const std::vector<int>& signs, int size) {
  if (signs.empty()) throw DiagramError("Sum: needs at least one sign (one input)");
  if (size < 1) throw DiagramError("Sum: size must be >= 1, not " + std::to_string(size));
  for (std::size_t i = 0; i < signs.size(); ++i) {
    if (signs[i] != 1 && signs[i] != -1)
      throw DiagramError("Sum: sign " + std::to_string(i) + " must be +1 or -1, not " +
                         std::to_string(signs[i]));
    signs_.push_back(signs[i]);
    DeclareVectorInputPort("u" + std::to_string(i), size);
  }
  DeclareVectorOutputPort("y", size, &Sum::CalcOutput, DependsOn::AllInputs().Sampled());
}

void Sum::CalcOutput(const Context& context, VectorView y) const {
  y = signs_[0] * EvalVectorInput(context, InputPortIndex{0});
  for (int i = 1; i < static_cast<int>(signs_.size()); ++i)
    y += signs_[i] * EvalVectorInput(context, InputPortIndex(i));
}

}  // namespace handsim
