#include "analysis/run_id_set.h"

#include <algorithm>
#include <iterator>

namespace handsim::batch {

void RunIdSet::Insert(long long begin, long long end) {
  if (end <= begin) return;
  auto it = intervals_.upper_bound(begin);
  // The interval before may overlap or touch [begin, end): it then merges too.
  if (it != intervals_.begin() && std::prev(it)->second >= begin) --it;
  while (it != intervals_.end() && it->first <= end) {
    begin = std::min(begin, it->first);
    end = std::max(end, it->second);
    count_ -= it->second - it->first;
    it = intervals_.erase(it);
  }
  intervals_.emplace_hint(it, begin, end);
  count_ += end - begin;
}

void RunIdSet::Erase(long long begin, long long end) {
  if (end <= begin) return;
  auto it = intervals_.upper_bound(begin);
  if (it != intervals_.begin() && std::prev(it)->second > begin) --it;
  while (it != intervals_.end() && it->first < end) {
    const long long b = it->first, e = it->second;
    count_ -= e - b;
    it = intervals_.erase(it);
    // What sticks out on either side stays.
    if (b < begin) {
      intervals_.emplace_hint(it, b, begin);
      count_ += begin - b;
    }
    if (e > end) {
      intervals_.emplace_hint(it, end, e);
      count_ += e - end;
      break;
    }
  }
}

bool RunIdSet::Contains(long long id) const {
  auto it = intervals_.upper_bound(id);
  return it != intervals_.begin() && std::prev(it)->second > id;
}

long long RunIdSet::CountIn(long long begin, long long end) const {
  if (end <= begin) return 0;
  auto it = intervals_.upper_bound(begin);
  if (it != intervals_.begin() && std::prev(it)->second > begin) --it;
  long long n = 0;
  for (; it != intervals_.end() && it->first < end; ++it)
    n += std::min(end, it->second) - std::max(begin, it->first);
  return n;
}

long long RunIdSet::NextAbsent(long long from) const {
  auto it = intervals_.upper_bound(from);
  if (it == intervals_.begin()) return from;
  --it;
  // Intervals are never adjacent, so the end of the one holding `from` is absent.
  return it->second > from ? it->second : from;
}

long long RunIdSet::NextPresent(long long from) const {
  auto it = intervals_.upper_bound(from);
  if (it != intervals_.begin() && std::prev(it)->second > from) return from;
  return it == intervals_.end() ? -1 : it->first;
}

std::vector<std::pair<long long, long long>> RunIdSet::Intervals() const {
  return {intervals_.begin(), intervals_.end()};
}

void RunIdSet::Clear() {
  intervals_.clear();
  count_ = 0;
}

}  // namespace handsim::batch
