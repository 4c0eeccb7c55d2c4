#include "analysis/journal.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>

#include "framework/csv.h"

namespace handsim::batch {

namespace {

constexpr const char* kMagic = "# handsim batch journal v1";

[[noreturn]] void IoError(const std::string& what, const std::string& path) {
  throw std::runtime_error(what + " " + path + ": " + std::strerror(errno));
}

void WriteAll(int fd, const char* data, std::size_t size, const std::string& path) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      IoError("cannot write", path);
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

// Calls `line(offset, text)` for each complete line of `fd` from its start; returns the offset
// just past the last complete line. Reads in blocks, holding at most one line at a time.
long long ScanLines(int fd, const std::string& path,
                    const std::function<void(long long, const std::string&)>& line) {
  std::vector<char> block(1 << 16);
  std::string current;
  long long offset = 0, line_start = 0;
  for (;;) {
    const ssize_t n = ::pread(fd, block.data(), block.size(), offset);
    if (n < 0) {
      if (errno == EINTR) continue;
      IoError("cannot read", path);
    }
    if (n == 0) break;
    for (ssize_t i = 0; i < n; ++i) {
      if (block[i] == '\n') {
        line(line_start, current);
        current.clear();
        line_start = offset + i + 1;
      } else {
        current += block[i];
      }
    }
    offset += n;
  }
  return line_start;
}

}  // namespace

std::string FormatNumber(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string CsvField(const std::string& text) {
  if (text.empty()) return "";
  std::string out = "\"";
  for (char c : text) {
    if (c == '"')
      out += "\"\"";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out + "\"";
}

std::string SummaryHeader(const BatchSpec& spec) {
  std::string h = "run";
  for (const std::string& p : spec.parameter_paths()) h += "," + p;
  for (const MetricSpec& m : spec.metrics) h += "," + m.name;
  return h + ",status,error";
}

long long RowRunId(const std::string& row) {
  long long id = 0;
  std::size_t i = 0;
  for (; i < row.size() && row[i] >= '0' && row[i] <= '9' && i < 18; ++i)
    id = id * 10 + (row[i] - '0');
  if (i == 0 || i >= row.size() || row[i] != ',') return -1;
  return id;
}

std::string RowStatus(const std::string& row) {
  // Fields are numbers except the error, which is quoted (with doubled quotes) when not empty.
  const std::vector<std::string> fields = SplitCsvLine(row);
  return fields.size() >= 2 ? fields[fields.size() - 2] : std::string();
}

Journal::Journal(std::string path, const std::string& spec_hash, long long runs, bool retry_failed)
    : path_(std::move(path)), runs_(runs) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) IoError("cannot open", path_);
  // Two batches in one folder would run the same runs twice: the second is refused.
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK)
      throw JournalMismatch("another handsim batch is writing " + path_ +
                            " (it holds the journal's lock): wait until it ends, or give this "
                            "batch another out folder");
    errno = error;
    IoError("cannot lock", path_);
  }
  const std::string header =
      std::string(kMagic) + " spec=" + spec_hash + " runs=" + std::to_string(runs);
  bool first = true, header_ok = false;
  std::string bad;
  long long bad_line = 0, line_number = 0;
  const long long complete = ScanLines(fd_, path_, [&](long long, const std::string& text) {
    ++line_number;
    if (first) {
      first = false;
      header_ok = text == header;
      if (!header_ok) bad = text;
      return;
    }
    if (!header_ok) return;
    const long long id = RowRunId(text);
    if (id < 0 || id >= runs) {
      if (bad_line == 0) bad_line = line_number;
      return;
    }
    Record(text);
  });
  if (!first && !header_ok) {
    ::close(fd_);
    fd_ = -1;
    throw JournalMismatch(path_ + " was written for a different batch spec (its first line is '" +
                          bad + "', this spec's would be '" + header +
                          "'): use another out directory, or delete the journal to start over");
  }
  if (bad_line) {
    ::close(fd_);
    fd_ = -1;
    throw JournalMismatch(path_ + ", line " + std::to_string(bad_line) +
                          ": not a row of this batch (the journal is damaged)");
  }
  // Cut a line left partial by a kill, so that the next row starts on a line of its own.
  if (::ftruncate(fd_, complete) != 0) IoError("cannot truncate", path_);
  if (first) {
    const std::string line = header + "\n";
    WriteAll(fd_, line.data(), line.size(), path_);
    if (::fsync(fd_) != 0) IoError("cannot sync", path_);
    created_ = true;
  }
  if (retry_failed) {
    for (const auto& [begin, end] : failed_.Intervals()) {
      retried_.Insert(begin, end);
      done_.Erase(begin, end);
    }
    failed_.Clear();
    done_count_ = done_.count();
    failed_count_ = 0;
  }
  last_sync_ = std::chrono::steady_clock::now();
}

void Journal::Record(const std::string& row) {
  const long long id = RowRunId(row);
  if (id < 0 || id >= runs_) return;
  // Sets, not counters: a row superseding an earlier one of its id (a retry) counts once, and
  // its status replaces the earlier one's.
  done_.Insert(id);
  if (RowStatus(row) == "failed")
    failed_.Insert(id);
  else
    failed_.Erase(id);
  done_count_ = done_.count();
  failed_count_ = failed_.count();
}

std::uint8_t Journal::Status(long long id) const {
  if (failed_.Contains(id)) return kFailed;
  return done_.Contains(id) ? kOk : kNotDone;
}

Journal::~Journal() {
  if (fd_ >= 0) {
    ::fsync(fd_);
    ::close(fd_);
  }
}

void Journal::Append(const std::string& row) {
  std::string line = row;
  line += '\n';
  std::lock_guard<std::mutex> lock(mutex_);
  WriteAll(fd_, line.data(), line.size(), path_);
  dirty_ = true;
  Record(row);
  const auto now = std::chrono::steady_clock::now();
  if (now - last_sync_ > std::chrono::seconds(1)) {
    if (::fdatasync(fd_) != 0) IoError("cannot sync", path_);
    last_sync_ = now;
    dirty_ = false;
  }
}

void Journal::Sync() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (dirty_ && ::fsync(fd_) != 0) IoError("cannot sync", path_);
  dirty_ = false;
}

void WriteSummary(const std::string& journal_path, const std::string& summary_path,
                  const std::string& header) {
  const int in = ::open(journal_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) IoError("cannot open", journal_path);
  struct Entry {
    long long id, offset, length;
  };
  std::vector<Entry> index;
  bool first = true;
  try {
    ScanLines(in, journal_path, [&](long long offset, const std::string& text) {
      if (first) {
        first = false;
        return;
      }
      const long long id = RowRunId(text);
      if (id >= 0) index.push_back({id, offset, static_cast<long long>(text.size())});
    });
  } catch (...) {
    ::close(in);
    throw;
  }
  // Stable: of two rows of one id the latest written wins (a retried run; two ranks racing a
  // resume write equal rows).
  std::stable_sort(index.begin(), index.end(),
                   [](const Entry& a, const Entry& b) { return a.id < b.id; });
  const std::string temp = summary_path + ".tmp-" + std::to_string(::getpid());
  std::FILE* out = std::fopen(temp.c_str(), "wb");
  if (!out) {
    ::close(in);
    IoError("cannot create", temp);
  }
  bool ok = std::fputs((header + "\n").c_str(), out) >= 0;
  std::string row;
  for (std::size_t i = 0; i < index.size(); ++i) {
    const Entry& e = index[i];
    if (!ok) break;
    if (i + 1 < index.size() && index[i + 1].id == e.id) continue;  // a later row follows
    row.resize(static_cast<std::size_t>(e.length) + 1);
    ok = ::pread(in, row.data(), e.length + 1, e.offset) == e.length + 1;
    ok = ok && std::fwrite(row.data(), 1, row.size(), out) == row.size();
  }
  ::close(in);
  ok = ok && std::fflush(out) == 0 && ::fsync(fileno(out)) == 0;
  const int saved = errno;
  std::fclose(out);
  if (!ok || std::rename(temp.c_str(), summary_path.c_str()) != 0) {
    errno = ok ? errno : saved;
    std::remove(temp.c_str());
    IoError("cannot write", summary_path);
  }
}

}  // namespace handsim::batch
