// VirtualReferenceModel: the virtual mass-spring-damper demand of ISMC compliant grasping
// (paper 003, eq 19): the sensed contact force f_s moves the virtual demand r_r away from the
// desired task coordinate r_d; the finger's task controller then tracks r_r.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

/// The gains of eq 19 in SI units (f_s in N).
struct ReferenceModelGains {
  double K_s = 8;    ///< damping coefficient [1/s] (= 2 zeta omega_n = c_v / m_v)
  double K_i = 18;   ///< stiffness coefficient [1/s^2] (= omega_n^2 = k_v / m_v)
  double G_f = 0.5;  ///< force input gain [m/(N*s^2)] (= 1 / m_v)
};

/// The equivalent virtual mass-spring-damper of eq 22-23 (SI, f_s in N).
struct VirtualMassSpringDamper {
  double m_v = 1;  ///< virtual mass [kg]
  double c_v = 0;  ///< virtual damping [N*s/m]
  double k_v = 0;  ///< virtual stiffness [N/m]
};

class VirtualReferenceModel final : public LeafSystem {
 public:
  /// The tactile sensor of the paper: 4.33 N per V (errata of paper 003).
  static constexpr double kPaperSensorNewtonsPerVolt = 4.33;

  /// Inputs: "r_d" [m] (size 1), "f_s" [N] (size 1), and, when `demand_derivative_inputs`,
  /// "r_d_dot" [m/s] and "r_d_ddot" [m/s^2] (otherwise r_d is taken as piecewise constant:
  /// its derivatives are 0 in eq 19). Outputs "r_r" [m] and "r_r_dot" [m/s]: the state, so they
  /// do not depend on the inputs directly. Parameters "K_s" [1/s] (> 0), "K_i" [1/s^2] (> 0),
  /// "G_f" [m/(N*s^2)] (>= 0). Continuous state [r_r, r_r_dot] starts at
  /// (`initial_r_r`, `initial_r_r_dot`); the paper starts it at the measured (r, r_dot).
  ///
  /// Dynamics (eq 19): r_r'' = -K_s r_r' - K_i r_r + G_f f_s + K_s r_d' + K_i r_d + r_d'', so that
  /// R_e = r_r - r_d obeys R_e'' + K_s R_e' + K_i R_e = G_f f_s.
  /// Sign convention: r is the radial coordinate measured from the object's axis (or centre)
  /// outwards, and f_s >= 0 is the magnitude of the compressive contact force the pad senses.
  /// Then G_f > 0 and f_s > 0 drive r_r outwards (r_r > r_d): the fingertip yields out of the
  /// object, as the errata require.
  ///
  /// With `G_f_input`, G_f comes from a last input port "G_f" [m/(N*s^2)] (the GfTuner's output,
  /// or a Constant shared with the ISMC controller), and the block has no parameter G_f: a value
  /// taken from an input is not also a parameter that would do nothing.
  ///
  /// Outputs "K_s" [1/s] and "K_i" [1/s^2]: the parameters, for a block whose equations must use
  /// the same gains (the ISMC task controller's sliding surface, eq 8, with its gains from
  /// inputs): one parameter then sets both, and they cannot be split by accident.
  explicit VirtualReferenceModel(const ReferenceModelGains& gains = {}, double initial_r_r = 0,
                                 double initial_r_r_dot = 0, bool demand_derivative_inputs = false,
                                 bool G_f_input = false);

  bool has_demand_derivative_inputs() const { return with_derivatives_; }
  bool has_G_f_input() const { return g_f_input_.is_valid(); }
  ParameterIndex K_s_index() const { return k_s_; }
  ParameterIndex K_i_index() const { return k_i_; }
  /// Invalid with a G_f input.
  ParameterIndex G_f_index() const { return g_f_; }

  // ---- The other view of the same model (eq 21-23) ----
  /// omega_n = sqrt(K_i) [rad/s].
  static double NaturalFrequency(double K_i);
  /// zeta = K_s / (2 sqrt(K_i)).
  static double DampingRatio(double K_s, double K_i);
  /// The model's closed-form response to a unit step of G_f f_s / K_i from rest at t = 0: x(t)
  /// of x'' + K_s x' + K_i x = K_i for t > 0 (0 for t <= 0), under-, critically or over-damped.
  static double UnitStepResponse(double K_s, double K_i, double t);
  /// (K_s, K_i) from (zeta, omega_n): K_s = 2 zeta omega_n, K_i = omega_n^2; G_f is kept.
  static ReferenceModelGains FromDampingRatio(double zeta, double omega_n, double G_f);
  /// m_v = 1/G_f, c_v = K_s m_v, k_v = K_i m_v. Needs G_f > 0.
  static VirtualMassSpringDamper ToMassSpringDamper(const ReferenceModelGains& gains);
  /// K_s = c_v/m_v, K_i = k_v/m_v, G_f = 1/m_v. Needs m_v > 0.
  static ReferenceModelGains FromMassSpringDamper(const VirtualMassSpringDamper& msd);
  /// The paper's gains use f_s in V and r in `metres_per_paper_length_unit` metres:
  /// G_f [m/(N*s^2)] = G_f_paper * metres_per_paper_length_unit / sensor_newtons_per_volt.
  static ReferenceModelGains FromPaperGains(
      double K_s, double K_i, double G_f_paper, double metres_per_paper_length_unit = 1.0,
      double sensor_newtons_per_volt = kPaperSensorNewtonsPerVolt);

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcRr(const Context& context, VectorView y) const;
  void CalcRrDot(const Context& context, VectorView y) const;
  void CalcKs(const Context& context, VectorView y) const;
  void CalcKi(const Context& context, VectorView y) const;

  bool with_derivatives_;
  InputPortIndex g_f_input_;        // input port index of G_f, invalid without
  ParameterIndex k_s_, k_i_, g_f_;  // g_f_ invalid with the G_f input
};

}  // namespace handsim
