// DiscretePidController: a sampled PID controller for controllers that run at a fixed rate. At
// t = k T it samples the error, updates its integral (backward Euler) and filtered derivative
// (backward Euler) and holds the saturated output until the next sample; clamping anti-windup.
#pragma once

#include "blocks/control/pid_controller.h"

namespace handsim {

class DiscretePidController final : public LeafSystem {
 public:
  /// Input "error" (size 1), output "u" (size 1): the held output, which does not depend on the
  /// input directly. Samples at t = k T, k = 0, 1, ... (T = `period` [s] > 0). Parameters "Kp",
  /// "Ki", "Kd", "Tf" [s] (>= 0; 0 gives the plain backward difference), "u_min", "u_max", with
  /// units from `units`; gains.kb must be 0.
  ///
  /// Discrete state (group 0), all 0 at first, so e_(-1) = 0 (as for the continuous filter):
  ///   [0] I_k   integral term [u]          [1] D_k      derivative term [u]
  ///   [2] e_k   the last sampled error [e] [3] u_k      the held output [u]
  /// At sample k, with e_k the sampled error:
  ///   D_k = (Tf D_(k-1) + Kd (e_k - e_(k-1))) / (Tf + T)
  ///     (Kd s/(Tf s + 1) with s replaced by the backward difference (1 - z^-1)/T)
  ///   v0  = Kp e_k + I_(k-1) + D_k      (the output without this sample's integration)
  ///   I_k = I_(k-1) + Ki T e_k          (backward Euler), except that it stays I_(k-1) when
  ///         v0 >= u_max and Ki e_k > 0, or v0 <= u_min and Ki e_k < 0 (clamping: no
  ///         integration while saturated and the error drives further into saturation)
  ///   u_k = sat(Kp e_k + I_k + D_k) to [u_min, u_max].
  DiscretePidController(const PidGains& gains, double period, const PidUnits& units = {});

  double period() const { return period_; }
  static constexpr int kIntegralState = 0;
  static constexpr int kDerivativeState = 1;
  static constexpr int kErrorState = 2;
  static constexpr int kOutputState = 3;
  const internal::PidParameterIndices& parameter_indices() const { return p_; }

 private:
  void Update(const Context& context, DiscreteValues* next) const;
  void CalcOutput(const Context& context, VectorView u) const;

  double period_;
  internal::PidParameterIndices p_;
};

}  // namespace handsim
