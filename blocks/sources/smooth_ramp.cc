#include "blocks/sources/smooth_ramp.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace handsim {

namespace {
constexpr double kPi = std::numbers::pi;
}

SmoothRamp::SmoothRamp(const SmoothRampOptions& o, std::string unit) {
  if (!(o.duration > 0) || !(o.start_time >= 0))
    throw DiagramError("SmoothRamp: duration must be > 0 s and start_time >= 0 s, got " +
                       std::to_string(o.duration) + " s and " + std::to_string(o.start_time) +
                       " s");
  start_ = DeclareNumericParameter("start", o.start, unit, -kInfinity, kInfinity,
                                   "value before the ramp");
  end_ = DeclareNumericParameter("end", o.end, unit, -kInfinity, kInfinity, "value after the ramp");
  start_time_ = DeclareNumericParameter("start_time", o.start_time, "s", 0, kInfinity,
                                        "when the ramp starts");
  duration_ = DeclarePositiveParameter("duration", o.duration, "s", "how long the ramp lasts");
  DeclareVectorOutputPort("y", 1, &SmoothRamp::CalcValue, DependsOn::NoInputs());
  DeclareVectorOutputPort("y_dot", 1, &SmoothRamp::CalcRate, DependsOn::NoInputs());
  DeclareVectorOutputPort("y_ddot", 1, &SmoothRamp::CalcAcceleration, DependsOn::NoInputs());
}

double SmoothRamp::Tau(const Context& context, bool* inside) const {
  const double tau = (context.get_time() - context.get_numeric_parameter_scalar(start_time_)) /
                     context.get_numeric_parameter_scalar(duration_);
  *inside = tau > 0 && tau < 1;
  return std::clamp(tau, 0.0, 1.0);
}

// Outside the ramp the value is a constant and the derivatives are zero: no trigonometry there
// (a loop that ramps its demand in spends most of its run after the ramp).
void SmoothRamp::CalcValue(const Context& context, VectorView y) const {
  bool inside = false;
  const double tau = Tau(context, &inside);
  const double a = context.get_numeric_parameter_scalar(start_);
  const double b = context.get_numeric_parameter_scalar(end_);
  y[0] = inside ? a + (b - a) * (1 - std::cos(kPi * tau)) / 2 : (tau > 0 ? b : a);
}

void SmoothRamp::CalcRate(const Context& context, VectorView y) const {
  bool inside = false;
  const double tau = Tau(context, &inside);
  if (!inside) {
    y[0] = 0.0;
    return;
  }
  const double span =
      context.get_numeric_parameter_scalar(end_) - context.get_numeric_parameter_scalar(start_);
  const double T = context.get_numeric_parameter_scalar(duration_);
  y[0] = span * kPi / (2 * T) * std::sin(kPi * tau);
}

void SmoothRamp::CalcAcceleration(const Context& context, VectorView y) const {
  bool inside = false;
  const double tau = Tau(context, &inside);
  if (!inside) {
    y[0] = 0.0;
    return;
  }
  const double span =
      context.get_numeric_parameter_scalar(end_) - context.get_numeric_parameter_scalar(start_);
  const double T = context.get_numeric_parameter_scalar(duration_);
  y[0] = span * kPi * kPi / (2 * T * T) * std::cos(kPi * tau);
}

}  // namespace handsim
