#include "blocks/sources/smooth_ramp.h"

#include <cmath>
#include <numbers>

#include "framework/check.h"

namespace handsim {

namespace {
constexpr double kPi = std::numbers::pi;
}

SmoothRamp::SmoothRamp(const SmoothRampOptions& o, std::string unit) {
  HANDSIM_THROW_UNLESS(o.duration > 0 && o.start_time >= 0, *this,
                       "duration must be > 0 s and start_time >= 0 s, got " +
                           FormatNumber(o.duration) + " s and " + FormatNumber(o.start_time) +
                           " s");
  start_ = DeclareNumericParameter("start", o.start, unit, -kInfinity, kInfinity,
                                   "value before the ramp");
  end_ = DeclareNumericParameter("end", o.end, unit, -kInfinity, kInfinity, "value after the ramp");
  start_time_ = DeclareNumericParameter("start_time", o.start_time, "s", 0, kInfinity,
                                        "when the ramp starts");
  duration_ = DeclarePositiveParameter("duration", o.duration, "s", "how long the ramp lasts");
  const OutputPort& trajectory =
      DeclareVectorOutputPort("trajectory", 3, &SmoothRamp::CalcTrajectory, DependsOn::NoInputs());
  DeclareVectorOutputSlice("y", trajectory, 0, 1);
  DeclareVectorOutputSlice("y_dot", trajectory, 1, 1);
  DeclareVectorOutputSlice("y_ddot", trajectory, 2, 1);
}

// Outside the ramp the value is a constant and the derivatives are zero: no trigonometry there
// (a loop that ramps its demand in spends most of its run after the ramp).
void SmoothRamp::CalcTrajectory(const Context& context, VectorView y) const {
  const double a = context.get_numeric_parameter_scalar(start_);
  const double b = context.get_numeric_parameter_scalar(end_);
  const double T = context.get_numeric_parameter_scalar(duration_);
  const double tau = (context.get_time() - context.get_numeric_parameter_scalar(start_time_)) / T;
  if (!(tau > 0 && tau < 1)) {
    y[0] = tau > 0 ? b : a;
    y[1] = 0.0;
    y[2] = 0.0;
    return;
  }
  const double span = b - a;
  const double c = std::cos(kPi * tau);
  y[0] = a + span * (1 - c) / 2;
  y[1] = span * kPi / (2 * T) * std::sin(kPi * tau);
  y[2] = span * kPi * kPi / (2 * T * T) * c;
}

}  // namespace handsim
