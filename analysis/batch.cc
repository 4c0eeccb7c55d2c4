// RunBatch: spec -> prepared diagram -> journal -> thread pool (and MPI ranks) -> summary.csv.
#include "analysis/batch.h"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "analysis/journal.h"
#include "analysis/metrics.h"
#include "analysis/progress.h"
#include "analysis/run_cursor.h"
#include "analysis/run_id_set.h"
#include "analysis/sampling.h"
#include "analysis/spec.h"
#include "diagrams/run.h"

#ifdef HANDSIM_WITH_MPI
// Only the C API: the deprecated C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace handsim::batch {

namespace {

// The signal that interrupted the batch, 0 if none. Written by the handler only.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void OnInterrupt(int signal_number) { g_signal.store(signal_number); }

// SIGINT and SIGTERM stop the batch gracefully while it runs; a second one kills as usual
// (SA_RESETHAND), for a run that would take too long to finish.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_signal.store(0);
    struct sigaction action = {};
    action.sa_handler = OnInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ = {}, old_term_ = {};
};

struct Plan {
  RunRequest base;
  std::vector<int> metric_columns;  ///< log column of each metric
};

// The checks that need the diagram: parameter paths, scalar parameters, signals, integrator.
Plan CheckAgainstDiagram(const BatchSpec& spec, const PreparedDiagram& prepared) {
  auto fail = [&](int line, const std::string& what) {
    throw SpecError(spec.file + ", line " + std::to_string(line) + ": " + what);
  };
  auto check_parameter = [&](const std::string& path, int line) {
    try {
      const ParameterInfo& p = FindParameter(prepared.parameters(), path);
      if (p.spec->size() != 1)
        fail(line, "parameter '" + path + "' is not a scalar: batches vary scalars only");
    } catch (const SpecError&) {
      throw;
    } catch (const std::exception& e) {
      fail(line, e.what());
    }
  };
  for (const GridParameter& g : spec.grid) check_parameter(g.path, g.line);
  for (const SampledParameter& s : spec.sampled) check_parameter(s.path, s.line);
  Plan plan;
  const std::vector<std::string>& signals = prepared.signal_names();
  for (const MetricSpec& m : spec.metrics) {
    const auto it = std::find(signals.begin(), signals.end(), m.signal);
    if (it == signals.end()) {
      std::string closest;
      for (const std::string& c : ClosestNames(m.signal, signals))
        closest += (closest.empty() ? "" : ", ") + c;
      fail(m.signal_line, "diagram '" + spec.diagram + "' logs no signal '" + m.signal +
                              "' (closest: " + closest + ")");
    }
    plan.metric_columns.push_back(static_cast<int>(it - signals.begin()));
  }
  plan.base = prepared.DefaultRequest();
  if (spec.duration > 0) plan.base.t_final = spec.duration;
  plan.base.timeout = spec.timeout;
  for (const SimulatorSetting& setting : spec.simulator)  // checked when the spec was read
    setting.field->Set(&plan.base.simulator, setting.text);
  return plan;
}

// Runs one id and returns its summary row. Every failure of the run is in the row.
std::string RunOne(const BatchSpec& spec, const PreparedDiagram& prepared, const Plan& plan,
                   long long id, const std::string& out_dir) {
  const std::vector<double> values = RunValues(spec, id);
  const std::vector<std::string> paths = spec.parameter_paths();
  RunRequest request = plan.base;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    Matrix value(1, 1);
    value(0, 0) = values[i];
    request.parameters.push_back({paths[i], value});
  }
  std::string status = "ok", error;
  std::vector<std::string> metrics(spec.metrics.size());
  try {
    const RunResult result = prepared.Run(request);
    if (spec.save_signals) {
      const std::string dir = out_dir + "/runs/" + std::to_string(id);
      std::filesystem::create_directories(dir);
      result.log.WriteCsv(dir + "/signals.csv");
    }
    if (!result.ok) {
      status = "failed";
      error = result.error;
    } else {
      for (std::size_t m = 0; m < spec.metrics.size(); ++m) {
        const std::optional<double> v = ComputeMetric(
            result.log, plan.metric_columns[m], spec.metrics[m].kind, spec.metrics[m].threshold);
        if (v) metrics[m] = FormatNumber(*v);
      }
    }
  } catch (const std::exception& e) {
    status = "failed";
    error = e.what();
  }
  std::string row = std::to_string(id);
  for (double v : values) row += "," + FormatNumber(v);
  for (const std::string& m : metrics) row += "," + m;
  return row + "," + status + "," + CsvField(error);
}

// Where rows go: the journal (this process writes it) or a queue the main thread forwards.
struct Pool {
  Pool(RunIdSet done, long long runs, long long first, long long step)
      : cursor(std::move(done), runs, first, step) {}
  RunCursor cursor;  ///< this rank's runs left, handed out in id order
  std::mutex mutex;
  std::condition_variable wake;
  int running = 0;                 ///< workers still working (under mutex)
  std::deque<std::string> outbox;  ///< rows for rank 0 (MPI, rank > 0), under mutex
  std::string error;               ///< the first I/O error, under mutex
  std::atomic<bool> stop{false};
};

void Work(Pool* pool, Journal* journal, const BatchSpec& spec, const PreparedDiagram& prepared,
          const Plan& plan, const std::string& out_dir) {
  while (!pool->stop.load() && g_signal.load() == 0) {
    const long long id = pool->cursor.Next();
    if (id < 0) break;
    std::string row = RunOne(spec, prepared, plan, id, out_dir);
    try {
      if (journal) {
        journal->Append(row);
        pool->wake.notify_all();
      } else {
        std::lock_guard<std::mutex> lock(pool->mutex);
        pool->outbox.push_back(std::move(row));
        pool->wake.notify_all();
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(pool->mutex);
      if (pool->error.empty()) pool->error = e.what();
      pool->stop.store(true);
    }
  }
  std::lock_guard<std::mutex> lock(pool->mutex);
  --pool->running;
  pool->wake.notify_all();
}

struct Ranks {
  int rank = 0, size = 1;
  bool mpi = false;          ///< more than one rank
  bool initialized = false;  ///< MPI initialized by RunBatch, to finalize
};

#ifdef HANDSIM_WITH_MPI
constexpr int kRowTag = 1, kDoneTag = 2;

// Gives every rank rank 0's `set`: its interval count, then the intervals as pairs of ids --
// in proportion to the runs done out of order, not to the run count.
void BroadcastFromRankZero(RunIdSet* set) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::vector<long long> flat;
  if (rank == 0)
    for (const auto& [begin, end] : set->Intervals()) {
      flat.push_back(begin);
      flat.push_back(end);
    }
  long long size = static_cast<long long>(flat.size());
  MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  flat.resize(static_cast<std::size_t>(size));
  // In chunks: MPI counts are ints.
  for (long long at = 0; at < size; at += 1 << 28) {
    const int n = static_cast<int>(std::min<long long>(size - at, 1 << 28));
    MPI_Bcast(flat.data() + at, n, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  }
  if (rank != 0) {
    set->Clear();
    for (std::size_t i = 0; i + 1 < flat.size(); i += 2) set->Insert(flat[i], flat[i + 1]);
  }
}

bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}
#endif

Ranks StartRanks() {
  Ranks r;
#ifdef HANDSIM_WITH_MPI
  int initialized = 0;
  MPI_Initialized(&initialized);
  // Initializing MPI outside mpirun would start a singleton runtime for nothing.
  if (!initialized && LaunchedByMpi()) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    r.initialized = true;
    initialized = 1;
  }
  if (initialized) {
    MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &r.size);
    r.mpi = r.size > 1;
  }
#endif
  return r;
}

void StopRanks(const Ranks& r) {
#ifdef HANDSIM_WITH_MPI
  if (r.initialized) {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }
#else
  (void)r;
#endif
}

// The largest of every rank's code, so that all ranks stop together on an error.
int AgreeOnCode(const Ranks& r, int code) {
#ifdef HANDSIM_WITH_MPI
  if (r.mpi) {
    int all = 0;
    MPI_Allreduce(&code, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return all;
  }
#else
  (void)r;
#endif
  return code;
}

// Every run is done, some with status "failed".
constexpr int kSomeRunsFailed = 3;

int RunBatchOnRanks(const BatchOptions& options, const Ranks& ranks) {
  const bool speaker = ranks.rank == 0;
  auto report = [&](const std::string& what) {
    if (speaker) std::cerr << "handsim batch: " << what << "\n";
  };
  // 1. The spec and the diagram, checked on every rank (they all need them).
  int code = 0;
  BatchSpec spec;
  std::unique_ptr<PreparedDiagram> prepared;
  Plan plan;
  std::string out_dir;
  try {
    if (options.threads < 0) throw SpecError("--threads must be >= 0");
    spec = LoadSpec(options.spec_path);
    out_dir = options.out_dir.empty() ? spec.out : options.out_dir;
    if (out_dir.empty())
      throw SpecError(spec.file + ": no output directory (give `out:` in the spec, or --out)");
    const DiagramEntry* entry = nullptr;
    try {
      entry = &BuiltinDiagrams().Find(spec.diagram);
    } catch (const std::exception& e) {
      throw SpecError(spec.file + ", line " + std::to_string(spec.diagram_line) + ": " + e.what());
    }
    try {
      prepared = std::make_unique<PreparedDiagram>(*entry);
    } catch (const std::exception& e) {
      report("cannot build diagram '" + spec.diagram + "': " + e.what());
      code = 1;
    }
    if (code == 0) plan = CheckAgainstDiagram(spec, *prepared);
  } catch (const std::exception& e) {
    report(e.what());
    code = 2;
  }
  code = AgreeOnCode(ranks, code);
  if (code) return code;

  // 2. The journal, on rank 0: what is done already. The other ranks learn it by broadcast.
  const long long runs = spec.runs();
  std::unique_ptr<Journal> journal;
  const std::string journal_path = out_dir + "/summary.journal";
  const std::string summary_path = out_dir + "/summary.csv";
  if (speaker) {
    try {
      std::filesystem::create_directories(out_dir);
      // The effective run settings too: a diagram whose defaults changed is another batch.
      std::string settings = "t_final=" + FormatNumber(plan.base.t_final);
      for (const SimulatorConfigField& f : SimulatorConfigFields())
        settings += " " + std::string(f.key) + "=" + f.Text(plan.base.simulator);
      settings += "\n";
      journal = std::make_unique<Journal>(journal_path, HashText(spec.Normalized() + settings),
                                          runs, options.retry_failed);
      // A new journal starts a new batch in this folder: what an earlier one left (its summary,
      // its runs' logs) is not this batch's and goes.
      if (journal->created() && std::filesystem::exists(summary_path)) {
        std::filesystem::remove(summary_path);
        std::filesystem::remove_all(out_dir + "/runs");
      }
      const RunIdSet& retried = journal->retried();
      if (!retried.empty()) {
        std::string ids;
        int listed = 0;
        for (long long id = retried.NextPresent(0); id >= 0 && listed < 20;
             id = retried.NextPresent(id + 1), ++listed)
          ids += (listed ? ", " : "") + std::to_string(id);
        if (retried.count() > 20) ids += ", ...";
        report("retrying " + std::to_string(retried.count()) + " failed runs (" + ids + ")");
      }
    } catch (const JournalMismatch& e) {
      report(e.what());
      code = 2;
    } catch (const std::exception& e) {
      report(e.what());
      code = 1;
    }
  }
  code = AgreeOnCode(ranks, code);
  if (code) return code;
  RunIdSet done_before;
  if (speaker) done_before = journal->done();
  long long already_done = speaker ? journal->done_count() : 0;
#ifdef HANDSIM_WITH_MPI
  if (ranks.mpi) BroadcastFromRankZero(&done_before);
#endif

  // 3. This rank's share of what is left: ids rank, rank + size, ... not done before.
  Pool pool(std::move(done_before), runs, ranks.rank, ranks.size);
  unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads)
                                         : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(
      std::max<long long>(1, std::min<long long>(threads, pool.cursor.remaining())));
  Progress progress(runs, already_done, options.progress && speaker);
  InterruptGuard interrupts;
  pool.running = static_cast<int>(threads);
  std::vector<std::thread> workers;
  for (unsigned t = 0; t < threads; ++t)
    workers.emplace_back(Work, &pool, journal.get(), std::cref(spec), std::cref(*prepared),
                         std::cref(plan), std::cref(out_dir));

  // 4. The main thread: progress, and under MPI the traffic of rows to rank 0.
  int ranks_running = ranks.size - 1;
  bool sent_done = false;
  for (;;) {
    bool workers_done = false;
    std::deque<std::string> outgoing;
    {
      std::unique_lock<std::mutex> lock(pool.mutex);
      pool.wake.wait_for(lock, std::chrono::milliseconds(ranks.mpi ? 5 : 100));
      workers_done = pool.running == 0;
      outgoing.swap(pool.outbox);
    }
#ifdef HANDSIM_WITH_MPI
    if (ranks.mpi && !speaker) {
      for (std::string& row : outgoing)
        MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, kRowTag, MPI_COMM_WORLD);
      if (workers_done && !sent_done) {
        MPI_Send(nullptr, 0, MPI_CHAR, 0, kDoneTag, MPI_COMM_WORLD);
        sent_done = true;
      }
    }
    if (ranks.mpi && speaker) {
      for (;;) {
        int pending = 0;
        MPI_Status status;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &pending, &status);
        if (!pending) break;
        int count = 0;
        MPI_Get_count(&status, MPI_CHAR, &count);
        std::string row(static_cast<std::size_t>(count), '\0');
        MPI_Recv(row.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        if (status.MPI_TAG == kDoneTag) {
          --ranks_running;
          continue;
        }
        try {
          journal->Append(row);
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(pool.mutex);
          if (pool.error.empty()) pool.error = e.what();
          pool.stop.store(true);
        }
      }
    }
#else
    (void)outgoing;
    (void)sent_done;
#endif
    if (speaker) progress.Update(journal->done_count());
    if (workers_done && (speaker ? ranks_running == 0 : sent_done || !ranks.mpi)) break;
  }
  for (std::thread& w : workers) w.join();

  // 5. The summary, from the journal.
  const int interrupted = g_signal.load();
  code = pool.error.empty() ? 0 : 1;
  if (!pool.error.empty()) report(pool.error);
  if (speaker) {
    progress.Finish(journal->done_count());
    try {
      journal->Sync();
      WriteSummary(journal_path, summary_path, SummaryHeader(spec));
    } catch (const std::exception& e) {
      report(e.what());
      code = 1;
    }
    if (interrupted)
      report("interrupted: " + std::to_string(journal->done_count()) + " of " +
             std::to_string(runs) + " runs done, in " + summary_path +
             "; rerun the same command to resume");
    const long long failed = journal->failed_count();
    std::string line =
        std::to_string(journal->done_count()) + " runs done, " + std::to_string(failed) + " failed";
    const RunIdSet& retried = journal->retried();
    if (!retried.empty()) {
      long long again = 0;
      for (const auto& [begin, end] : retried.Intervals())
        again += journal->failed().CountIn(begin, end);
      line += " (of the " + std::to_string(retried.count()) + " retried, " + std::to_string(again) +
              " failed again)";
    }
    report(line +
           (failed ? "; see the status and error columns of " + summary_path
                   : "; summary in " + summary_path) +
           (failed && !options.retry_failed ? " (--retry-failed runs them again)" : ""));
    if (code == 0 && !interrupted && failed > 0) code = kSomeRunsFailed;
  }
  code = AgreeOnCode(ranks, code);
  if (code == 0 && interrupted) code = 128 + interrupted;
  return code;
}

}  // namespace

int RunBatch(const BatchOptions& options) {
  Ranks ranks;
  int code = 1;
  try {
    ranks = StartRanks();
    code = RunBatchOnRanks(options, ranks);
  } catch (const std::exception& e) {
    std::cerr << "handsim batch: " << e.what() << "\n";
    code = 1;
  } catch (...) {
    std::cerr << "handsim batch: unknown error\n";
    code = 1;
  }
  StopRanks(ranks);
  return code;
}

}  // namespace handsim::batch
