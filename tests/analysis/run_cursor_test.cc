// The run cursor gives exactly the ids a per-run list of the old kind would hold: this rank's
// share (rank, rank + size, ...) minus the runs done before, in id order, each once, also when
// several threads take ids at once.
#include "analysis/run_cursor.h"

#include <catch2/catch.hpp>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

namespace handsim::batch {
namespace {

TEST_CASE("RunCursor gives this rank's ids not done before, in order", "[batch]") {
  std::mt19937_64 random(42);
  for (int trial = 0; trial < 200; ++trial) {
    const long long runs = std::uniform_int_distribution<long long>(0, 80)(random);
    const long long size = std::uniform_int_distribution<long long>(1, 4)(random);
    const long long rank = std::uniform_int_distribution<long long>(0, size - 1)(random);
    // Done runs in stretches, as resumed batches leave them, or scattered.
    const double p = std::uniform_real_distribution<double>(0, 1)(random);
    RunIdSet done;
    std::vector<bool> bits(static_cast<std::size_t>(runs), false);
    for (long long id = 0; id < runs; ++id) {
      const bool keep = id > 0 && bits[id - 1] ? random() % 8 != 0 : random() % 100 < p * 100;
      bits[id] = keep;
      if (keep) done.Insert(id);
    }
    std::vector<long long> expected;
    for (long long id = rank; id < runs; id += size)
      if (!bits[id]) expected.push_back(id);
    INFO("runs " << runs << ", rank " << rank << " of " << size);
    RunCursor cursor(done, runs, rank, size);
    REQUIRE(cursor.remaining() == static_cast<long long>(expected.size()));
    std::vector<long long> got;
    for (long long id = cursor.Next(); id >= 0; id = cursor.Next()) {
      got.push_back(id);
      REQUIRE(cursor.remaining() == static_cast<long long>(expected.size() - got.size()));
    }
    REQUIRE(got == expected);
    CHECK(cursor.Next() == -1);
  }
}

TEST_CASE("RunCursor gives each id once to concurrent workers", "[batch]") {
  RunIdSet done;
  done.Insert(100, 5000);
  done.Insert(7000);
  const long long runs = 20000;
  RunCursor cursor(done, runs);
  std::mutex mutex;
  std::vector<int> seen(runs, 0);
  std::vector<std::thread> workers;
  for (int t = 0; t < 4; ++t)
    workers.emplace_back([&] {
      for (long long id = cursor.Next(); id >= 0; id = cursor.Next()) {
        std::lock_guard<std::mutex> lock(mutex);
        ++seen[id];
      }
    });
  for (std::thread& w : workers) w.join();
  for (long long id = 0; id < runs; ++id) REQUIRE(seen[id] == (done.Contains(id) ? 0 : 1));
}

TEST_CASE("RunCursor refuses a step below 1", "[batch]") {
  CHECK_THROWS_WITH(RunCursor(RunIdSet(), 10, 0, 0), Catch::Contains("step must be >= 1"));
}

}  // namespace
}  // namespace handsim::batch
