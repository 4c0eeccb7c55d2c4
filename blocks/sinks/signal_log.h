// SignalLog: a time series of named columns, the data a Logger records. Kept as two flat arrays
// (times, and row-major values) so that appending a row is a push_back, and written to CSV
// atomically so that a crashed or failed run never leaves a half-written file behind.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace handsim {

struct SignalLog {
  std::vector<std::string> columns;  ///< not including "time"
  std::vector<double> times;
  std::vector<double> values;  ///< row-major: columns.size() values per time

  int rows() const { return static_cast<int>(times.size()); }
  int cols() const { return static_cast<int>(columns.size()); }
  /// The value of column `col` at row `row`; throws DiagramError when either is out of range.
  double value(int row, int col) const;
  /// Index of the column called `name`; throws DiagramError listing the columns.
  int ColumnIndex(std::string_view name) const;
  /// A copy of the column called `name`, one value per row.
  std::vector<double> Column(std::string_view name) const;
  /// Preallocates room for `rows` rows so that appending them allocates nothing.
  void Reserve(int rows);
  /// Removes every row, keeping the columns and the allocated capacity.
  void Clear();

  /// Writes "time,<columns...>" then one line per row with %.17g (which round-trips doubles) to
  /// `path`, atomically: the text goes to path + ".tmp-<pid>", which is renamed onto `path`
  /// only once it is complete. On failure throws std::runtime_error naming the file and the
  /// errno text, and leaves nothing at `path` (nor the temporary file).
  void WriteCsv(const std::string& path) const;
};

}  // namespace handsim
