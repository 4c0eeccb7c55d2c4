// Tests of handsim batch: the spec reader's errors, the run numbering and sampling, the metrics
// against hand-computed values, and whole batches -- determinism over thread counts, isolated
// failures, resume after a kill or an interrupt, refusal of another spec's journal, the
// journal's counts, and a batch of 1e9 runs that starts without memory per run.
#include "analysis/batch.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "analysis/journal.h"
#include "analysis/metrics.h"
#include "analysis/sampling.h"
#include "analysis/spec.h"

namespace handsim::batch {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    char pattern[] = "/tmp/handsim_batch_test_XXXXXX";
    path_ = ::mkdtemp(pattern);
  }
  ~TempDir() { fs::remove_all(path_); }
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

std::string Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted) {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

// Runs `fn` with stderr going to a file; returns what it printed.
std::string CaptureStderr(const std::function<void()>& fn) {
  char name[] = "/tmp/handsim_batch_stderr_XXXXXX";
  const int fd = ::mkstemp(name);
  std::fflush(stderr);
  const int saved = ::dup(2);
  ::dup2(fd, 2);
  fn();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  ::close(fd);
  const std::string text = Read(name);
  std::remove(name);
  return text;
}

int Batch(const std::string& spec, const std::string& out, int threads,
          std::string* err = nullptr) {
  BatchOptions o;
  o.spec_path = spec;
  o.out_dir = out;
  o.threads = threads;
  o.progress = false;
  int code = -1;
  const std::string text = CaptureStderr([&] { code = RunBatch(o); });
  if (err) *err = text;
  return code;
}

std::string SpecErrorOf(const std::string& text) {
  try {
    ParseSpec(text, "spec.yaml");
  } catch (const SpecError& e) {
    return e.what();
  }
  return "(no error)";
}

// A short batch: 2 grid points x 3 samples of the continuous example, 0.2 s each.
const char* kSmallSpec = R"(diagram: mass_spring_pid
duration: 0.2
seed: 7
grid:
  plant.mass: [1.0, 2.0]
monte_carlo:
  samples: 3
  parameters:
    plant.damping: {distribution: uniform, min: 1, max: 5}
    controller.Ki: {distribution: log-uniform, min: 1000, max: 10000}
metrics:
  - {name: final_position, signal: position, kind: final}
  - {name: peak_force, signal: force, kind: abs-max}
  - {name: rise, signal: position, kind: first-crossing, threshold: 0.01}
)";

TEST_CASE("Spec errors name the file and the line of the offending node", "[batch]") {
  CHECK_THAT(SpecErrorOf("diagram: mass_spring_pid\nduration: 1\ncolour: red\n"),
             Catch::Contains("spec.yaml, line 3") && Catch::Contains("unknown key 'colour'"));
  CHECK_THAT(SpecErrorOf("diagram: x\nmetrics:\n  - {name: a, signal: b, kind: final}\n"
                         "  - {name: c, signal: b, kind: final, thresh: 1}\n"),
             Catch::Contains("line 4") && Catch::Contains("thresh"));
  CHECK_THAT(SpecErrorOf("diagram: x\ngrid:\n  a.b: [1, 2\n"),
             Catch::Contains("malformed YAML") && Catch::Contains("line"));
  CHECK_THAT(SpecErrorOf("diagram: x\n\nduration: fast\n"),
             Catch::Contains("line 3") && Catch::Contains("number"));
  CHECK_THAT(SpecErrorOf("diagram: x\nmonte_carlo:\n  samples: 2\n  parameters:\n"
                         "    a.b: {distribution: gaussian, mean: 1, std: 2}\n"),
             Catch::Contains("line 5") && Catch::Contains("unknown distribution 'gaussian'"));
  CHECK_THAT(SpecErrorOf("diagram: x\nmetrics:\n  - {name: a, signal: b, kind: median}\n"),
             Catch::Contains("line 3") && Catch::Contains("unknown metric kind 'median'"));
  CHECK_THAT(SpecErrorOf("diagram: x\nmonte_carlo:\n  samples: -3\n"), Catch::Contains("line 3"));
  CHECK_THAT(SpecErrorOf("diagram: x\ngrid:\n  a.b: 3\n"), Catch::Contains("line 3"));
  CHECK_THAT(SpecErrorOf("diagram: x\nseed: 1\nseed: 2\n"),
             Catch::Contains("line 3") && Catch::Contains("twice"));
  CHECK_THAT(SpecErrorOf("diagram: x\nmetrics:\n  - {name: a, signal: b, kind: first-crossing}\n"),
             Catch::Contains("line 3") && Catch::Contains("threshold"));
}

TEST_CASE("RunBatch refuses specs that do not fit the diagram with exit code 2", "[batch]") {
  TempDir dir;
  std::string err;
  const std::string bad_path = Write(dir / "a.yaml",
                                     "diagram: mass_spring_pid\n"
                                     "grid:\n"
                                     "  plant.mass: [1]\n"
                                     "  plant.masss: [1]\n");
  CHECK(Batch(bad_path, dir / "out", 1, &err) == 2);
  CHECK_THAT(err, Catch::Contains("a.yaml, line 4") && Catch::Contains("plant.mass"));
  const std::string bad_signal = Write(dir / "b.yaml",
                                       "diagram: mass_spring_pid\n"
                                       "metrics:\n"
                                       "  - {name: p, signal: positon, kind: final}\n");
  CHECK(Batch(bad_signal, dir / "out", 1, &err) == 2);
  CHECK_THAT(err, Catch::Contains("line 3") && Catch::Contains("position"));
  const std::string bad_diagram = Write(dir / "c.yaml", "\ndiagram: mass_spring_pdi\n");
  CHECK(Batch(bad_diagram, dir / "out", 1, &err) == 2);
  CHECK_THAT(err, Catch::Contains("line 2") && Catch::Contains("mass_spring_pid"));
  const std::string unknown_key = Write(dir / "d.yaml", "diagram: mass_spring_pid\nthreads: 4\n");
  CHECK(Batch(unknown_key, dir / "out", 1, &err) == 2);
  CHECK_THAT(err, Catch::Contains("d.yaml, line 2"));
  CHECK(Batch(dir / "missing.yaml", dir / "out", 1, &err) == 2);
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("Runs are numbered with grid points outer and samples inner", "[batch]") {
  const BatchSpec spec = ParseSpec(
      "diagram: d\ngrid:\n  a.x: [1, 2, 3]\n  b.y: [10, 20]\n"
      "monte_carlo:\n  samples: 4\n  parameters:\n    c.z: {distribution: uniform, min: 0, max: "
      "1}\n",
      "s.yaml");
  CHECK(spec.grid_points() == 6);
  CHECK(spec.runs() == 24);
  CHECK(spec.parameter_paths() == std::vector<std::string>{"a.x", "b.y", "c.z"});
  // Run 4 * point + sample; the last grid key varies fastest.
  const std::vector<std::pair<double, double>> points = {{1, 10}, {1, 20}, {2, 10},
                                                         {2, 20}, {3, 10}, {3, 20}};
  for (int point = 0; point < 6; ++point) {
    for (int sample = 0; sample < 4; ++sample) {
      const std::vector<double> v = RunValues(spec, 4 * point + sample);
      CHECK(v[0] == points[point].first);
      CHECK(v[1] == points[point].second);
    }
  }
  CHECK(ParseSpec("diagram: d\n", "s.yaml").runs() == 1);
  CHECK(ParseSpec("diagram: d\nmonte_carlo: {samples: 5}\n", "s.yaml").runs() == 5);
}

TEST_CASE("Monte Carlo draws depend only on seed, run and parameter, and respect bounds",
          "[batch]") {
  SampledParameter uniform{"u", Distribution::kUniform, -2, 3, 0};
  SampledParameter log_uniform{"l", Distribution::kLogUniform, 10, 1000, 0};
  SampledParameter normal{"n", Distribution::kNormal, 5, 2, 0};
  const int n = 20000;
  double sum_u = 0, sum_log = 0, sum_n = 0, sum_n2 = 0;
  for (int run = 0; run < n; ++run) {
    const double u = SampleValue(uniform, 42, run, 0);
    const double l = SampleValue(log_uniform, 42, run, 1);
    const double x = SampleValue(normal, 42, run, 2);
    REQUIRE(u >= -2);
    REQUIRE(u <= 3);
    REQUIRE(l >= 10);
    REQUIRE(l <= 1000);
    sum_u += u;
    sum_log += std::log10(l);
    sum_n += x;
    sum_n2 += x * x;
    // Same inputs, same value: no hidden state.
    REQUIRE(SampleValue(uniform, 42, run, 0) == u);
  }
  // Expected means: 0.5 for U(-2, 3), 2 for log10 of LogU(10, 1000), 5 and std 2 for N(5, 2).
  // Tolerances are ~5 standard errors of the mean of 20000 draws.
  CHECK(sum_u / n == Approx(0.5).margin(0.05));
  CHECK(sum_log / n == Approx(2.0).margin(0.02));
  const double mean = sum_n / n;
  CHECK(mean == Approx(5).margin(0.08));
  CHECK(std::sqrt(sum_n2 / n - mean * mean) == Approx(2).margin(0.06));
  // Another seed, run or parameter index gives another value.
  CHECK(SampleValue(uniform, 43, 0, 0) != SampleValue(uniform, 42, 0, 0));
  CHECK(SampleValue(uniform, 42, 1, 0) != SampleValue(uniform, 42, 0, 0));
  CHECK(SampleValue(uniform, 42, 0, 1) != SampleValue(uniform, 42, 0, 0));
}

TEST_CASE("Metrics match values computed by hand on a known log", "[batch]") {
  SignalLog log;
  log.columns = {"a", "b"};
  log.times = {0, 1, 3};
  // Column a: 0, 2, -1. Column b: 2, 0, 2 (starts above the threshold 1).
  log.values = {0, 2, 2, 0, -1, 2};
  CHECK(*ComputeMetric(log, 0, MetricKind::kFinal) == -1);
  CHECK(*ComputeMetric(log, 0, MetricKind::kMin) == -1);
  CHECK(*ComputeMetric(log, 0, MetricKind::kMax) == 2);
  CHECK(*ComputeMetric(log, 0, MetricKind::kAbsMax) == 2);
  // Trapezoids: (0 + 2) / 2 * 1 + (2 - 1) / 2 * 2 = 2 over 3 s.
  CHECK(*ComputeMetric(log, 0, MetricKind::kMean) == Approx(2.0 / 3.0));
  // Of v^2: (0 + 4) / 2 * 1 + (4 + 1) / 2 * 2 = 7 over 3 s.
  CHECK(*ComputeMetric(log, 0, MetricKind::kRms) == Approx(std::sqrt(7.0 / 3.0)));
  // a crosses 1 halfway from 0 (t=0) to 2 (t=1); b dips first and crosses at t = 1 + 0.5 * 2.
  CHECK(*ComputeMetric(log, 0, MetricKind::kFirstCrossing, 1.0) == Approx(0.5));
  CHECK(*ComputeMetric(log, 1, MetricKind::kFirstCrossing, 1.0) == Approx(2.0));
  CHECK_FALSE(ComputeMetric(log, 0, MetricKind::kFirstCrossing, 3.0).has_value());
  CHECK(*ComputeMetric(log, 1, MetricKind::kAbsMax) == 2);
  SignalLog negative;
  negative.columns = {"x"};
  negative.times = {0, 1};
  negative.values = {-5, 1};
  CHECK(*ComputeMetric(negative, 0, MetricKind::kAbsMax) == 5);
  CHECK(*ComputeMetric(negative, 0, MetricKind::kMean) == Approx(-2));
  SignalLog empty;
  empty.columns = {"x"};
  CHECK_FALSE(ComputeMetric(empty, 0, MetricKind::kFinal).has_value());
}

TEST_CASE("The summary is byte-identical whatever the thread count", "[batch]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml", kSmallSpec);
  std::string reference;
  for (int threads : {1, 2, 4}) {
    const std::string out = dir / ("out" + std::to_string(threads));
    std::string err;
    REQUIRE(Batch(spec, out, threads, &err) == 0);
    const std::string summary = Read(out + "/summary.csv");
    if (reference.empty()) reference = summary;
    CHECK(summary == reference);
  }
  const std::vector<std::string> lines = Lines(reference);
  REQUIRE(lines.size() == 7);
  CHECK(lines[0] ==
        "run,plant.mass,plant.damping,controller.Ki,final_position,peak_force,rise,status,error");
  for (int run = 0; run < 6; ++run) {
    const std::vector<std::string> f = Fields(lines[run + 1]);
    REQUIRE(f.size() == 9);
    CHECK(f[0] == std::to_string(run));
    CHECK(std::stod(f[1]) == (run < 3 ? 1.0 : 2.0));
    CHECK(f[7] == "ok");
    CHECK(f[8].empty());
    // The set-point 0.05 - 0.05 cos(pi t) is below 0.01 m until t = acos(0.8) / pi = 0.205 s,
    // so a tracking mass reaches 0.01 m (the rise threshold) only near 0.2 s or later: within
    // 0.2 s the position stays small and positive.
    CHECK(std::stod(f[4]) > 0);
    CHECK(std::stod(f[4]) < 0.02);
  }
}

TEST_CASE("A run with a parameter out of range fails alone with the parameter's message",
          "[batch]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml",
                                 "diagram: mass_spring_pid\n"
                                 "duration: 0.05\n"
                                 "seed: 3\n"
                                 "monte_carlo:\n"
                                 "  samples: 12\n"
                                 "  parameters:\n"
                                 "    plant.mass: {distribution: uniform, min: -1, max: 1}\n"
                                 "metrics:\n"
                                 "  - {name: final_position, signal: position, kind: final}\n");
  std::string err;
  REQUIRE(Batch(spec, dir / "out", 2, &err) == 3);  // done, with failed runs
  const std::vector<std::string> lines = Lines(Read(dir / "out/summary.csv"));
  REQUIRE(lines.size() == 13);
  int failed = 0, ok = 0;
  for (int run = 0; run < 12; ++run) {
    const std::vector<std::string> f = Fields(lines[run + 1]);
    REQUIRE(f.size() == 5);
    const double mass = std::stod(f[1]);
    // The value is reported as drawn, not clipped.
    CHECK(mass == SampleValue({"plant.mass", Distribution::kUniform, -1, 1, 0}, 3, run, 0));
    if (mass < 1e-9) {
      ++failed;
      CHECK(f[3] == "failed");
      CHECK(f[2].empty());
      CHECK_THAT(f[4], Catch::Contains("plant.mass") && Catch::Contains("kg"));
    } else {
      ++ok;
      CHECK(f[3] == "ok");
      CHECK_FALSE(f[2].empty());
    }
  }
  CHECK(failed > 0);
  CHECK(ok > 0);
  CHECK_THAT(err, Catch::Contains("12 runs done, " + std::to_string(failed) + " failed"));
}

// Rows of the journal after its first line, by run id.
std::multiset<long long> JournalIds(const std::string& path) {
  std::multiset<long long> ids;
  const std::vector<std::string> lines = Lines(Read(path));
  for (std::size_t i = 1; i < lines.size(); ++i) ids.insert(RowRunId(lines[i]));
  return ids;
}

std::size_t JournalRows(const std::string& path) {
  const std::string text = Read(path);
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  return lines > 0 ? lines - 1 : 0;
}

// Waits (up to 20 s) until the journal at `path` holds `rows` rows; false (and the child's exit
// status in `status`) if `child` exits before.
bool WaitForRows(const std::string& path, std::size_t rows, pid_t child, int* status) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    if (JournalRows(path) >= rows) return true;
    if (::waitpid(child, status, WNOHANG) == child) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return false;
}

// Kills `child` with `signal_number` once the journal has `rows` rows; its wait status.
int KillAfterRows(pid_t child, const std::string& journal, std::size_t rows, int signal_number) {
  int status = 0;
  if (!WaitForRows(journal, rows, child, &status)) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
    FAIL("the batch ended (wait status " << status << ") before " << rows << " rows");
  }
  ::kill(child, signal_number);
  ::waitpid(child, &status, 0);
  return status;
}

const char* kResumeSpec = R"(diagram: mass_spring_pid
duration: 0.5
seed: 11
grid:
  controller.Kp: [1000, 2000]
monte_carlo:
  samples: 150
  parameters:
    plant.stiffness: {distribution: normal, mean: 100, std: 10}
metrics:
  - {name: rms_position, signal: position, kind: rms}
  - {name: mean_force, signal: force, kind: mean}
)";

TEST_CASE("A batch killed with SIGKILL resumes to the summary of an uninterrupted run", "[batch]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml", kResumeSpec);
  REQUIRE(Batch(spec, dir / "reference", 2) == 0);
  const std::string reference = Read(dir / "reference/summary.csv");
  REQUIRE(Lines(reference).size() == 301);

  const std::string out = dir / "out";
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::_exit(Batch(spec, out, 1));
  }
  KillAfterRows(child, out + "/summary.journal", 3, SIGKILL);
  CHECK(JournalRows(out + "/summary.journal") < 300);
  // A row cut by the kill in the middle of its write.
  {
    std::ofstream journal(out + "/summary.journal", std::ios::app | std::ios::binary);
    journal << "299,2000,97.";
  }
  REQUIRE(Batch(spec, out, 2) == 0);
  CHECK(Read(out + "/summary.csv") == reference);
  const std::multiset<long long> ids = JournalIds(out + "/summary.journal");
  CHECK(ids.size() == 300);
  for (long long id = 0; id < 300; ++id) REQUIRE(ids.count(id) == 1);
  // Nothing left: a third run changes nothing.
  REQUIRE(Batch(spec, out, 2) == 0);
  CHECK(Read(out + "/summary.csv") == reference);
  CHECK(JournalRows(out + "/summary.journal") == 300);
}

TEST_CASE("SIGINT stops a batch with 130 and a summary of the runs done", "[batch]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml", kResumeSpec);
  const std::string out = dir / "out";
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::_exit(Batch(spec, out, 1));
  }
  const int status = KillAfterRows(child, out + "/summary.journal", 2, SIGINT);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const std::vector<std::string> lines = Lines(Read(out + "/summary.csv"));
  CHECK(lines.size() >= 3);
  CHECK(lines.size() < 301);
  CHECK(lines.size() == JournalRows(out + "/summary.journal") + 1);
  REQUIRE(Batch(spec, out, 2) == 0);
  CHECK(Lines(Read(out + "/summary.csv")).size() == 301);
}

TEST_CASE("A journal written for another spec is refused", "[batch]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml", kSmallSpec);
  REQUIRE(Batch(spec, dir / "out", 2) == 0);
  std::string other_text = kSmallSpec;
  other_text.replace(other_text.find("seed: 7"), 7, "seed: 8");
  const std::string other = Write(dir / "other.yaml", other_text);
  std::string err;
  CHECK(Batch(other, dir / "out", 2, &err) == 2);
  CHECK_THAT(err, Catch::Contains("different batch spec"));
  // The same spec with only comments and output options changed is the same batch.
  const std::string same =
      Write(dir / "same.yaml", std::string("# a comment\n") + kSmallSpec + "save_signals: false\n");
  CHECK(Batch(same, dir / "out", 2) == 0);
}

TEST_CASE("save_signals writes each run's log", "[batch]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml",
                                 "diagram: mass_spring_pid\nduration: 0.01\nsave_signals: true\n"
                                 "grid:\n  plant.mass: [1, 2]\n");
  REQUIRE(Batch(spec, dir / "out", 2) == 0);
  for (int run : {0, 1}) {
    const std::vector<std::string> lines =
        Lines(Read(dir / ("out/runs/" + std::to_string(run) + "/signals.csv")));
    REQUIRE(lines.size() > 2);
    CHECK(lines[0] == "time,setpoint,position,velocity,force");
  }
}

TEST_CASE("The example specs are valid and the grid example runs", "[batch]") {
  const fs::path examples = fs::path(__FILE__).parent_path() / "../../examples/batch";
  const BatchSpec grid = LoadSpec((examples / "mass_spring_grid.yaml").string());
  CHECK(grid.runs() == 6);
  const BatchSpec monte_carlo = LoadSpec((examples / "mass_spring_monte_carlo.yaml").string());
  CHECK(monte_carlo.runs() == 100);
  CHECK(monte_carlo.seed == 42);
  TempDir dir;
  REQUIRE(Batch((examples / "mass_spring_grid.yaml").string(), dir / "out", 2) == 0);
  const std::vector<std::string> lines = Lines(Read(dir / "out/summary.csv"));
  REQUIRE(lines.size() == 7);
  for (std::size_t i = 1; i < lines.size(); ++i) CHECK(Fields(lines[i])[7] == "ok");
}

TEST_CASE("The journal counts rows out of order and a superseding row once, latest status wins",
          "[batch]") {
  TempDir dir;
  const std::string path = dir / "summary.journal";
  // Rows as threads, ranks and a retry leave them: out of id order, 2 failed then ok, 7 twice
  // (two ranks racing a resume), 4 failed twice.
  Write(path,
        "# handsim batch journal v1 spec=x runs=10\n"
        "7,1,ok,\n2,1,failed,\"boom\"\n9,1,ok,\n0,1,ok,\n2,1,ok,\n5,1,failed,\"x\"\n"
        "7,1,ok,\n4,1,failed,\"y\"\n4,1,failed,\"y\"\n1,1,ok,\n3,1,failed,\"z\"\n");
  {
    Journal journal(path, "x", 10);
    CHECK_FALSE(journal.created());
    // By hand: ids 0, 1, 2, 3, 4, 5, 7, 9 have rows; the latest of 3, 4 and 5 failed.
    CHECK(journal.done_count() == 8);
    CHECK(journal.failed_count() == 3);
    CHECK(journal.Status(2) == Journal::kOk);
    CHECK(journal.Status(4) == Journal::kFailed);
    CHECK(journal.Status(6) == Journal::kNotDone);
    using Intervals = std::vector<std::pair<long long, long long>>;
    CHECK(journal.done().Intervals() == Intervals{{0, 6}, {7, 8}, {9, 10}});
    CHECK(journal.failed().Intervals() == Intervals{{3, 6}});
    journal.Append("6,1,failed,\"w\"");
    CHECK(journal.done_count() == 9);
    CHECK(journal.failed_count() == 4);
    journal.Append("3,1,ok,");  // supersedes a failed row: done once, no longer failed
    CHECK(journal.done_count() == 9);
    CHECK(journal.failed_count() == 3);
    CHECK(journal.retried().empty());
  }
  // Reopened to retry: the failed runs 4, 5, 6 are not done until their new rows.
  Journal journal(path, "x", 10, /*retry_failed=*/true);
  CHECK(journal.retried().Intervals() == std::vector<std::pair<long long, long long>>{{4, 7}});
  CHECK(journal.done_count() == 6);
  CHECK(journal.failed_count() == 0);
  CHECK(journal.Status(5) == Journal::kNotDone);
  journal.Append("5,1,failed,\"again\"");
  journal.Append("4,1,ok,");
  CHECK(journal.done_count() == 8);
  CHECK(journal.failed_count() == 1);
}

// The peak resident size of the waited-for children of this process, in MB.
double ChildrenPeakMegabytes() {
  struct rusage usage = {};
  ::getrusage(RUSAGE_CHILDREN, &usage);
  return usage.ru_maxrss / 1024.0;  // kB on Linux
}

TEST_CASE("A batch of 1e9 runs starts without memory per run and stops on SIGINT", "[batch]") {
  TempDir dir;
  // The most runs a spec may have (10 grid points x the most samples), each trivially short.
  const std::string spec = Write(dir / "spec.yaml",
                                 "diagram: mass_spring_pid\nduration: 0.001\n"
                                 "grid:\n  plant.mass: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n"
                                 "monte_carlo: {samples: 100000000}\n"
                                 "metrics:\n  - {name: p, signal: position, kind: final}\n");
  REQUIRE(LoadSpec(spec).runs() == 1000000000);
  const std::string out = dir / "out";
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::_exit(Batch(spec, out, 2));
  }
  const int status = KillAfterRows(child, out + "/summary.journal", 3, SIGINT);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const std::vector<std::string> lines = Lines(Read(out + "/summary.csv"));
  CHECK(lines.size() == JournalRows(out + "/summary.journal") + 1);
  CHECK(lines.size() >= 4);
  // One byte per run would be 1000 MB; the batch itself needs a few MB. AddressSanitizer's
  // shadow memory and quarantine add their own.
#if defined(__SANITIZE_ADDRESS__)
  const double limit = 600;
#else
  const double limit = 200;
#endif
  CHECK(ChildrenPeakMegabytes() < limit);
}

#ifdef HANDSIM_EXECUTABLE
TEST_CASE("Failed runs retried (--retry-failed) run again and their new rows replace the old",
          "[batch]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml",
                                 "diagram: mass_spring_pid\n"
                                 "duration: 0.05\n"
                                 "save_signals: true\n"
                                 "grid:\n"
                                 "  plant.mass: [1.0, 2.0, 3.0]\n"
                                 "metrics:\n"
                                 "  - {name: final_position, signal: position, kind: final}\n");
  // Run 1's log cannot be written (a file where its folder goes), as on a full disk.
  fs::create_directories(dir / "out/runs");
  Write(dir / "out/runs/1", "in the way");
  std::string err;
  REQUIRE(Batch(spec, dir / "out", 1, &err) == 3);
  CHECK_THAT(err, Catch::Contains("3 runs done, 1 failed") && Catch::Contains("--retry-failed"));
  CHECK(Fields(Lines(Read(dir / "out/summary.csv"))[2])[3] == "failed");
  // A plain rerun keeps it failed and runs nothing.
  REQUIRE(Batch(spec, dir / "out", 1) == 3);
  CHECK(JournalRows(dir / "out/summary.journal") == 3);
  // Freed, and retried: the run is done now, and its new row is the one in the summary.
  fs::remove(dir / "out/runs/1");
  BatchOptions o;
  o.spec_path = spec;
  o.out_dir = dir / "out";
  o.threads = 1;
  o.progress = false;
  o.retry_failed = true;
  int code = -1;
  err = CaptureStderr([&] { code = RunBatch(o); });
  CHECK(code == 0);
  CHECK_THAT(err, Catch::Contains("retrying 1 failed runs (1)") &&
                      Catch::Contains("3 runs done, 0 failed (of the 1 retried, 0 failed again)"));
  CHECK(JournalRows(dir / "out/summary.journal") == 4);
  const std::vector<std::string> lines = Lines(Read(dir / "out/summary.csv"));
  REQUIRE(lines.size() == 4);
  for (int run = 0; run < 3; ++run) CHECK(Fields(lines[run + 1])[3] == "ok");
  CHECK(fs::exists(dir / "out/runs/1/signals.csv"));
}

TEST_CASE("A run past the spec's timeout is a failed row and the batch goes on", "[batch]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml",
                                 "diagram: mass_spring_pid\n"
                                 "timeout: 0.3\n"
                                 "grid:\n"
                                 "  controller.Kp: [1000, 2000]\n"
                                 "duration: 1e5\n"
                                 "metrics:\n"
                                 "  - {name: final_position, signal: position, kind: final}\n");
  std::string err;
  const auto start = std::chrono::steady_clock::now();
  CHECK(Batch(spec, dir / "out", 1, &err) == 3);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(20));
  CHECK_THAT(err, Catch::Contains("2 runs done, 2 failed"));
  const std::vector<std::string> lines = Lines(Read(dir / "out/summary.csv"));
  REQUIRE(lines.size() == 3);
  for (int run = 0; run < 2; ++run) {
    CHECK(Fields(lines[run + 1])[3] == "failed");
    CHECK_THAT(Fields(lines[run + 1])[4], Catch::Contains("timed out"));
  }
}

TEST_CASE("A spec with a second YAML document is refused", "[batch]") {
  CHECK_THAT(SpecErrorOf("diagram: mass_spring_pid\n---\ndiagram: x\n"),
             Catch::Contains("spec.yaml, line 3") && Catch::Contains("second YAML document"));
}

TEST_CASE("A second batch in a folder another batch is writing is refused", "[batch]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml", kSmallSpec);
  fs::create_directories(dir / "out");
  // The first batch, as far as the lock goes.
  Journal first(dir / "out/summary.journal", "x", 6);
  std::string err;
  CHECK(Batch(spec, dir / "out", 1, &err) == 2);
  CHECK_THAT(err, Catch::Contains("another handsim batch is writing"));
  CHECK_THROWS_WITH(Journal(dir / "out/summary.journal", "x", 6),
                    Catch::Contains("another handsim batch"));
  CHECK_FALSE(fs::exists(dir / "out/summary.csv"));
}

TEST_CASE("A new batch in an old batch's folder removes the old summary and logs", "[batch]") {
  TempDir dir;
  const std::string first = Write(dir / "first.yaml",
                                  "diagram: mass_spring_pid\nduration: 0.05\nsave_signals: true\n"
                                  "grid:\n  plant.mass: [1.0, 2.0, 3.0, 4.0]\n"
                                  "metrics:\n  - {name: p, signal: position, kind: final}\n");
  REQUIRE(Batch(first, dir / "out", 1) == 0);
  REQUIRE(fs::exists(dir / "out/runs/3/signals.csv"));
  fs::remove(dir / "out/summary.journal");  // as the mismatch message advises
  const std::string second = Write(dir / "second.yaml",
                                   "diagram: mass_spring_pid\nduration: 0.05\n"
                                   "grid:\n  plant.mass: [5.0, 6.0]\n"
                                   "metrics:\n  - {name: p, signal: position, kind: final}\n");
  REQUIRE(Batch(second, dir / "out", 1) == 0);
  CHECK_FALSE(fs::exists(dir / "out/runs"));
  const std::vector<std::string> lines = Lines(Read(dir / "out/summary.csv"));
  REQUIRE(lines.size() == 3);
  CHECK(Fields(lines[1])[1] == "5");
}

TEST_CASE("The handsim command killed mid-batch resumes to the uninterrupted summary", "[batch]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml", kResumeSpec);
  REQUIRE(Batch(spec, dir / "reference", 2) == 0);
  const std::string out = dir / "out";
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 2);
    ::execl(HANDSIM_EXECUTABLE, HANDSIM_EXECUTABLE, "batch", spec.c_str(), "--out", out.c_str(),
            "--threads", "1", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  INFO("fails here if the handsim command has no batch subcommand (it exits before any row)");
  KillAfterRows(child, out + "/summary.journal", 3, SIGKILL);
  REQUIRE(Batch(spec, out, 2) == 0);
  CHECK(Read(out + "/summary.csv") == Read(dir / "reference/summary.csv"));
  const std::multiset<long long> ids = JournalIds(out + "/summary.journal");
  CHECK(ids.size() == 300);
  CHECK(std::set<long long>(ids.begin(), ids.end()).size() == 300);
}
#endif

// Not run by default: `batch_tests "[.bench]"` measures runs/s of a 200-run batch.
TEST_CASE("Throughput of a 200-run batch", "[.bench]") {
  TempDir dir;
  const std::string spec = Write(dir / "spec.yaml",
                                 "diagram: mass_spring_pid\nduration: 1.0\nseed: 1\n"
                                 "monte_carlo:\n  samples: 200\n  parameters:\n"
                                 "    plant.damping: {distribution: uniform, min: 1, max: 5}\n"
                                 "metrics:\n  - {name: f, signal: position, kind: final}\n");
  for (int threads : {1, 2}) {
    const auto start = std::chrono::steady_clock::now();
    REQUIRE(Batch(spec, dir / ("out" + std::to_string(threads)), threads) == 0);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("threads %d: %.1f runs/s\n", threads, 200 / s);
  }
}

}  // namespace
}  // namespace handsim::batch
