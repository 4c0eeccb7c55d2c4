#include "blocks/sources/proximity_grip.h"

#include <cmath>
#include <numbers>

#include "framework/check.h"

namespace handsim {

ProximityGrip::ProximityGrip(const ProximityGripOptions& o) {
  HANDSIM_THROW_UNLESS(o.max_force >= 0 && o.max_force <= 500, *this,
                       "max_force must be in [0, 500] N, not " + FormatNumber(o.max_force));
  HANDSIM_THROW_UNLESS(
      o.full_distance >= 0 && o.full_distance < o.start_distance && o.start_distance <= 10, *this,
      "need 0 <= full_distance < start_distance <= 10 m, got " + FormatNumber(o.full_distance) +
          " and " + FormatNumber(o.start_distance) + " m");
  max_force_ = DeclareNumericParameter("max_force", o.max_force, "N", 0.0, 500.0,
                                       "the teacher's grip force close to the target");
  start_distance_ = DeclareNumericParameter("start_distance", o.start_distance, "m", 0.0, 10.0,
                                            "distance at which the hand starts to close");
  full_distance_ = DeclareNumericParameter("full_distance", o.full_distance, "m", 0.0, 10.0,
                                           "distance from which the grip is max_force");
  position_ = DeclareVectorInputPort("position", 3).index();
  target_ = DeclareVectorInputPort("target", 3).index();
  DeclareVectorOutputPort("grip_force", 1, &ProximityGrip::CalcGrip, DependsOn::AllInputs());
}

void ProximityGrip::CalcGrip(const Context& context, VectorView grip) const {
  const ConstVectorView p = EvalVectorInput(context, position_);
  const ConstVectorView x = EvalVectorInput(context, target_);
  const double start = context.get_numeric_parameter_scalar(start_distance_);
  const double full = context.get_numeric_parameter_scalar(full_distance_);
  HANDSIM_THROW_UNLESS(full < start, *this,
                       "full_distance (" + FormatNumber(full) +
                           " m) must be below start_distance (" + FormatNumber(start) + " m)");
  const double d = std::sqrt((p[0] - x[0]) * (p[0] - x[0]) + (p[1] - x[1]) * (p[1] - x[1]) +
                             (p[2] - x[2]) * (p[2] - x[2]));
  const double f = context.get_numeric_parameter_scalar(max_force_);
  if (d <= full) {
    grip[0] = f;
  } else if (d >= start) {
    grip[0] = 0;
  } else {
    grip[0] = f * (1 + std::cos(std::numbers::pi * (d - full) / (start - full))) / 2;
  }
}

}  // namespace handsim
