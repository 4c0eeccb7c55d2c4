#include "blocks/stiffness/stiffness_adaptation.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace handsim {
namespace {

// Discrete state: the steps taken, the tries begun, and the two flags.
enum : int { kCoarse, kFine, kTries, kDone, kSucceeded, kStateSize };

// Settings are compared with the top to this tolerance: the counts' products carry rounding.
double Tolerance(const AdaptationSchedule& s) { return 1e-9 * (1 + std::abs(s.top)); }

bool IsValid(const AdaptationSchedule& s) {
  return s.coarse_step > 0 && s.fine_step > 0 && s.fine_zone >= 0 && s.start <= s.top &&
         std::isfinite(s.start) && std::isfinite(s.top);
}

}  // namespace

AdaptationSchedule AdaptationSchedule::TaskOriented() { return {0, 6, 1, 100, 6}; }
AdaptationSchedule AdaptationSchedule::StepWise() { return {0.5, 0.05, 0.01, 1, 0.05}; }

void ValidateAdaptationSchedule(const AdaptationSchedule& s, const std::string& owner) {
  auto fail = [&](const char* what) { throw DiagramError(owner + ": " + what); };
  if (!(s.coarse_step > 0)) fail("coarse_step must be > 0");
  if (!(s.fine_step > 0)) fail("fine_step must be > 0");
  if (!(s.fine_zone >= 0)) fail("fine_zone must be >= 0");
  if (!(s.start <= s.top)) fail("start must not be above top");
  if (!std::isfinite(s.start) || !std::isfinite(s.top)) fail("start and top must be finite");
}

double AdaptedSetting(const AdaptationSchedule& s, int coarse, int fine) {
  return std::min(s.top, s.start + coarse * s.coarse_step + fine * s.fine_step);
}

bool NextStepIsFine(const AdaptationSchedule& s, double setting) {
  return setting >= s.top - s.fine_zone - Tolerance(s);
}

std::vector<double> AdaptationSequence(const AdaptationSchedule& s) {
  ValidateAdaptationSchedule(s, "AdaptationSequence");
  std::vector<double> settings;
  int coarse = 0, fine = 0;
  for (double x = AdaptedSetting(s, 0, 0);; x = AdaptedSetting(s, coarse, fine)) {
    settings.push_back(x);
    if (x >= s.top - Tolerance(s)) return settings;
    ++(NextStepIsFine(s, x) ? fine : coarse);
  }
}

StiffnessAdaptationSupervisor::StiffnessAdaptationSupervisor(const AdaptationSchedule& schedule,
                                                             double try_duration,
                                                             const std::string& unit) {
  ValidateAdaptationSchedule(schedule, "StiffnessAdaptationSupervisor");
  if (!(try_duration > 0) || !std::isfinite(try_duration))
    throw DiagramError("StiffnessAdaptationSupervisor: try_duration must be > 0 s");
  const double inf = kInfinity;
  start_ =
      DeclareNumericParameter("start", schedule.start, unit, -inf, inf, "the first try's setting");
  coarse_ = DeclareNumericParameter("coarse_step", schedule.coarse_step, unit, 0, inf,
                                    "the rise after a failed try, below the top's zone (> 0)");
  fine_ = DeclareNumericParameter("fine_step", schedule.fine_step, unit, 0, inf,
                                  "the rise after a failed try near the top (> 0)");
  top_ = DeclareNumericParameter("top", schedule.top, unit, -inf, inf,
                                 "the highest setting the hardware allows (>= start)");
  zone_ = DeclareNumericParameter("fine_zone", schedule.fine_zone, unit, 0, inf,
                                  "fine steps once the setting is within this of the top");
  DeclareVectorInputPort("succeeded", 1);
  Vector x0 = Vector::Zero(kStateSize);
  x0[kTries] = 1;
  DeclareDiscreteState(x0);
  const OutputPort& all = DeclareVectorOutputPort(
      "outputs", 4, &StiffnessAdaptationSupervisor::CalcOutputs, DependsOn::NoInputs().Sampled());
  DeclareVectorOutputSlice("setting", all, 0, 1);
  DeclareVectorOutputSlice("tries", all, 1, 1);
  DeclareVectorOutputSlice("done", all, 2, 1);
  DeclareVectorOutputSlice("succeeded", all, 3, 1);
  DeclarePeriodicDiscreteUpdateEvent(try_duration, try_duration,
                                     &StiffnessAdaptationSupervisor::EndOfTry);
}

AdaptationSchedule StiffnessAdaptationSupervisor::Schedule(const Context& context) const {
  AdaptationSchedule s;
  s.start = context.get_numeric_parameter_scalar(start_);
  s.coarse_step = context.get_numeric_parameter_scalar(coarse_);
  s.fine_step = context.get_numeric_parameter_scalar(fine_);
  s.top = context.get_numeric_parameter_scalar(top_);
  s.fine_zone = context.get_numeric_parameter_scalar(zone_);
  return s;
}

void StiffnessAdaptationSupervisor::EndOfTry(const Context& context, DiscreteValues* next) const {
  const ConstVectorView x = context.get_discrete_state();
  VectorView n = next->get_mutable_vector();
  n = x;
  if (x[kDone] != 0) return;
  const AdaptationSchedule s = Schedule(context);
  if (EvalVectorInput(context, InputPortIndex(0))[0] >= 0.5) {
    n[kDone] = n[kSucceeded] = 1;
    return;
  }
  const double setting =
      AdaptedSetting(s, static_cast<int>(x[kCoarse]), static_cast<int>(x[kFine]));
  if (setting >= s.top - Tolerance(s)) {
    n[kDone] = 1;  // the top failed too: the hardware cannot do the task
    return;
  }
  n[NextStepIsFine(s, setting) ? kFine : kCoarse] += 1;
  n[kTries] += 1;
}

void StiffnessAdaptationSupervisor::CalcOutputs(const Context& context, VectorView y) const {
  const ConstVectorView x = context.get_discrete_state();
  const AdaptationSchedule s = Schedule(context);
  // Parameters set per run: checked here, the message built only when one is wrong.
  if (!IsValid(s)) ValidateAdaptationSchedule(s, "StiffnessAdaptationSupervisor '" + name() + "'");
  y[0] = AdaptedSetting(s, static_cast<int>(x[kCoarse]), static_cast<int>(x[kFine]));
  y[1] = x[kTries];
  y[2] = x[kDone];
  y[3] = x[kSucceeded];
}

}  // namespace handsim
