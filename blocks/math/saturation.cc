#include "blocks/math/saturation.h"

#include <sstream>

namespace handsim {
namespace {

void CheckLimits(const Vector& lower, const Vector& upper) {
  if (lower.size() != upper.size() || lower.size() == 0) {
    std::ostringstream msg;
    msg << "Saturation: lower and upper must have the same size >= 1, not " << lower.size()
        << " and " << upper.size();
    throw DiagramError(msg.str());
  }
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    // Written so that NaN fails too.
    if (!(lower[i] <= upper[i])) {
      std::ostringstream msg;
      msg << "Saturation: lower must be <= upper, but element " << i << " has lower = " << lower[i]
          << " and upper = " << upper[i];
      throw DiagramError(msg.str());
    }
  }
}

}  // namespace

Saturation::Saturation(double lower, double upper, int size, std::string unit)
    : scalar_limits_(true) {
  if (size < 1) {
    throw DiagramError("Saturation: size must be >= 1, not " + std::to_string(size));
  }
  CheckLimits(Vector::Constant(1, lower), Vector::Constant(1, upper));
  lower_ = DeclareNumericParameter("lower", lower, unit, -kInfinity, kInfinity,
                                   "smallest output, for every element");
  upper_ = DeclareNumericParameter("upper", upper, unit, -kInfinity, kInfinity,
                                   "largest output, for every element");
  DeclareVectorInputPort("u", size);
  DeclareVectorOutputPort("y", size, &Saturation::CalcOutput, DependsOn::AllInputs().Sampled());
}

Saturation::Saturation(const Vector& lower, const Vector& upper, std::string unit)
    : scalar_limits_(false) {
  CheckLimits(lower, upper);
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
      std::ostringstream msg;
      msg << "Saturation '" << path() << "': parameter lower = " << lower[i]
          << " is above upper = " << upper[i];
      throw SimulationError(msg.str());
    }
  }
  if (scalar_limits_) {
    y = u.cwiseMax(lower[0]).cwiseMin(upper[0]);
  } else {
    y = u.cwiseMax(lower).cwiseMin(upper);
  }
}

}  // namespace handsim
