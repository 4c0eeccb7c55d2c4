// Every registered diagram keeps the sampled-output promise: run for a short time with the
// sampled-output check on, each recomputes its kept sampled outputs at every derivative
// evaluation and finds them unchanged (tests/framework/sampled_check_test.cc shows the check
// catching a broken one).
#include <catch2/catch.hpp>

#include "diagrams/run.h"

using namespace handsim;

TEST_CASE("every registered diagram passes the sampled-output check") {
  // Long enough for many 1 kHz samples and the first slower events of each diagram; the check
  // runs at every derivative evaluation, so a broken promise shows within the first interval
  // between two updates of the block that breaks it.
  constexpr double kCheckedDuration = 2.0;  // [s]
  const DiagramRegistry& registry = BuiltinDiagrams();
  REQUIRE(registry.entries().size() >= 10);
  for (const DiagramEntry& entry : registry.entries()) {
    INFO(entry.name);
    const PreparedDiagram prepared(entry);
    RunRequest request = prepared.DefaultRequest();
    request.t_final = std::min(entry.duration, kCheckedDuration);
    request.simulator.check_sampled_outputs = true;
    const RunResult result = prepared.Run(request);
    CHECK(result.error == "");
    CHECK(result.ok);
  }
}
