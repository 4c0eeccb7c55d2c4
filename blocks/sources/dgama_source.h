// DGamaSource: the "dGama" block of paper 000 (section 3.1, 4): plays a table of motor-torque
// variations dGama, made beforehand by the test-data generator ("Strateg"), back against time, as
// Simulink's From Workspace block does. The table comes from memory or from a CSV file with a
// header row of column names; the output is the chosen columns, interpolated linearly or held.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

enum class TableInterpolation {
  /// Straight lines between samples.
  kLinear,
  /// Zero-order hold: the row of the last sample time <= t.
  kHold,
};

/// Columns of samples against time, in memory.
struct TimeTable {
  /// Sample times [s], finite and non-decreasing. A time given twice is a jump: the later row
  /// applies from that time on (in both interpolation modes).
  Vector time;
  Matrix values;                   ///< time.size() rows, one column per name; finite
  std::vector<std::string> names;  ///< column names, distinct and not empty
};

/// Reads a CSV file: the first non-blank line is a header of comma-separated column names, one of
/// which is `time_column`; every further non-blank line holds one number per column (blank lines
/// are skipped, fields are trimmed of spaces and tabs, CRLF line ends are accepted, quotes are not
/// supported). Returns the other columns against the time column. Throws DiagramError naming the
/// file (and the line, column and text where it applies) for a missing file, an empty table, a
/// ragged row, a field that is not a finite number, a time that goes backwards, a missing or
/// repeated column name.
TimeTable ReadTimeTableCsv(const std::filesystem::path& file, const std::string& time_column = "t");

struct DGamaSourceOptions {
  TableInterpolation interpolation = TableInterpolation::kLinear;
  std::string unit = "N*m";       ///< of the output, for listings
  std::string time_column = "t";  ///< the CSV file's time column (CSV constructor only)
};

/// Output "dGama" (number of selected columns) [options.unit]: the selected columns at the
/// context's time. Before the first sample the first row is held, after the last the last row
/// (the table's end values, not an extrapolation). Evaluation is a binary search, O(log samples),
/// on immutable data: no state, no allocation, any context and thread. The block has no
/// parameters: the table is part of its structure. The times where the output jumps are declared
/// as discontinuities, so the integrator stops and restarts there.
class DGamaSource final : public LeafSystem {
 public:
  /// Selects `columns` of `table` by name, in that order; empty selects all of them. Throws
  /// DiagramError for an inconsistent table or a missing column (listing the available ones).
  explicit DGamaSource(const TimeTable& table, const std::vector<std::string>& columns = {},
                       const DGamaSourceOptions& options = {});
  /// Reads `csv_file` with ReadTimeTableCsv(csv_file, options.time_column), then selects as
  /// above; empty `columns` selects every column but the time.
  explicit DGamaSource(const std::filesystem::path& csv_file,
                       const std::vector<std::string>& columns = {},
                       const DGamaSourceOptions& options = {});

  const std::vector<std::string>& column_names() const { return selected_names_; }
  int num_samples() const { return static_cast<int>(time_.size()); }
  TableInterpolation interpolation() const { return interpolation_; }
  const std::string& unit() const { return unit_; }

 private:
  void Select(const TimeTable& table, const std::vector<std::string>& columns,
              const std::string& source);
  void CalcOutput(const Context& context, VectorView y) const;
  double NextDiscontinuityAfter(const Context& context, double t) const;

  TableInterpolation interpolation_;
  std::string unit_;
  std::vector<std::string> selected_names_;
  std::vector<double> time_;
  Matrix samples_;  ///< selected columns x samples: sample k is column k, contiguous
  /// Sample times where the selected output jumps (sorted): every change of row when held, a
  /// repeated time with different rows when linear. Declared as discontinuity times.
  std::vector<double> jumps_;
};

}  // namespace handsim
