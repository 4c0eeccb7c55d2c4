// A set of run ids kept as sorted disjoint intervals, so that its memory follows the number of
// runs recorded out of order, not the run count: runs finished in id order make one interval, a
// fresh batch none. The batch journal keeps which runs are done and failed in these.
#pragma once

#include <map>
#include <utility>
#include <vector>

namespace handsim::batch {

class RunIdSet {
 public:
  /// Adds `id`; adding an id already there changes nothing.
  void Insert(long long id) { Insert(id, id + 1); }
  /// Adds every id of [begin, end); nothing when end <= begin.
  void Insert(long long begin, long long end);
  /// Removes `id`; removing an id not there changes nothing.
  void Erase(long long id) { Erase(id, id + 1); }
  /// Removes every id of [begin, end).
  void Erase(long long begin, long long end);
  bool Contains(long long id) const;
  /// How many ids the set holds.
  long long count() const { return count_; }
  bool empty() const { return count_ == 0; }
  /// How many of its ids are in [begin, end).
  long long CountIn(long long begin, long long end) const;
  /// The smallest id >= `from` that the set does not hold (a gap's start, or `from` itself).
  long long NextAbsent(long long from) const;
  /// The smallest id >= `from` that the set holds, or -1 when there is none.
  long long NextPresent(long long from) const;
  /// The maximal intervals [begin, end), in id order (so adjacent ones are merged).
  std::vector<std::pair<long long, long long>> Intervals() const;
  /// How many maximal intervals: what the set's memory grows with.
  std::size_t interval_count() const { return intervals_.size(); }
  void Clear();

 private:
  std::map<long long, long long> intervals_;  ///< begin -> end, disjoint, never adjacent
  long long count_ = 0;
};

}  // namespace handsim::batch
