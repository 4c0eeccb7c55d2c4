// A scalar source y = f(t) for tests: an input with a known waveform, without the block under
// test depending on another block of the library.
#pragma once

#include <functional>

#include "framework/leaf_system.h"

namespace handsim::testing {

class TimeSignal final : public LeafSystem {
 public:
  explicit TimeSignal(std::function<double(double)> f) : f_(std::move(f)) {
    DeclareVectorOutputPort("y", 1, &TimeSignal::CalcOutput, DependsOn::NoInputs());
  }

 private:
  void CalcOutput(const Context& context, VectorView y) const { y[0] = f_(context.get_time()); }
  std::function<double(double)> f_;
};

}  // namespace handsim::testing
