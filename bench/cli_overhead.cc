// bench/cli_overhead: what a user waits for when typing `handsim run` on a trivial model -- the
// whole command end to end: process start, dynamic loading, diagram registry, option parsing,
// a 0.1 s simulation of mass_spring_pid, CSV and run.json written, exit. The real executable
// (its path is compiled in as HANDSIM_EXE) is spawned 20 times with posix_spawn, output to
// /dev/null, each timed from spawn to waitpid; min, median and max are printed. `handsim list`
// (start-up and registry alone) is timed the same way for comparison. The figure is the median
// of `handsim run`, target < 50 ms.
#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

extern char** environ;

namespace {

constexpr int kRepeats = 20;

// Spawns `args` (args[0] is the executable) with stdout and stderr to /dev/null and waits.
// Returns the wall time [ms], or -1 if it could not start or did not exit with 0.
double TimeCommand(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  int status = 0;
  const bool waited = spawned == 0 && waitpid(pid, &status, 0) == pid;
  const std::chrono::duration<double, std::milli> took = std::chrono::steady_clock::now() - start;
  posix_spawn_file_actions_destroy(&actions);
  if (!waited || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return took.count();
}

struct Timings {
  double min = 0, median = 0, max = 0;
  bool ok = true;
};

Timings Measure(const std::vector<std::string>& args) {
  std::vector<double> ms;
  Timings t;
  for (int i = 0; i < kRepeats; ++i) {
    const double one = TimeCommand(args);
    if (one < 0) t.ok = false;
    ms.push_back(one);
  }
  std::sort(ms.begin(), ms.end());
  t.min = ms.front();
  t.max = ms.back();
  t.median = kRepeats % 2 ? ms[kRepeats / 2] : 0.5 * (ms[kRepeats / 2 - 1] + ms[kRepeats / 2]);
  return t;
}

void Print(const char* what, const Timings& t) {
  std::printf("%-58s min %6.1f  median %6.1f  max %6.1f ms%s\n", what, t.min, t.median, t.max,
              t.ok ? "" : "  (A RUN FAILED)");
}

}  // namespace

int main() {
  char pattern[] = "/tmp/handsim_cli_overhead_XXXXXX";
  if (!::mkdtemp(pattern)) {
    std::perror("mkdtemp");
    return 1;
  }
  const std::string exe = HANDSIM_EXE;
  const std::string out = std::string(pattern) + "/out";
  // One untimed run of each, so that the first timed one does not pay for a cold page cache.
  TimeCommand({exe, "list"});
  TimeCommand({exe, "run", "mass_spring_pid", "--t-final", "0.1", "--no-plots", "--out", out});

  const Timings list = Measure({exe, "list"});
  const Timings run =
      Measure({exe, "run", "mass_spring_pid", "--t-final", "0.1", "--no-plots", "--out", out});
  const bool wrote = std::filesystem::exists(out) && !std::filesystem::is_empty(out);
  std::error_code ignored;
  std::filesystem::remove_all(pattern, ignored);

  double load = -1;
  std::ifstream("/proc/loadavg") >> load;
  std::printf("%s, %d spawns each (posix_spawn to waitpid)\n", exe.c_str(), kRepeats);
  Print("handsim list", list);
  Print("handsim run mass_spring_pid --t-final 0.1 --no-plots", run);
  std::printf("run wrote its output folder: %s\n", wrote ? "yes" : "NO");
  std::printf("load average (1 min) at the end: %.2f\n", load);
  std::printf("run_ms=%.1f\n", run.median);
  return list.ok && run.ok && wrote ? 0 : 1;
}
