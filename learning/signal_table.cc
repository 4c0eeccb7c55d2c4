#include "learning/signal_table.h"

#include <cstdlib>
#include <fstream>

#include "framework/csv.h"
#include "learning/validation.h"

namespace handsim::learning {

Eigen::MatrixXd ReadSignalColumns(const std::string& path, const std::vector<std::string>& names) {
  const std::string learner = "ReadSignalColumns";
  std::ifstream in(path);
  if (!in) ThrowInvalidInput(learner, path, "cannot open the file");
  std::string line;
  if (!std::getline(in, line)) ThrowInvalidInput(learner, path, "is empty (no header row)");
  const std::vector<std::string> header = SplitCsvLine(WithoutByteOrderMark(line));
  std::vector<std::size_t> columns;
  for (const std::string& name : names) {
    std::size_t found = header.size();
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (header[c] == name) found = c;
    }
    if (found == header.size()) {
      std::string available;
      for (const std::string& h : header) available += (available.empty() ? "" : ", ") + h;
      ThrowInvalidInput(learner, path, "has no column \"" + name + "\"; it has: " + available);
    }
    columns.push_back(found);
  }
  std::vector<double> values;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> fields = SplitCsvLine(line);
    if (fields.size() != header.size()) {
      ThrowInvalidInput(learner, path,
                        "row " + std::to_string(rows + 2) + " has " +
                            std::to_string(fields.size()) + " fields; the header has " +
                            std::to_string(header.size()));
    }
    for (std::size_t c : columns) {
      char* end = nullptr;
      const double value = std::strtod(fields[c].c_str(), &end);
      if (end == fields[c].c_str() || *end != '\0') {
        ThrowInvalidInput(learner, path,
                          "row " + std::to_string(rows + 2) + ", column \"" + header[c] + "\": \"" +
                              fields[c] + "\" is not a number");
      }
      values.push_back(value);
    }
    ++rows;
  }
  Eigen::MatrixXd table(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(names.size()));
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      table(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          values[r * names.size() + c];
    }
  }
  return table;
}

}  // namespace handsim::learning
