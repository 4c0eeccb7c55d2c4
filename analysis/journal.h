// The batch journal and summary: every finished run is appended to <out>/summary.journal as one
// complete CSV line with a single write(), so a killed batch loses only the runs in flight, and a
// rerun skips what is done. summary.csv is rebuilt from the journal, sorted by run id, and
// replaced atomically. Neither keeps rows in memory: only an index of small integers.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/spec.h"

namespace handsim::batch {

/// An existing journal written for another spec (or another run count).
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

class Journal {
 public:
  /// Opens (creating when absent) `path` for a spec of hash `spec_hash` with `runs` runs. An
  /// existing journal's completed rows are marked done; a trailing partial line (a write cut by
  /// a kill) is cut off. Throws JournalMismatch for another spec's journal, std::runtime_error
  /// for I/O errors.
  Journal(std::string path, const std::string& spec_hash, long long runs);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  /// One byte per run id: 1 when a row for it is in the journal.
  const std::vector<std::uint8_t>& done() const { return done_; }
  long long done_count() const { return done_count_; }
  /// Appends `row` (no line break) as one line with one write(); thread-safe. fsyncs at most
  /// once a second. Throws std::runtime_error on I/O errors.
  void Append(const std::string& row);
  /// fsyncs what was appended.
  void Sync();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::vector<std::uint8_t> done_;
  long long done_count_ = 0;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_sync_;
  bool dirty_ = false;
};

/// Writes `summary_path` atomically (a temporary file renamed onto it) from the rows of the
/// journal at `journal_path`: `header`, then the first row of each run id, sorted by id.
/// Throws std::runtime_error on I/O errors.
void WriteSummary(const std::string& journal_path, const std::string& summary_path,
                  const std::string& header);

}  // namespace handsim::batch
