// bench/batch_scaling: how well `handsim batch` uses a second core, and whether its memory stays
// flat as a batch grows. Scaling: the same 200-run Monte Carlo batch of mass_spring_pid_discrete
// (2 s simulated, 1 kHz discrete PID, ~10 ms a run) is run with 1 and with 2 worker threads (best
// of 3 wall times each, each into a fresh out directory so nothing is resumed); the two
// summary.csv files must be byte-identical, since the draws depend only on (seed, run id). The
// figure is the parallel efficiency t1 / (2 t2), target >= 0.85 (on a 2-core machine that others
// share, expect less when it is busy). Memory: a 100-run and a 10,000-run batch of a short run
// (0.01 s) each run in a forked child, whose peak resident set comes from wait4; a batch that
// kept per-run data in memory would show it in their ratio, target <= 2. The children are forked
// before anything else runs, so that they inherit a small parent. Also printed: the cores each
// timed batch actually got, which on a loaded machine explains a low efficiency.
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "analysis/batch.h"

namespace {

namespace fs = std::filesystem;
using handsim::batch::BatchOptions;
using handsim::batch::RunBatch;

constexpr int kScalingRuns = 200;
constexpr double kScalingDuration = 2.0;  // [s] simulated per run
constexpr int kRepeats = 3;
constexpr int kSmallBatch = 100;
constexpr int kLargeBatch = 10000;
constexpr double kShortDuration = 0.01;  // [s] simulated per run

// A Monte Carlo batch of `samples` draws of the discrete mass-spring PID.
std::string SpecText(int samples, double duration) {
  std::ostringstream s;
  s << "diagram: mass_spring_pid_discrete\n"
    << "duration: " << duration << "\n"
    << "seed: 7\n"
    << "monte_carlo:\n"
    << "  samples: " << samples << "\n"
    << "  parameters:\n"
    << "    plant.damping: {distribution: uniform, min: 1, max: 5}\n"
    << "    plant.mass: {distribution: uniform, min: 0.5, max: 2}\n"
    << "    controller.Ki: {distribution: log-uniform, min: 1000, max: 10000}\n"
    << "metrics:\n"
    << "  - {name: final_position, signal: position, kind: final}\n"
    << "  - {name: peak_force, signal: force, kind: abs-max}\n"
    << "  - {name: rms_velocity, signal: velocity, kind: rms}\n";
  return s.str();
}

std::string WriteSpec(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One batch in a forked child; returns the child's peak resident set [KiB], or -1 on failure.
long PeakRssKiB(const std::string& spec, const fs::path& out) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int code = RunBatch(BatchOptions{spec, out.string(), 1, false});
    std::fflush(nullptr);
    ::_exit(code);
  }
  int status = 0;
  struct rusage usage = {};
  if (::wait4(pid, &status, 0, &usage) != pid) return -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return usage.ru_maxrss;  // Linux: KiB
}

double CpuSeconds(const struct rusage& u) {
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec +
         1e-6 * u.ru_stime.tv_usec;
}

struct Timing {
  double seconds = 1e300;  ///< best wall time of kRepeats batches
  double cores = 0;        ///< CPU time / wall time of that batch: the cores it actually got
  long preempted = 0;      ///< its involuntary context switches: time lost to other processes
};

// Times kRepeats batches; `summary` receives the last one's summary.csv. The CPU figures tell a
// batch that waits on itself (few cores busy, voluntary switches) from one that the machine's
// other work starves (few cores busy, many involuntary switches).
Timing Time(const std::string& spec, const fs::path& dir, int threads, std::string* summary,
            bool* ok) {
  Timing best;
  for (int rep = 0; rep < kRepeats; ++rep) {
    const fs::path out = dir / ("t" + std::to_string(threads) + "_" + std::to_string(rep));
    struct rusage before = {}, after = {};
    ::getrusage(RUSAGE_SELF, &before);
    const auto start = std::chrono::steady_clock::now();
    const int code = RunBatch(BatchOptions{spec, out.string(), threads, false});
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
    ::getrusage(RUSAGE_SELF, &after);
    if (code != 0) *ok = false;
    if (took.count() < best.seconds) {
      best.seconds = took.count();
      best.cores = (CpuSeconds(after) - CpuSeconds(before)) / took.count();
      best.preempted = after.ru_nivcsw - before.ru_nivcsw;
    }
    *summary = ReadFile(out / "summary.csv");
  }
  return best;
}

double LoadAverage() {
  double one = -1;
  std::ifstream("/proc/loadavg") >> one;
  return one;
}

}  // namespace

int main() {
  char pattern[] = "/tmp/handsim_batch_scaling_XXXXXX";
  if (!::mkdtemp(pattern)) {
    std::perror("mkdtemp");
    return 1;
  }
  const fs::path dir = pattern;

  // Memory first, while the parent is still small.
  const std::string small_spec =
      WriteSpec(dir, "small.yaml", SpecText(kSmallBatch, kShortDuration));
  const std::string large_spec =
      WriteSpec(dir, "large.yaml", SpecText(kLargeBatch, kShortDuration));
  const auto mem_start = std::chrono::steady_clock::now();
  const long rss_small = PeakRssKiB(small_spec, dir / "mem_small");
  const long rss_large = PeakRssKiB(large_spec, dir / "mem_large");
  const std::chrono::duration<double> mem_took = std::chrono::steady_clock::now() - mem_start;

  const std::string spec = WriteSpec(dir, "scaling.yaml", SpecText(kScalingRuns, kScalingDuration));
  bool ok = rss_small > 0 && rss_large > 0;
  std::string summary1, summary2;
  const Timing one = Time(spec, dir, 1, &summary1, &ok);
  const Timing two = Time(spec, dir, 2, &summary2, &ok);
  const double t1 = one.seconds, t2 = two.seconds;
  const bool identical = !summary1.empty() && summary1 == summary2;
  const double efficiency = t1 / (2 * t2);

  std::error_code ignored;
  fs::remove_all(dir, ignored);

  std::printf("memory: batches of %g s runs, 1 thread, each in its own child (%.1f s in all)\n",
              kShortDuration, mem_took.count());
  std::printf("peak RSS, %5d runs: %ld KiB\n", kSmallBatch, rss_small);
  std::printf("peak RSS, %5d runs: %ld KiB\n", kLargeBatch, rss_large);
  std::printf("peak RSS ratio %d / %d runs: %.3f (target <= 2)\n", kLargeBatch, kSmallBatch,
              rss_small > 0 ? static_cast<double>(rss_large) / rss_small : -1.0);
  std::printf("scaling: %d runs of mass_spring_pid_discrete, %g s simulated, best of %d\n",
              kScalingRuns, kScalingDuration, kRepeats);
  std::printf("t1 = %.3f s (%.1f runs/s; %.2f cores busy, %ld involuntary context switches)\n", t1,
              kScalingRuns / t1, one.cores, one.preempted);
  std::printf("t2 = %.3f s (%.1f runs/s; %.2f cores busy, %ld involuntary context switches)\n", t2,
              kScalingRuns / t2, two.cores, two.preempted);
  std::printf("summaries with 1 and 2 threads byte-identical: %s (%zu bytes)\n",
              identical ? "yes" : "NO", summary1.size());
  std::printf("load average (1 min) at the end: %.2f\n", LoadAverage());
  std::printf("efficiency=%.3f\n", efficiency);
  return ok && identical ? 0 : 1;
}
