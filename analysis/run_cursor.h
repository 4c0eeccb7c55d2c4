// Which run a batch's worker does next: the ids of this rank's share (first, first + step, ...,
// below the run count) that were not done before the batch started, handed out one at a time in
// id order. Holds only the done set's intervals, never a list of the runs left.
#pragma once

#include <mutex>

#include "analysis/run_id_set.h"

namespace handsim::batch {

class RunCursor {
 public:
  /// The ids first, first + step, ... below `runs` that `skip` does not hold; step >= 1.
  RunCursor(RunIdSet skip, long long runs, long long first = 0, long long step = 1);
  /// The next id to run, or -1 when none is left. Thread-safe; each id is given once.
  long long Next();
  /// How many ids Next() will still give.
  long long remaining() const;

 private:
  /// The first id of the share >= `from` that `skip_` does not hold, or -1.
  long long Find(long long from) const;

  const RunIdSet skip_;
  const long long runs_, first_, step_;
  mutable std::mutex mutex_;
  long long next_;  ///< what Next() gives next, -1 at the end; under mutex_
};

}  // namespace handsim::batch
