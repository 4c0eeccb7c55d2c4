// The interval set of run ids against a brute-force std::vector<bool> under seeded random
// inserts and erases (single ids and ranges, re-inserting ids already there), with its intervals
// always the maximal ones: adjacent intervals merge, so runs done in order make one interval.
#include "analysis/run_id_set.h"

#include <catch2/catch.hpp>
#include <random>
#include <utility>
#include <vector>

namespace handsim::batch {
namespace {

using Intervals = std::vector<std::pair<long long, long long>>;

// The maximal intervals of the ids set in `bits`.
Intervals IntervalsOf(const std::vector<bool>& bits) {
  Intervals out;
  for (long long id = 0; id < static_cast<long long>(bits.size()); ++id) {
    if (!bits[id]) continue;
    if (!out.empty() && out.back().second == id)
      out.back().second = id + 1;
    else
      out.push_back({id, id + 1});
  }
  return out;
}

void CheckAgainst(const RunIdSet& set, const std::vector<bool>& bits, std::mt19937_64& random) {
  const long long n = static_cast<long long>(bits.size());
  long long count = 0;
  for (long long id = 0; id < n; ++id) {
    REQUIRE(set.Contains(id) == bits[id]);
    count += bits[id];
  }
  REQUIRE(set.count() == count);
  REQUIRE(set.empty() == (count == 0));
  REQUIRE(set.Intervals() == IntervalsOf(bits));
  REQUIRE(set.interval_count() == IntervalsOf(bits).size());
  CHECK_FALSE(set.Contains(-1));
  CHECK_FALSE(set.Contains(n));
  std::uniform_int_distribution<long long> any(0, n);
  for (int k = 0; k < 20; ++k) {
    const long long from = any(random), to = any(random);
    long long absent = from, present = -1, in = 0;
    while (absent < n && bits[absent]) ++absent;
    for (long long id = from; id < n; ++id)
      if (bits[id]) {
        present = id;
        break;
      }
    for (long long id = from; id < to; ++id) in += bits[id];
    REQUIRE(set.NextAbsent(from) == absent);
    REQUIRE(set.NextPresent(from) == present);
    REQUIRE(set.CountIn(from, to) == in);
  }
}

TEST_CASE("RunIdSet matches a vector<bool> under random inserts and erases", "[batch]") {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    INFO("seed " << seed);
    std::mt19937_64 random(seed);
    const long long n = 120;
    std::vector<bool> bits(n, false);
    RunIdSet set;
    std::uniform_int_distribution<long long> id_of(0, n - 1), length_of(0, 6);
    std::uniform_int_distribution<int> op_of(0, 9);
    for (int step = 0; step < 2000; ++step) {
      const int op = op_of(random);
      const long long id = id_of(random);
      const long long end = std::min(n, id + length_of(random));
      if (op < 5) {  // mostly single inserts, often of ids already there
        set.Insert(id);
        bits[id] = true;
      } else if (op < 7) {
        set.Insert(id, end);
        for (long long i = id; i < end; ++i) bits[i] = true;
      } else if (op < 9) {
        set.Erase(id);
        bits[id] = false;
      } else {
        set.Erase(id, end);
        for (long long i = id; i < end; ++i) bits[i] = false;
      }
      CheckAgainst(set, bits, random);
    }
    set.Clear();
    CheckAgainst(set, std::vector<bool>(n, false), random);
  }
}

TEST_CASE("RunIdSet merges adjacent intervals and keeps re-inserted ids once", "[batch]") {
  RunIdSet set;
  set.Insert(5);
  set.Insert(7);
  CHECK(set.Intervals() == Intervals{{5, 6}, {7, 8}});
  set.Insert(6);  // bridges the two
  CHECK(set.Intervals() == Intervals{{5, 8}});
  set.Insert(4);  // touches from below
  set.Insert(8);  // and from above
  CHECK(set.Intervals() == Intervals{{4, 9}});
  set.Insert(6);  // already there
  set.Insert(4, 9);
  CHECK(set.count() == 5);
  set.Insert(20, 30);
  set.Insert(9, 20);  // fills the gap exactly
  CHECK(set.Intervals() == Intervals{{4, 30}});
  CHECK(set.count() == 26);
  set.Erase(10);
  CHECK(set.Intervals() == Intervals{{4, 10}, {11, 30}});
  set.Erase(3);
  set.Erase(30);
  CHECK(set.count() == 25);
  set.Erase(0, 12);
  CHECK(set.Intervals() == Intervals{{12, 30}});
  set.Insert(3, 3);  // empty ranges change nothing
  set.Erase(20, 20);
  CHECK(set.count() == 18);
  // Runs recorded in order, however many, are one interval.
  RunIdSet in_order;
  for (long long id = 0; id < 100000; ++id) in_order.Insert(id);
  CHECK(in_order.interval_count() == 1);
  CHECK(in_order.count() == 100000);
}

}  // namespace
}  // namespace handsim::batch
