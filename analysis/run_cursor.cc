#include "analysis/run_cursor.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace handsim::batch {

namespace {

// How many of first, first + step, ... are below `x`.
long long SharesBelow(long long x, long long first, long long step) {
  return x > first ? (x - first + step - 1) / step : 0;
}

}  // namespace

RunCursor::RunCursor(RunIdSet skip, long long runs, long long first, long long step)
    : skip_(std::move(skip)), runs_(runs), first_(first), step_(step) {
  if (step < 1 || first < 0)
    throw std::invalid_argument("RunCursor: step must be >= 1 and first >= 0 (got first " +
                                std::to_string(first) + ", step " + std::to_string(step) + ")");
  next_ = Find(first_);
}

long long RunCursor::Find(long long from) const {
  long long id = first_ + SharesBelow(from, first_, step_) * step_;
  // Each pass either returns or jumps past one done interval, so a long stretch of done runs
  // costs one look-up, not one per run.
  while (id < runs_) {
    if (!skip_.Contains(id)) return id;
    id = first_ + SharesBelow(skip_.NextAbsent(id), first_, step_) * step_;
  }
  return -1;
}

long long RunCursor::Next() {
  std::lock_guard<std::mutex> lock(mutex_);
  const long long id = next_;
  if (id >= 0) next_ = Find(id + 1);
  return id;
}

long long RunCursor::remaining() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (next_ < 0) return 0;
  long long n = SharesBelow(runs_, first_, step_) - SharesBelow(next_, first_, step_);
  for (const auto& [begin, end] : skip_.Intervals()) {
    const long long b = std::max(begin, next_), e = std::min(end, runs_);
    if (b < e) n -= SharesBelow(e, first_, step_) - SharesBelow(b, first_, step_);
  }
  return n;
}

}  // namespace handsim::batch
