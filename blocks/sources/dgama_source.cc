#include "blocks/sources/dgama_source.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>

#include "framework/check.h"
#include "framework/csv.h"

namespace handsim {
namespace {

constexpr const char* kWho = "DGamaSource";

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// The CSV fields of `line`, without the spaces around them.
std::vector<std::string> SplitFields(std::string_view line) {
  std::vector<std::string> fields = SplitCsvLine(line);
  for (std::string& field : fields) field = std::string(Trim(field));
  return fields;
}

// The value of `text` if it is a whole finite number (a leading '+' allowed), else false.
bool ParseNumber(std::string_view text, double* value) {
  // std::from_chars takes no leading '+'; a second sign after it is still rejected.
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text.front() == '-') return false;
  }
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

// The shortest text that reads back as `x`.
std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out.empty() ? "(none)" : out;
}

[[noreturn]] void Fail(const std::string& message) {
  throw DiagramError(std::string(kWho) + ": " + message);
}

void CheckNames(const std::vector<std::string>& names, const std::string& where) {
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (names[j].empty()) Fail(where + ": column " + std::to_string(j + 1) + " has no name");
    for (std::size_t i = 0; i < j; ++i)
      if (names[i] == names[j]) Fail(where + ": column name '" + names[j] + "' appears twice");
  }
}

}  // namespace

TimeTable ReadTimeTableCsv(const std::filesystem::path& file, const std::string& time_column) {
  const std::string where = file.string();
  std::ifstream in(file);
  if (!in) Fail("cannot open CSV file '" + where + "'");

  std::string line;
  int line_number = 0;
  std::vector<std::string> header;
  int header_line = 0;
  while (header.empty() && std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // A spreadsheet's byte-order mark would otherwise be part of the first column's name.
    if (line_number == 1) line = std::string(WithoutByteOrderMark(line));
    if (Trim(line).empty()) continue;
    header = SplitFields(line);
    header_line = line_number;
  }
  if (header.empty()) Fail(where + ": the file is empty (no header row)");
  CheckNames(header, where + ":" + std::to_string(header_line));
  const auto time_it = std::find(header.begin(), header.end(), time_column);
  if (time_it == header.end()) {
    Fail(where + ":" + std::to_string(header_line) + ": no time column '" + time_column +
         "'; the columns are: " + JoinNames(header));
  }
  const auto time_index = static_cast<std::size_t>(time_it - header.begin());

  std::vector<double> times;
  std::vector<double> rows;  // row-major, without the time column
  int previous_line = 0;
  std::string previous_time;  // as written, for messages
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) continue;
    const auto fields = SplitFields(line);
    const std::string at = where + ":" + std::to_string(line_number) + ": ";
    if (fields.size() != header.size()) {
      Fail(at + "expected " + std::to_string(header.size()) + " fields (as in the header), found " +
           std::to_string(fields.size()));
    }
    for (std::size_t j = 0; j < fields.size(); ++j) {
      double value = 0;
      if (!ParseNumber(fields[j], &value)) {
        Fail(at + "column '" + header[j] + "': '" + std::string(fields[j]) +
             "' is not a finite number");
      }
      if (j == time_index) {
        if (!times.empty() && value < times.back()) {
          Fail(at + "time column '" + time_column + "' goes backwards: " + std::string(fields[j]) +
               " after " + previous_time + " on line " + std::to_string(previous_line));
        }
        times.push_back(value);
        previous_time = fields[j];
      } else {
        rows.push_back(value);
      }
    }
    previous_line = line_number;
  }
  if (times.empty()) {
    Fail(where + ": no data rows after the header (line " + std::to_string(header_line) + ")");
  }

  TimeTable table;
  const auto samples = static_cast<Eigen::Index>(times.size());
  const auto columns = static_cast<Eigen::Index>(header.size() - 1);
  table.time = Eigen::Map<const Vector>(times.data(), samples);
  table.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          rows.data(), samples, columns);
  for (std::size_t j = 0; j < header.size(); ++j)
    if (j != time_index) table.names.push_back(header[j]);
  return table;
}

DGamaSource::DGamaSource(const TimeTable& table, const std::vector<std::string>& columns,
                         const DGamaSourceOptions& options)
    : interpolation_(options.interpolation), unit_(options.unit) {
  // A table built in memory gets the checks the CSV reader makes line by line.
  const auto samples = table.time.size();
  if (samples == 0) Fail("the table is empty (no sample times)");
  if (table.values.rows() != samples) {
    Fail("the table has " + std::to_string(samples) + " sample times but " +
         std::to_string(table.values.rows()) + " rows of values");
  }
  if (static_cast<std::size_t>(table.values.cols()) != table.names.size()) {
    Fail("the table has " + std::to_string(table.values.cols()) + " columns of values but " +
         std::to_string(table.names.size()) + " column names");
  }
  CheckNames(table.names, "the table");
  for (Eigen::Index k = 0; k < samples; ++k) {
    if (!std::isfinite(table.time[k])) Fail("time[" + std::to_string(k) + "] is not finite");
    if (k > 0 && table.time[k] < table.time[k - 1]) {
      Fail("the time goes backwards: time[" + std::to_string(k) +
           "] = " + FormatNumber(table.time[k]) + " after time[" + std::to_string(k - 1) +
           "] = " + FormatNumber(table.time[k - 1]));
    }
  }
  if (!table.values.allFinite()) Fail("the table holds a value that is not finite");
  Select(table, columns, "the table");
}

DGamaSource::DGamaSource(const std::filesystem::path& csv_file,
                         const std::vector<std::string>& columns, const DGamaSourceOptions& options)
    : interpolation_(options.interpolation), unit_(options.unit) {
  Select(ReadTimeTableCsv(csv_file, options.time_column), columns, csv_file.string());
}

void DGamaSource::Select(const TimeTable& table, const std::vector<std::string>& columns,
                         const std::string& source) {
  std::vector<Eigen::Index> picked;
  if (columns.empty()) {
    for (std::size_t j = 0; j < table.names.size(); ++j)
      picked.push_back(static_cast<Eigen::Index>(j));
  }
  for (const auto& name : columns) {
    const auto it = std::find(table.names.begin(), table.names.end(), name);
    if (it == table.names.end()) {
      Fail("no column '" + name + "' in " + source +
           "; the columns are: " + JoinNames(table.names));
    }
    picked.push_back(static_cast<Eigen::Index>(it - table.names.begin()));
  }
  if (picked.empty()) Fail(source + " has no column to play back besides the time");
  time_.assign(table.time.data(), table.time.data() + table.time.size());
  samples_.resize(static_cast<Eigen::Index>(picked.size()), table.time.size());
  for (std::size_t c = 0; c < picked.size(); ++c) {
    samples_.row(static_cast<Eigen::Index>(c)) = table.values.col(picked[c]).transpose();
    selected_names_.push_back(table.names[static_cast<std::size_t>(picked[c])]);
  }
  DeclareVectorOutputPort("dGama", static_cast<int>(picked.size()), &DGamaSource::CalcOutput,
                          DependsOn::NoInputs());
  // For each distinct sample time: the value just before it (held: the previous row; linear:
  // the line's end, the first row at that time) and from it on (the last row at that time).
  const auto n = static_cast<Eigen::Index>(time_.size());
  for (Eigen::Index first = 0; first < n;) {
    Eigen::Index last = first;
    while (last + 1 < n && time_[last + 1] == time_[first]) ++last;
    const Eigen::Index before =
        interpolation_ == TableInterpolation::kHold ? std::max<Eigen::Index>(first - 1, 0) : first;
    if (samples_.col(before) != samples_.col(last)) jumps_.push_back(time_[first]);
    first = last + 1;
  }
  if (!jumps_.empty()) DeclareDiscontinuityTimes(&DGamaSource::NextDiscontinuityAfter);
}

double DGamaSource::NextDiscontinuityAfter(const Context& /*context*/, double t) const {
  const auto next = std::upper_bound(jumps_.begin(), jumps_.end(), t);
  return next == jumps_.end() ? kInfinity : *next;
}

void DGamaSource::CalcOutput(const Context& context, VectorView y) const {
  const double t = context.get_time();
  // The first sample time > t; the one before it is the last sample <= t.
  const auto after = std::upper_bound(time_.begin(), time_.end(), t);
  if (after == time_.begin()) {
    y = samples_.col(0);
    return;
  }
  const auto k = static_cast<Eigen::Index>(after - time_.begin()) - 1;
  if (after == time_.end() || interpolation_ == TableInterpolation::kHold) {
    y = samples_.col(k);
    return;
  }
  // t_k <= t < t_(k+1), so the interval has a positive length even with repeated times.
  const double w = (t - time_[k]) / (time_[k + 1] - time_[k]);
  y = (1 - w) * samples_.col(k) + w * samples_.col(k + 1);
}

}  // namespace handsim
