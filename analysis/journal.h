// The batch journal and summary: every finished run is appended to <out>/summary.journal as one
// complete CSV line with a single write(), so a killed batch loses only the runs in flight, and a
// rerun skips what is done. summary.csv is rebuilt from the journal, sorted by run id, and
// replaced atomically. Neither keeps rows in memory: the journal keeps which runs are done as
// intervals of ids (memory grows with the runs finished out of order, not with the run count),
// the summary writer an index of small integers per row.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/run_id_set.h"
#include "analysis/spec.h"

namespace handsim::batch {

/// An existing journal written for another spec (or another run count), or one that another
/// batch is writing now (it holds the journal's lock).
class JournalMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// %.17g, which round-trips doubles.
std::string FormatNumber(double v);
/// `text` as one CSV field: quoted (with doubled quotes) when not empty; line breaks become spaces
/// so that a row is always one line.
std::string CsvField(const std::string& text);
/// "run,<parameter paths...>,<metric names...>,status,error".
std::string SummaryHeader(const BatchSpec& spec);
/// The run id at the start of a journal row, or -1 when the row does not start with one.
long long RowRunId(const std::string& row);
/// The status field of a row ("ok" or "failed"): the last field but one (the error is last).
std::string RowStatus(const std::string& row);

class Journal {
 public:
  /// Opens (creating when absent) `path` for a spec of hash `spec_hash` with `runs` runs, and
  /// locks it (an advisory flock, released when the journal is closed or the process ends). An
  /// existing journal's completed rows are marked done -- except failed ones when
  /// `retry_failed`, which are then run again (their new row supersedes the old); a trailing
  /// partial line (a write cut by a kill) is cut off. Throws JournalMismatch for another spec's
  /// journal or one locked by another batch, std::runtime_error for I/O errors.
  Journal(std::string path, const std::string& spec_hash, long long runs,
          bool retry_failed = false);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  /// The runs with a row (ok or failed), but not those `retry_failed` reopened until their new
  /// row. Not to be read while another thread appends.
  const RunIdSet& done() const { return done_; }
  /// The runs whose latest row has status "failed". Same caveat.
  const RunIdSet& failed() const { return failed_; }
  /// kNotDone, kOk or kFailed: run `id`'s latest row's status. Same caveat.
  std::uint8_t Status(long long id) const;
  static constexpr std::uint8_t kNotDone = 0, kOk = 1, kFailed = 2;
  /// done().count(); may be read while rows are appended (progress).
  long long done_count() const { return done_count_.load(); }
  /// failed().count(); may be read while rows are appended.
  long long failed_count() const { return failed_count_.load(); }
  /// The failed runs that `retry_failed` reopened.
  const RunIdSet& retried() const { return retried_; }
  /// True when this journal was created now (there was none, or an empty one).
  bool created() const { return created_; }
  /// Appends `row` (no line break) as one line with one write(); thread-safe. fsyncs at most
  /// once a second. Throws std::runtime_error on I/O errors.
  void Append(const std::string& row);
  /// fsyncs what was appended.
  void Sync();
  const std::string& path() const { return path_; }

 private:
  /// Records `row` as its run's latest (rows of ids outside [0, runs) are not recorded).
  void Record(const std::string& row);

  std::string path_;
  long long runs_ = 0;
  int fd_ = -1;
  RunIdSet done_, failed_;
  std::atomic<long long> done_count_{0}, failed_count_{0};
  RunIdSet retried_;
  bool created_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_sync_;
  bool dirty_ = false;
};

/// Writes `summary_path` atomically (a temporary file renamed onto it) from the rows of the
/// journal at `journal_path`: `header`, then the latest row of each run id, sorted by id.
/// Throws std::runtime_error on I/O errors.
void WriteSummary(const std::string& journal_path, const std::string& summary_path,
                  const std::string& header);

}  // namespace handsim::batch
