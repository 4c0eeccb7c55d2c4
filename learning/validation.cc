#include "learning/validation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace handsim::learning {

void ThrowInvalidInput(std::string_view learner, std::string_view data,
                       const std::string& problem) {
  std::string message(learner);
  message += ": ";
  message += data;
  message += ": ";
  message += problem;
  throw std::invalid_argument(message);
}

void RequireFinite(const Eigen::Ref<const Eigen::MatrixXd>& values, std::string_view learner,
                   std::string_view data) {
  for (Eigen::Index j = 0; j < values.cols(); ++j) {
    for (Eigen::Index i = 0; i < values.rows(); ++i) {
      if (!std::isfinite(values(i, j))) {
        std::ostringstream problem;
        problem << "entry (row " << i << ", column " << j << ") is " << values(i, j)
                << "; remove or interpolate non-finite samples before fitting";
        ThrowInvalidInput(learner, data, problem.str());
      }
    }
  }
}

void RequireSampleCount(const Eigen::Ref<const Eigen::MatrixXd>& samples, Eigen::Index minimum_rows,
                        std::string_view learner, std::string_view data, std::string_view why) {
  if (samples.rows() < minimum_rows) {
    std::ostringstream problem;
    problem << samples.rows() << " samples (rows) of dimension " << samples.cols() << "; need at least "
            << minimum_rows << " (" << why << "): record more samples";
    ThrowInvalidInput(learner, data, problem.str());
  }
}

void RequireInRange(double value, double min, double max, std::string_view learner,
                    std::string_view name, std::string_view unit) {
  if (!(value >= min && value <= max)) {  // also false for NaN
    std::ostringstream problem;
    problem << "value " << value << " [" << unit << "] is outside its valid range [" << min << ", "
            << max << "]";
    ThrowInvalidInput(learner, name, problem.str());
  }
}

}  // namespace handsim::learning
