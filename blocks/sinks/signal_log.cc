#include "blocks/sinks/signal_log.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "framework/types.h"

namespace handsim {

double SignalLog::value(int row, int col) const {
  if (row < 0 || row >= rows() || col < 0 || col >= cols())
    throw DiagramError("SignalLog::value(" + std::to_string(row) + ", " + std::to_string(col) +
                       "): the log has " + std::to_string(rows()) + " rows and " +
                       std::to_string(cols()) + " columns");
  return values[static_cast<size_t>(row) * columns.size() + static_cast<size_t>(col)];
}

int SignalLog::ColumnIndex(std::string_view name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  std::string list;
  for (const std::string& c : columns) list += (list.empty() ? "'" : ", '") + c + "'";
  throw DiagramError("SignalLog: no column '" + std::string(name) +
                     "'; the columns are: " + (list.empty() ? "(none)" : list));
}

std::vector<double> SignalLog::Column(std::string_view name) const {
  const size_t col = static_cast<size_t>(ColumnIndex(name));
  std::vector<double> column(times.size());
  for (size_t row = 0; row < times.size(); ++row) column[row] = values[row * columns.size() + col];
  return column;
}

void SignalLog::Reserve(int rows) {
  if (rows < 0)
    throw DiagramError("SignalLog::Reserve: rows must be >= 0, got " + std::to_string(rows));
  times.reserve(static_cast<size_t>(rows));
  values.reserve(static_cast<size_t>(rows) * columns.size());
}

void SignalLog::Clear() {
  times.clear();
  values.clear();
}

namespace {

// A CSV field: quoted (with doubled quotes) only when it holds a separator, quote or newline.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

[[noreturn]] void ThrowFileError(const std::string& what, const std::string& file, int error) {
  throw std::runtime_error("SignalLog::WriteCsv: " + what + " '" + file +
                           "': " + std::strerror(error));
}

}  // namespace

void SignalLog::WriteCsv(const std::string& path) const {
  if (values.size() != times.size() * columns.size())
    throw DiagramError("SignalLog::WriteCsv('" + path + "'): " + std::to_string(values.size()) +
                       " values do not make " + std::to_string(times.size()) + " rows of " +
                       std::to_string(columns.size()) + " columns");
  const std::string temporary = path + ".tmp-" + std::to_string(::getpid());
  std::FILE* file = std::fopen(temporary.c_str(), "w");
  if (file == nullptr) ThrowFileError("cannot create a temporary file for", path, errno);
  errno = 0;  // so that a failed write below reports its own cause

  std::fputs("time", file);
  for (const std::string& c : columns) {
    std::fputc(',', file);
    std::fputs(CsvField(c).c_str(), file);
  }
  std::fputc('\n', file);
  const size_t n = columns.size();
  for (size_t row = 0; row < times.size(); ++row) {
    std::fprintf(file, "%.17g", times[row]);
    for (size_t col = 0; col < n; ++col) std::fprintf(file, ",%.17g", values[row * n + col]);
    std::fputc('\n', file);
  }

  // A full disk shows up in ferror or only when the buffer is flushed by fclose.
  const bool write_failed = std::ferror(file) != 0;
  int error = errno;
  const bool close_failed = std::fclose(file) != 0;
  if (close_failed) error = errno;
  if (write_failed || close_failed) {
    std::remove(temporary.c_str());
    ThrowFileError("cannot write", path, error != 0 ? error : EIO);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    error = errno;
    std::remove(temporary.c_str());
    ThrowFileError("cannot rename the temporary file onto", path, error);
  }
}

}  // namespace handsim
