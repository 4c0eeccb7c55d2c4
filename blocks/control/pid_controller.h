// PidController: a continuous PID controller u = sat(Kp e + Ki int(e) + Kd s/(Tf s + 1) e) with
// output limits and back-calculation anti-windup. The error e = r - y is formed outside the
// block, so set-point weighting or derivative-on-measurement stay a diagram choice.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

/// Gains and limits of PidController and DiscretePidController. Units follow PidUnits: with error
/// unit [e] and output unit [u], kp is [u]/[e], ki [u]/([e]*s), kd [u]*s/[e].
struct PidGains {
  double kp = 0;
  double ki = 0;
  double kd = 0;
  /// Time constant of the derivative filter Kd s/(Tf s + 1) [s]: > 0 for PidController (also
  /// when kd = 0, as the filter state is always integrated), >= 0 for DiscretePidController.
  double tf = 0.01;
  double u_min = -kInfinity;  ///< lower output limit [u]
  double u_max = kInfinity;   ///< upper output limit [u]
  /// Back-calculation gain [1/s] of PidController; 0 disables anti-windup. DiscretePidController
  /// uses clamping instead and requires kb = 0.
  double kb = 0;
};

/// The SI units of the error input and of the output, from which the gains' units are formed.
struct PidUnits {
  std::string error = "1";
  std::string output = "1";
};

namespace internal {
/// Indices of the parameters of the PID blocks (kb is invalid for DiscretePidController).
struct PidParameterIndices {
  ParameterIndex kp, ki, kd, tf, u_min, u_max, kb;
};
/// Checks `gains` for `block` (a PidController or DiscretePidController, usually *this in its
/// constructor); throws DiagramError naming the block and the offending field.
void CheckPidGains(const System& block, const PidGains& gains, bool discrete);
/// The parameter specs (Kp, Ki, Kd, Tf, u_min, u_max, and Kb unless discrete), in that order.
std::vector<ParameterSpec> PidParameterSpecs(const PidGains& gains, const PidUnits& units,
                                             bool discrete);
inline double Saturate(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }
}  // namespace internal

class PidController final : public LeafSystem {
 public:
  /// Input "error" (size 1), output "u" (size 1, depends on the error directly). Parameters
  /// "Kp", "Ki", "Kd", "Tf" [s], "u_min", "u_max" and "Kb" [1/s], with units from `units`.
  ///
  /// Continuous state: x[0] is the integral term I [u], x[1] the derivative filter state (the
  /// error lagged by Tf) [e], both starting at 0. With v = Kp e + I + Kd (e - x[1])/Tf and
  /// u = sat(v) to [u_min, u_max] (u_max wins if a parameter change makes u_min > u_max):
  ///   I' = Ki e + Kb (u - v),   x[1]' = (e - x[1])/Tf.
  /// The back-calculation term Kb (u - v) is zero while unsaturated and pulls I back while
  /// saturated, so the integral does not wind up.
  explicit PidController(const PidGains& gains, const PidUnits& units = {});

  static constexpr int kIntegralState = 0;
  static constexpr int kFilterState = 1;
  const internal::PidParameterIndices& parameter_indices() const { return p_; }

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  double Unsaturated(const Context& context, double error) const;
  double Saturated(const Context& context, double v) const;
  void CalcOutput(const Context& context, VectorView u) const;

  internal::PidParameterIndices p_;
};

}  // namespace handsim
