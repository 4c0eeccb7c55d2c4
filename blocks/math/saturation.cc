#include "blocks/math/saturation.h"

#include <string>

#include "framework/check.h"

namespace handsim {

Saturation::Saturation(double lower, double upper, int size, std::string unit)
    : scalar_limits_(true) {
  HANDSIM_THROW_UNLESS(size >= 1, *this, "size must be >= 1, not " + std::to_string(size));
  // Written so that NaN fails too.
  HANDSIM_THROW_UNLESS(lower <= upper, *this,
                       "lower must be <= upper, but element 0 has lower = " + FormatNumber(lower) +
                           " and upper = " + FormatNumber(upper));
  lower_ = DeclareNumericParameter("lower", lower, unit, -kInfinity, kInfinity,
                                   "smallest output, for every element");
  upper_ = DeclareNumericParameter("upper", upper, unit, -kInfinity, kInfinity,
                                   "largest output, for every element");
  DeclareVectorInputPort("u", size);
  DeclareVectorOutputPort("y", size, &Saturation::CalcOutput, DependsOn::AllInputs().Sampled());
}

Saturation::Saturation(const Vector& lower, const Vector& upper, std::string unit)
    : scalar_limits_(false) {
  HANDSIM_THROW_UNLESS(lower.size() == upper.size() && lower.size() != 0, *this,
                       "lower and upper must have the same size >= 1, not " +
                           std::to_string(lower.size()) + " and " + std::to_string(upper.size()));
  for (Eigen::Index i = 0; i < lower.size(); ++i)
    // Written so that NaN fails too.
    HANDSIM_THROW_UNLESS(lower[i] <= upper[i], *this,
                         "lower must be <= upper, but element " + std::to_string(i) +
                             " has lower = " + FormatNumber(lower[i]) +
                             " and upper = " + FormatNumber(upper[i]));
  lower_ = DeclareNumericParameter(
      {"lower", lower, unit, -kInfinity, kInfinity, "smallest output, per element"});
  upper_ = DeclareNumericParameter(
      {"upper", upper, unit, -kInfinity, kInfinity, "largest output, per element"});
  const int size = static_cast<int>(lower.size());
  DeclareVectorInputPort("u", size);
  DeclareVectorOutputPort("y", size, &Saturation::CalcOutput, DependsOn::AllInputs().Sampled());
}

void Saturation::CalcOutput(const Context& context, VectorView y) const {
  const ConstVectorView u = EvalVectorInput(context, InputPortIndex{0});
  const ConstVectorView lower = context.get_numeric_parameter(lower_);
  const ConstVectorView upper = context.get_numeric_parameter(upper_);
  // The Context checks each parameter's own range, not that lower <= upper: a run that sets them
  // crossed is a mistake to report, not to clip silently to one of them.
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (!(lower[i] <= upper[i])) {
      throw SimulationError("Saturation '" + path() + "': parameter lower = " +
                            FormatNumber(lower[i]) + " is above upper = " + FormatNumber(upper[i]));
    }
  }
  if (scalar_limits_) {
    y = u.cwiseMax(lower[0]).cwiseMin(upper[0]);
  } else {
    y = u.cwiseMax(lower).cwiseMin(upper);
  }
}

}  // namespace handsim
