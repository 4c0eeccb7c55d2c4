#include "blocks/sources/simulated_teacher.h"

#include <cmath>
#include <numbers>
#include <string>

#include "framework/check.h"

namespace handsim {

namespace {

constexpr const char* kBlock = "SimulatedTeacher";

void RequireAll(const Vector& values, double min, double max, bool min_open, const char* name,
                const char* unit) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double v = values[i];
    const bool ok = (min_open ? v > min : v >= min) && v <= max;
    HANDSIM_THROW_UNLESS(ok, kBlock,
                         std::string("parameter '") + name + "'[" + std::to_string(i) +
                             "] = " + FormatNumber(v) + " " + unit + " must be in " +
                             (min_open ? "(" : "[") + FormatNumber(min) + ", " + FormatNumber(max) +
                             "]");
  }
}

}  // namespace

SimulatedTeacher::SimulatedTeacher(const SimulatedTeacherOptions& o)
    : phases_(static_cast<int>(o.frequencies.size())) {
  HANDSIM_THROW_UNLESS(
      phases_ >= 1 && o.durations.size() == phases_ && o.grip_forces.size() == phases_, kBlock,
      "options 'frequencies', 'durations' and 'grip_forces' need one entry per "
      "phase each (>= 1 phase); got " +
          std::to_string(o.frequencies.size()) + ", " + std::to_string(o.durations.size()) + ", " +
          std::to_string(o.grip_forces.size()));
  RequireAll(o.frequencies, 0.0, 100.0, false, "frequencies", "Hz");
  RequireAll(o.durations, 0.0, 1e4, true, "durations", "s");
  RequireAll(o.grip_forces, 0.0, 500.0, false, "grip_forces", "N");
  RequireAll(Vector::Constant(1, o.amplitude), 0.0, 500.0, false, "amplitude", "N");
  RequireAll(o.direction, -1e3, 1e3, false, "direction", "");
  HANDSIM_THROW_UNLESS(o.direction.norm() > 0, kBlock, "parameter 'direction' must not be zero");
  HANDSIM_THROW_UNLESS(o.start_time >= 0 && std::isfinite(o.start_time), kBlock,
                       "parameter 'start_time' must be finite and >= 0 s");
  frequencies_ = DeclareNumericParameter(MakeParameterSpec("frequencies", o.frequencies, "Hz", 0.0,
                                                           100.0, "wiggle frequency per phase"));
  durations_ = DeclareNumericParameter(
      MakeParameterSpec("durations", o.durations, "s", 0.0, 1e4, "length of each phase", true));
  grip_forces_ = DeclareNumericParameter(MakeParameterSpec(
      "grip_forces", o.grip_forces, "N", 0.0, 500.0, "grip (squeeze) force per phase"));
  amplitude_ =
      DeclareNumericParameter("amplitude", o.amplitude, "N", 0.0, 500.0, "wiggle force amplitude");
  direction_ = DeclareNumericParameter(MakeParameterSpec(
      "direction", Vector(o.direction), "1", -1e3, 1e3, "wiggle axis in base axes (normalised)"));
  start_time_ = DeclareNumericParameter("start_time", o.start_time, "s", 0.0, kInfinity,
                                        "when the first phase starts");
  const OutputPort& all =
      DeclareVectorOutputPort("all", 8, &SimulatedTeacher::CalcAll, DependsOn::NoInputs());
  DeclareVectorOutputSlice("wrench", all, 0, 6);
  DeclareVectorOutputSlice("force", all, 0, 3);
  DeclareVectorOutputSlice("grip_force", all, 6, 1);
  DeclareVectorOutputSlice("frequency", all, 7, 1);
  DeclareDiscontinuityTimes(&SimulatedTeacher::NextDiscontinuityAfter);
}

void SimulatedTeacher::CalcAll(const Context& context, VectorView all) const {
  all.setZero();
  const ConstVectorView f = context.get_numeric_parameter(frequencies_);
  const ConstVectorView d = context.get_numeric_parameter(durations_);
  const ConstVectorView direction = context.get_numeric_parameter(direction_);
  const double norm = direction.norm();
  HANDSIM_THROW_UNLESS(norm > 0, *this, "parameter 'direction' must not be zero");
  double t = context.get_time() - context.get_numeric_parameter_scalar(start_time_);
  if (t < 0) return;
  double cycles = 0;  // wiggle cycles done in the phases before this one
  for (int i = 0; i < phases_; ++i) {
    if (t < d[i]) {
      const double force = context.get_numeric_parameter_scalar(amplitude_) *
                           std::sin(2 * std::numbers::pi * (cycles + f[i] * t));
      for (int k = 0; k < 3; ++k) all[k] = force * direction[k] / norm;
      all[6] = context.get_numeric_parameter(grip_forces_)[i];
      all[7] = f[i];
      return;
    }
    t -= d[i];
    cycles += f[i] * d[i];
  }
}

double SimulatedTeacher::NextDiscontinuityAfter(const Context& context, double t) const {
  // The phase boundaries: the grip force and the frequency step there.
  const ConstVectorView d = context.get_numeric_parameter(durations_);
  double boundary = context.get_numeric_parameter_scalar(start_time_);
  for (int i = 0; i <= phases_; ++i) {
    if (boundary > t) return boundary;
    if (i < phases_) boundary += d[i];
  }
  return kInfinity;
}

}  // namespace handsim
