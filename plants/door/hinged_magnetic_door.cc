#include "plants/door/hinged_magnetic_door.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace handsim {

namespace {

void CheckPositive(double value, double max, const char* name) {
  if (!(value > 0) || !(value <= max))
    throw DiagramError(std::string("HingedMagneticDoor: option '") + name + "' must be in (0, " +
                       std::to_string(max) + "], got " + std::to_string(value));
}

}  // namespace

HingedMagneticDoor::HingedMagneticDoor(const HingedMagneticDoorOptions& o) {
  CheckPositive(o.holding_force, 1000, "holding_force");
  CheckPositive(o.inertia, kInfinity, "inertia");
  CheckPositive(o.handle_radius, kInfinity, "handle_radius");
  CheckPositive(o.magnet_gap_scale, kInfinity, "magnet_gap_scale");
  CheckPositive(o.frame_stiffness, kInfinity, "frame_stiffness");
  if (!(o.hinge_damping >= 0) || !std::isfinite(o.hinge_damping))
    throw DiagramError("HingedMagneticDoor: option 'hinge_damping' must be finite and >= 0");
  if (!(o.try_duration >= 0) || !std::isfinite(o.try_duration))
    throw DiagramError("HingedMagneticDoor: option 'try_duration' must be finite and >= 0");
  holding_ = DeclarePositiveParameter("holding_force", o.holding_force, "N",
                                      "F_door: the magnet's holding force at zero gap", 1000);
  inertia_ = DeclarePositiveParameter("inertia", o.inertia, "kg*m^2", "the leaf about its hinge");
  radius_ = DeclarePositiveParameter("handle_radius", o.handle_radius, "m", "hinge to handle");
  gap_ = DeclarePositiveParameter("magnet_gap_scale", o.magnet_gap_scale, "m",
                                  "the gap over which the magnet's force falls to a quarter");
  frame_ = DeclarePositiveParameter("frame_stiffness", o.frame_stiffness, "N/m",
                                    "the frame's stop the magnet presses the leaf into");
  damping_ = DeclareNumericParameter("hinge_damping", o.hinge_damping, "N*m*s/rad", 0, kInfinity,
                                     "the hinge's viscous friction");
  DeclareVectorInputPort("handle_force", 1);
  DeclareContinuousState(2);
  DeclareVectorOutputPort("handle", 2, &HingedMagneticDoor::CalcHandle, DependsOn::NoInputs());
  DeclareInitializationUnrestrictedUpdateEvent(&HingedMagneticDoor::Shut);
  if (o.try_duration > 0)
    DeclarePeriodicUnrestrictedUpdateEvent(o.try_duration, o.try_duration,
                                           &HingedMagneticDoor::Shut);
}

double HingedMagneticDoor::HandleAcceleration(const Context& context, double x, double v,
                                              double force) const {
  const double f_door = context.get_numeric_parameter_scalar(holding_);
  const double r = context.get_numeric_parameter_scalar(radius_);
  const double m = context.get_numeric_parameter_scalar(inertia_) / (r * r);
  const double g = context.get_numeric_parameter_scalar(gap_);
  const double k_f = context.get_numeric_parameter_scalar(frame_);
  const double b = context.get_numeric_parameter_scalar(damping_) / (r * r);
  const double gap = std::max(x, 0.0);
  const double magnet = f_door / ((1 + gap / g) * (1 + gap / g));
  const double frame = std::max(0.0, -k_f * x - 2 * std::sqrt(k_f * m) * v) * (x < 0 ? 1 : 0);
  return (force - magnet + frame - b * v) / m;
}

void HingedMagneticDoor::DoCalcTimeDerivatives(const Context& context,
                                               VectorView derivatives) const {
  const ConstVectorView x = context.get_continuous_state();
  derivatives[0] = x[1];
  derivatives[1] =
      HandleAcceleration(context, x[0], x[1], EvalVectorInput(context, InputPortIndex(0))[0]);
}

void HingedMagneticDoor::CalcHandle(const Context& context, VectorView y) const {
  y = context.get_continuous_state();
}

void HingedMagneticDoor::Shut(const Context& context, State* state) const {
  VectorView x = state->get_mutable_continuous_state();
  x[0] = -context.get_numeric_parameter_scalar(holding_) /
         context.get_numeric_parameter_scalar(frame_);
  x[1] = 0;
}

}  // namespace handsim
