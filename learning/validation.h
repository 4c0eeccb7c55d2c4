// Checks on the learners' inputs. Every failure is a std::invalid_argument whose message names the
// learner, the data and what to fix: "<learner>: <data>: <what is wrong>; <what to do>".
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

namespace handsim::learning {

/// Throws std::invalid_argument("<learner>: <data>: <problem>").
[[noreturn]] void ThrowInvalidInput(std::string_view learner, std::string_view data,
                                    const std::string& problem);

/// NaN or Inf anywhere in `values` is an error giving the first bad entry's row and column.
void RequireFinite(const Eigen::Ref<const Eigen::MatrixXd>& values, std::string_view learner,
                   std::string_view data);

/// `samples` (one sample per row) must have `dimension` columns (if dimension >= 0) and at least
/// `minimum_rows` rows; `why` says what the minimum is for.
void RequireSampleCount(const Eigen::Ref<const Eigen::MatrixXd>& samples, Eigen::Index minimum_rows,
                        std::string_view learner, std::string_view data, std::string_view why);

/// A scalar parameter must be finite and inside [min, max]; the message gives its unit and range.
void RequireInRange(double value, double min, double max, std::string_view learner,
                    std::string_view name, std::string_view unit);

}  // namespace handsim::learning
