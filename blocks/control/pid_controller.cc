#include "blocks/control/pid_controller.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "framework/check.h"

namespace handsim {

namespace internal {

namespace {

bool IsCompound(const std::string& unit) { return unit.find_first_of("*/") != std::string::npos; }

// "a*b", leaving out factors of "1"; a quotient on the left is parenthesised.
std::string Times(const std::string& a, const std::string& b) {
  if (a == "1") return b;
  if (b == "1") return a;
  return (a.find('/') != std::string::npos ? "(" + a + ")" : a) + "*" + b;
}

// "a/b" with "1" denominators left out and compound operands parenthesised.
std::string Per(const std::string& a, const std::string& b) {
  if (b == "1") return a;
  const std::string den = IsCompound(b) ? "(" + b + ")" : b;
  if (a == "1") return "1/" + den;
  return (a.find('/') != std::string::npos ? "(" + a + ")" : a) + "/" + den;
}

}  // namespace

void CheckPidGains(const System& block, const PidGains& g, bool discrete) {
  const auto not_allowed = [](const char* field, double value, const std::string& allowed) {
    return std::string("gains.") + field + " = " + FormatNumber(value) +
           " is not allowed; it must be " + allowed;
  };
  HANDSIM_THROW_UNLESS(std::isfinite(g.kp), block, not_allowed("kp", g.kp, "finite"));
  HANDSIM_THROW_UNLESS(std::isfinite(g.ki), block, not_allowed("ki", g.ki, "finite"));
  HANDSIM_THROW_UNLESS(std::isfinite(g.kd), block, not_allowed("kd", g.kd, "finite"));
  if (discrete) {
    HANDSIM_THROW_UNLESS(g.tf >= 0 && std::isfinite(g.tf), block,
                         not_allowed("tf", g.tf, ">= 0 s and finite"));
    HANDSIM_THROW_UNLESS(
        g.kb == 0, block,
        not_allowed("kb", g.kb,
                    "0: the discrete controller uses clamping anti-windup, not back-calculation"));
  } else {
    HANDSIM_THROW_UNLESS(g.tf > 0 && std::isfinite(g.tf), block,
                         not_allowed("tf", g.tf, "> 0 s and finite"));
    HANDSIM_THROW_UNLESS(g.kb >= 0 && std::isfinite(g.kb), block,
                         not_allowed("kb", g.kb, ">= 0 1/s and finite"));
  }
  HANDSIM_THROW_UNLESS(!std::isnan(g.u_min) && g.u_min != kInfinity, block,
                       not_allowed("u_min", g.u_min, "a number below +inf"));
  HANDSIM_THROW_UNLESS(!std::isnan(g.u_max) && g.u_max != -kInfinity, block,
                       not_allowed("u_max", g.u_max, "a number above -inf"));
  HANDSIM_THROW_UNLESS(g.u_min <= g.u_max, block,
                       not_allowed("u_min", g.u_min, "<= u_max = " + FormatNumber(g.u_max)));
}

std::vector<ParameterSpec> PidParameterSpecs(const PidGains& g, const PidUnits& units,
                                             bool discrete) {
  const std::string& e = units.error;
  const std::string& u = units.output;
  auto scalar = [](double v) { return Matrix::Constant(1, 1, v); };
  std::vector<ParameterSpec> specs{
      {"Kp", scalar(g.kp), Per(u, e), -kInfinity, kInfinity, "proportional gain"},
      {"Ki", scalar(g.ki), Per(u, Times(e, "s")), -kInfinity, kInfinity, "integral gain"},
      {"Kd", scalar(g.kd), Per(Times(u, "s"), e), -kInfinity, kInfinity, "derivative gain"},
      {"Tf", scalar(g.tf), "s", 0.0, kInfinity,
       "time constant of the derivative filter Kd s/(Tf s + 1)",
       /*min_exclusive=*/!discrete},  // the continuous filter needs Tf > 0
      {"u_min", scalar(g.u_min), u, -kInfinity, kInfinity, "lower output limit"},
      {"u_max", scalar(g.u_max), u, -kInfinity, kInfinity, "upper output limit"},
  };
  if (!discrete)
    specs.push_back({"Kb", scalar(g.kb), "1/s", 0.0, kInfinity,
                     "back-calculation anti-windup gain; 0 disables anti-windup"});
  return specs;
}

}  // namespace internal

PidController::PidController(const PidGains& gains, const PidUnits& units) {
  internal::CheckPidGains(*this, gains, /*discrete=*/false);
  std::vector<ParameterSpec> specs = internal::PidParameterSpecs(gains, units, false);
  p_.kp = DeclareNumericParameter(std::move(specs[0]));
  p_.ki = DeclareNumericParameter(std::move(specs[1]));
  p_.kd = DeclareNumericParameter(std::move(specs[2]));
  p_.tf = DeclareNumericParameter(std::move(specs[3]));
  p_.u_min = DeclareNumericParameter(std::move(specs[4]));
  p_.u_max = DeclareNumericParameter(std::move(specs[5]));
  p_.kb = DeclareNumericParameter(std::move(specs[6]));
  DeclareVectorInputPort("error", 1);
  DeclareContinuousState(2);
  DeclareVectorOutputPort("u", 1, &PidController::CalcOutput, DependsOn::AllInputs());
}

double PidController::Unsaturated(const Context& context, double error) const {
  const ConstVectorView x = context.get_continuous_state();
  const double derivative = context.get_numeric_parameter_scalar(p_.kd) *
                            (error - x[kFilterState]) / context.get_numeric_parameter_scalar(p_.tf);
  return context.get_numeric_parameter_scalar(p_.kp) * error + x[kIntegralState] + derivative;
}

double PidController::Saturated(const Context& context, double v) const {
  return internal::Saturate(v, context.get_numeric_parameter_scalar(p_.u_min),
                            context.get_numeric_parameter_scalar(p_.u_max));
}

void PidController::CalcOutput(const Context& context, VectorView u) const {
  u[0] = Saturated(context, Unsaturated(context, EvalVectorInput(context, InputPortIndex{0})[0]));
}

void PidController::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  const double error = EvalVectorInput(context, InputPortIndex{0})[0];
  const double v = Unsaturated(context, error);
  const double u = Saturated(context, v);
  const ConstVectorView x = context.get_continuous_state();
  derivatives[kIntegralState] = context.get_numeric_parameter_scalar(p_.ki) * error +
                                context.get_numeric_parameter_scalar(p_.kb) * (u - v);
  derivatives[kFilterState] =
      (error - x[kFilterState]) / context.get_numeric_parameter_scalar(p_.tf);
}

}  // namespace handsim
