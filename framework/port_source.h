// Engine-internal: where a port's value lives in a Context's flat storage.
#pragma once

#include <cstdint>

namespace handsim {

struct Range {
  int offset = 0;
  int size = 0;
};

/// Where a port's value is stored in the Context.
struct PortSource {
  enum Kind : std::uint8_t { kOutput, kFixed };
  Kind kind = kOutput;
  bool vector = true;
  int offset = 0;       ///< vector: first double in the outputs (or fixed-inputs) buffer
  int size = 0;         ///< vector: number of doubles
  int abstract = -1;    ///< abstract: index into the abstract outputs (or fixed abstract inputs)
  int fixed_slot = -1;  ///< kFixed: which root input this is
  int node = -1;        ///< kOutput: the output's index in Plan::eval_order's graph
};

}  // namespace handsim
