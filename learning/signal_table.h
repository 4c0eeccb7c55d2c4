// Reading logged signals for offline fitting: the signals.csv that `handsim run` writes (first
// column "time", then one column per logged signal element, a header of names, RFC 4180 quoting)
// into a matrix of the columns a learner needs, one sample per row.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace handsim::learning {

/// The named columns of a CSV file with a header row (N rows x names.size()). Throws
/// std::invalid_argument naming the file, and for a missing column the columns it has.
Eigen::MatrixXd ReadSignalColumns(const std::string& path, const std::vector<std::string>& names);

}  // namespace handsim::learning
