// Benchmark: paper 003's berul_grasp diagram (three BERUL fingers, each with an ISMC task
// controller, posture controller, pressure sensor and G_f tuner at 1 kHz, on the hard rubber
// ball) simulated for 60 s with its registered integrator. Compares simulated time with wall
// time: the last line is realtime_factor=<simulated s / wall s> (issue target >= 500, goal >=
// 2000). Run on an idle machine; one run (0.3 s at ~200x). Wall times vary on a shared machine:
// callgrind instruction counts (README, Benchmarks) are the steadier measure.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "diagrams/registry.h"
#include "diagrams/run.h"

int main() {
  using namespace handsim;
  const PreparedDiagram prepared(BuiltinDiagrams().Find("berul_grasp"));
  RunRequest request = prepared.DefaultRequest();
  request.t_final = 60.0;
  std::vector<double> factors;
  for (int i = 0; i < 1; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const RunResult result = prepared.Run(request);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!result.ok) {
      std::fprintf(stderr, "ismc_grasp: the run failed: %s\n", result.error.c_str());
      return 1;
    }
    std::printf(
        "run %d: %.1f s simulated in %.3f s wall, %ld steps, %ld RHS evaluations, %ld "
        "discrete updates\n",
        i + 1, result.t_reached, wall, result.statistics.steps, result.statistics.rhs_evaluations,
        result.statistics.discrete_updates);
    factors.push_back(result.t_reached / wall);
  }
  std::printf("realtime_factor=%.2f\n", factors[0]);
  return 0;
}
