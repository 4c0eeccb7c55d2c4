// Example: a mass-spring-damper positioned by a PID controller following a 0.5 Hz sine
// set-point, with a continuous controller and with a 1 kHz sampled one. Writes each run's logged
// signals to OUT/<diagram>/signals.csv and prints how well each tracks the set-point.
//
//   mass_spring_pid --out out/mass_spring_pid
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "diagrams/run.h"

namespace {

void Usage(const char* program) {
  std::printf(
      "usage: %s [--out DIR]\n"
      "Simulates the diagrams mass_spring_pid (continuous PID) and mass_spring_pid_discrete\n"
      "(PID sampled at 1 kHz) and writes DIR/<diagram>/signals.csv (default DIR: "
      "out/mass_spring_pid).\n",
      program);
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = "out/mass_spring_pid";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      Usage(argv[0]);
      return 0;
    }
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "%s: unknown argument '%s'\n", argv[0], argv[i]);
      Usage(argv[0]);
      return 2;
    }
  }
  using namespace handsim;
  for (const char* name : {"mass_spring_pid", "mass_spring_pid_discrete"}) {
    const PreparedDiagram prepared(BuiltinDiagrams().Find(name));
    const RunResult result = prepared.Run(prepared.DefaultRequest());
    if (!result.ok) {
      std::fprintf(stderr, "%s failed: %s\n", name, result.error.c_str());
      return 1;
    }
    const std::filesystem::path dir = std::filesystem::path(out) / name;
    std::filesystem::create_directories(dir);
    const std::string csv = (dir / "signals.csv").string();
    result.log.WriteCsv(csv);
    // Tracking over the last second (the set-point is high from 3 s to 4 s).
    const auto setpoint = result.log.Column("setpoint");
    const auto position = result.log.Column("position");
    double worst = 0;
    for (int r = 0; r < result.log.rows(); ++r)
      if (result.log.times[r] >= 3.5) worst = std::max(worst, std::abs(setpoint[r] - position[r]));
    std::printf(
        "%-26s %5d rows -> %s; |error| after 3.5 s <= %.2e m; %ld steps, %ld RHS, "
        "%.1f ms\n",
        name, result.log.rows(), csv.c_str(), worst, result.statistics.steps,
        result.statistics.rhs_evaluations, 1e3 * result.statistics.wall_time);
  }
  return 0;
}
