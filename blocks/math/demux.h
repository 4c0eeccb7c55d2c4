// Demux: splits one input vector into consecutive pieces of the sizes given (for example, a
// state vector back into the joints of each finger).
#pragma once

#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

class Demux final : public LeafSystem {
 public:
  /// Input "u" of the total of `output_sizes` (each >= 1); outputs "y0", "y1", ... of those sizes,
  /// y0 taking the first elements of u.
  explicit Demux(const std::vector<int>& output_sizes);
};

}  // namespace handsim
