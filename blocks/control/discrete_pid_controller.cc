#include "blocks/control/discrete_pid_controller.h"

#include <cmath>
#include <string>
#include <utility>

#include "framework/check.h"

namespace handsim {

DiscretePidController::DiscretePidController(const PidGains& gains, double period,
                                             const PidUnits& units)
    : period_(period) {
  HANDSIM_THROW_UNLESS(period > 0 && std::isfinite(period), *this,
                       "the sample period must be > 0 s and finite, not " + FormatNumber(period));
  internal::CheckPidGains(*this, gains, /*discrete=*/true);
  std::vector<ParameterSpec> specs = internal::PidParameterSpecs(gains, units, true);
  p_.kp = DeclareNumericParameter(std::move(specs[0]));
  p_.ki = DeclareNumericParameter(std::move(specs[1]));
  p_.kd = DeclareNumericParameter(std::move(specs[2]));
  p_.tf = DeclareNumericParameter(std::move(specs[3]));
  p_.u_min = DeclareNumericParameter(std::move(specs[4]));
  p_.u_max = DeclareNumericParameter(std::move(specs[5]));
  DeclareVectorInputPort("error", 1);
  DeclareDiscreteState(4);
  DeclareVectorOutputPort("u", 1, &DiscretePidController::CalcOutput,
                          DependsOn::NoInputs().Sampled());
  DeclarePeriodicDiscreteUpdateEvent(period, 0.0, &DiscretePidController::Update);
}

void DiscretePidController::Update(const Context& context, DiscreteValues* next) const {
  const double kp = context.get_numeric_parameter_scalar(p_.kp);
  const double ki = context.get_numeric_parameter_scalar(p_.ki);
  const double kd = context.get_numeric_parameter_scalar(p_.kd);
  const double tf = context.get_numeric_parameter_scalar(p_.tf);
  const double u_min = context.get_numeric_parameter_scalar(p_.u_min);
  const double u_max = context.get_numeric_parameter_scalar(p_.u_max);
  const double T = period_;

  const ConstVectorView s = context.get_discrete_state();
  const double error = EvalVectorInput(context, InputPortIndex{0})[0];
  const double derivative = (tf * s[kDerivativeState] + kd * (error - s[kErrorState])) / (tf + T);
  const double increment = ki * T * error;
  const double v0 = kp * error + s[kIntegralState] + derivative;
  const bool clamped = (v0 >= u_max && increment > 0) || (v0 <= u_min && increment < 0);
  const double integral = clamped ? s[kIntegralState] : s[kIntegralState] + increment;

  VectorView n = next->get_mutable_vector();
  n[kIntegralState] = integral;
  n[kDerivativeState] = derivative;
  n[kErrorState] = error;
  n[kOutputState] = internal::Saturate(kp * error + integral + derivative, u_min, u_max);
}

void DiscretePidController::CalcOutput(const Context& context, VectorView u) const {
  u[0] = context.get_discrete_state()[kOutputState];
}

}  // namespace handsim
