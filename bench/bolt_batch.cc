// bench/bolt_batch: the cost of paper 000's Monte Carlo of bolt_insertion through the batch
// library, as `handsim batch` runs it: 500 hole positions uniform over the disc of radius
// e_max = 25 mm (hole.area_fraction and hole.bearing drawn uniformly, as in
// examples/batch/bolt_insertion_emax_25mm.yaml), each simulated until the strategy is done or
// has failed (the diagram's stop condition; at most 40 s), on 2 worker threads, into a
// fresh temporary out directory (nothing resumed). It measures the wall time of RunBatch -- the
// diagram's preparation, every run, the metrics and the summary -- and prints the batch's
// results, read back from its summary.csv: the success rate (final step 4: required depth
// reached) and the mean time to insertion over the successful runs, then as its last line
// runs_per_second=<runs / wall time>. An optional argument replaces the 500 runs (for a quick
// look; the figure to report is the full batch's).
#include <stdlib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/batch.h"
#include "framework/csv.h"

namespace {

namespace fs = std::filesystem;

constexpr int kRuns = 500;
constexpr int kThreads = 2;
constexpr double kEMax = 0.025;     // [m]
constexpr double kDuration = 40.0;  // [s] simulated per run (the strategy times out at 38 s)

std::string SpecText(int samples) {
  std::ostringstream s;
  s << "diagram: bolt_insertion\n"
    << "duration: " << kDuration << "\n"
    << "seed: 2026\n"
    << "grid:\n"
    << "  hole.disc_radius: [" << kEMax << "]\n"
    << "  strategy.e_max: [" << kEMax << "]\n"
    << "monte_carlo:\n"
    << "  samples: " << samples << "\n"
    << "  parameters:\n"
    << "    hole.area_fraction: {distribution: uniform, min: 0, max: 1}\n"
    << "    hole.bearing: {distribution: uniform, min: 0, max: 6.283185307}\n"
    << "metrics:\n"
    << "  - {name: final_step, signal: step, kind: final}\n"
    << "  - {name: time_to_insertion, signal: step, kind: first-crossing, threshold: 3.5}\n";
  return s.str();
}

int Column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : kRuns;
  if (runs < 1) {
    std::fprintf(stderr, "usage: bolt_batch [runs >= 1] (default %d)\n", kRuns);
    return 2;
  }
  char pattern[] = "/tmp/handsim_bolt_batch_XXXXXX";
  if (!::mkdtemp(pattern)) {
    std::perror("mkdtemp");
    return 1;
  }
  const fs::path dir = pattern;
  const fs::path spec = dir / "bolt.yaml";
  std::ofstream(spec) << SpecText(runs);

  const auto start = std::chrono::steady_clock::now();
  const int code = handsim::batch::RunBatch(
      handsim::batch::BatchOptions{spec.string(), (dir / "out").string(), kThreads, false});
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;

  int rows = 0, ok = 0, inserted = 0;
  double time_sum = 0;
  std::ifstream summary(dir / "out" / "summary.csv");
  std::string line;
  std::getline(summary, line);
  const std::vector<std::string> header = handsim::SplitCsvLine(line);
  const int step_col = Column(header, "final_step"), time_col = Column(header, "time_to_insertion"),
            status_col = Column(header, "status");
  while (std::getline(summary, line)) {
    if (line.empty() || step_col < 0 || time_col < 0 || status_col < 0) continue;
    const std::vector<std::string> f = handsim::SplitCsvLine(line);
    if (static_cast<int>(f.size()) <= status_col) continue;
    ++rows;
    if (f[status_col] != "ok") continue;
    ++ok;
    if (!f[step_col].empty() && std::stod(f[step_col]) == 4 && !f[time_col].empty()) {
      ++inserted;
      time_sum += std::stod(f[time_col]);
    }
  }
  std::error_code ignored;
  fs::remove_all(dir, ignored);

  std::printf("bolt_insertion Monte Carlo: %d runs, e_max %g m, %g s simulated, %d threads\n", runs,
              kEMax, kDuration, kThreads);
  std::printf("batch exit code %d; %d summary rows, %d ran without error\n", code, rows, ok);
  std::printf("success rate: %.3f (%d of %d inserted)\n",
              rows > 0 ? static_cast<double>(inserted) / rows : 0.0, inserted, rows);
  std::printf("mean time to insertion (successful runs): %.3f s\n",
              inserted > 0 ? time_sum / inserted : -1.0);
  std::printf("wall time: %.2f s\n", took.count());
  std::printf("runs_per_second=%.3f\n", runs / took.count());
  return code == 0 && rows == runs ? 0 : 1;
}
