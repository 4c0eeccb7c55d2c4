// IsmcTaskController: the task controller of paper 003 (eq 3-8) as a 1 kHz discrete block --
// feedback linearisation of one finger's radial coordinate r plus an integral sliding mode term
// whose sliding variable contains the sensed contact force, so that r follows the virtual
// mass-spring-damper demand r_r of eq 19 (VirtualReferenceModel) despite friction and model error.
#pragma once

#include <memory>

#include "blocks/compliance/task_space_model.h"
#include "blocks/compliance/virtual_reference_model.h"
#include "framework/leaf_system.h"

namespace handsim {

/// Choosing Gamma_0 and delta (SI units, r in m, f_s in N; the paper's values are for its own
/// units and are not usable here):
///  - Gamma_0 must exceed the task force d the model does not explain (eq 26): friction
///    J_bar^T D_f, the mass error (M_bar - M_bar_hat) f* + ..., the gravity error
///    G_bar - G_bar_hat, the contact force on the fingertip, and M_bar G_f f_s (f_s enters s
///    but not f*). For the BERUL fingers of plants/berul (tens of grams, 4-6 mN m of stiction,
///    30 % mass error) d is 0.15-0.3 N, plus the contact force: Gamma_0 = 0.6 N.
///  - Inside the boundary layer F_1 ~ -(Gamma_0 / delta) s, so s decays at the rate
///    lambda = Gamma_0 / (M_bar delta). Sampled at period T (zero-order hold) this loop is
///    monotone for lambda T <= 1 and chatters beyond 2: delta >= Gamma_0 T / M_bar_min, M_bar_min
///    the smallest task-space mass met (ring 0.038 kg, index 0.02 kg in its posture range but
///    0.007 kg with the proximal joint near 0, thumb 0.07 kg).
///  - Then in steady sliding s = delta d / (Gamma_0 - d) (F_1 balances d), and
///    |r - r_r| <= ||h||_1 max|s| with ||h||_1 = 0.18 s for K_s = 8, K_i = 18 (the L1 norm of
///    the impulse response of p / (p^2 + K_s p + K_i), from eq 20).
/// The defaults (0.6 N, 0.02 m/s: lambda T <= 1.5 on all three fingers in their working ranges)
/// suit plants/berul; plants/berul/task_space_models.h has per-finger values
/// (IndexFingerIsmcSettings, ...).
struct IsmcSettings {
  ReferenceModelGains gains;  ///< K_s [1/s], K_i [1/s^2], G_f [m/(N s^2)] (eq 8/19)
  double Gamma_0 = 0.6;       ///< [N], >= 0 (0 turns F_1 off: plain feedback linearisation)
  double delta = 0.02;        ///< [m/s], > 0: boundary layer of eq 7
  /// [1], > 0: M-hat, V-hat, G-hat = scale * model (a uniform mass error scales all three).
  double mass_estimate_scale = 1.0;
  double period = 1e-3;  ///< [s] sample period (1 kHz), structural
  /// Inputs r_d_dot, r_d_ddot (else r_d is taken as piecewise constant: derivatives 0).
  bool demand_derivative_inputs = false;
  bool G_f_input = false;  ///< G_f from an input port "G_f" (the tuner) instead of the parameter
  /// K_s and K_i from input ports "K_s" and "K_i" (the VirtualReferenceModel's outputs) instead
  /// of parameters: the sliding surface (eq 8) then uses the reference model's gains (eq 19),
  /// as the paper's loop requires, and one parameter sets each gain of both.
  bool gains_input = false;
  /// The model's terms from an input port "model_terms" (a TaskSpaceModelEvaluator shared with
  /// the finger's PostureController: one evaluation per sample) instead of evaluating the model.
  bool model_terms_input = false;
};

class IsmcTaskController final : public LeafSystem {
 public:
  /// Inputs, in this order: "q" (n) [rad], "qd" (n) [rad/s], "r_d" (1) [m], with
  /// demand_derivative_inputs "r_d_dot" (1) [m/s] and "r_d_ddot" (1) [m/s^2], "f_s" (1) [N]
  /// (compressive contact force magnitude >= 0), with G_f_input "G_f" (1) [m/(N s^2)], with
  /// gains_input "K_s" (1) [1/s] and "K_i" (1) [1/s^2], and last,
  /// with model_terms_input, "model_terms" (abstract TaskSpaceTerms: the model at the sampled
  /// (q, qd), from a TaskSpaceModelEvaluator; the model then only gives n, and the results are
  /// bit-identical to evaluating it here; terms of another dof count throw DiagramError at the
  /// sample).
  /// Outputs (held discrete state, no direct feedthrough): "torque" (n) [N m], "s" (1) [m/s],
  /// "F_0" (1) [N], "F_1" (1) [N], and "r" (1) [m] and "r_dot" (1) [m/s] as sampled.
  /// Parameters: "K_s" [1/s] (> 0), "K_i" [1/s^2] (> 0) (both only without gains_input), "G_f"
  /// [m/(N s^2)] (>= 0; only without G_f_input), "Gamma_0" [N] (>= 0), "delta" [m/s] (> 0),
  /// "mass_estimate_scale" [1] (> 0). A value taken from an input is not also a parameter.
  /// Gains from inputs are read at each sample and must be > 0 and finite (else DiagramError).
  /// Throws DiagramError (naming IsmcTaskController) for a null model, a model with 0 or more
  /// than kMaxTaskDofs dofs, or a setting outside its range.
  ///
  /// At each sample t_k = k T (a periodic discrete update; the outputs are then held, a
  /// zero-order hold as the paper's dSPACE board), with the model evaluated at the sampled
  /// (q, qd), M, V qd, G scaled by mass_estimate_scale, r_dot = J^T qd, and e = r - r_d:
  ///   s   = e_dot + K_s e + K_i I_e - I_f - (e_dot(0) + K_s e(0))       (eq 8, = eq 20's s)
  ///   f*  = r_d_ddot - K_s e_dot - K_i e                                  (eq 5's f*)
  ///   F_0 = M_bar f* + V_bar r_dot + G_bar                                (eq 5)
  ///   F_1 = -Gamma_0 s / (|s| + delta)                                    (eq 7)
  ///   torque = J (F_0 + F_1)                                              (eq 6)
  /// then I_e += T e and I_f += T G_f f_s (rectangle rule, after s, so s(0) = 0 exactly; the
  /// initial term is stored at the first sample). With s = 0: e'' + K_s e' + K_i e = G_f f_s,
  /// the reference model of eq 19 with R_e = r_r - r_d, so r follows r_r and contact (f_s > 0)
  /// makes the fingertip yield outwards.
  /// Where J^T M^-1 J is not > 0 (J = 0: r has no direction) the torque is zero.
  /// The torque lies in the range of J, so on a redundant finger (index, thumb) the null space
  /// is left to itself -- including its share of gravity, which folds the index finger into a
  /// singular configuration within 0.2 s: run PostureController alongside (torques summed).
  /// A step of r_d after t = 0 makes s jump by -K_s (step) (r_d_dot is not an impulse): the
  /// sliding term then has a short reaching phase; smooth demands with their derivatives avoid it.
  IsmcTaskController(std::shared_ptr<const TaskSpaceModel> model,
                     const IsmcSettings& settings = {});

  int num_dofs() const { return num_dofs_; }
  double period() const { return period_; }
  const InputPort& get_q_input_port() const { return get_input_port(q_in_); }
  const InputPort& get_qd_input_port() const { return get_input_port(qd_in_); }
  const InputPort& get_r_d_input_port() const { return get_input_port(r_d_in_); }
  const InputPort& get_f_s_input_port() const { return get_input_port(f_s_in_); }
  const OutputPort& get_torque_output_port() const { return get_output_port("torque"); }
  bool has_demand_derivative_inputs() const { return with_derivatives_; }
  bool has_G_f_input() const { return g_f_input_.is_valid(); }
  bool has_gains_input() const { return k_s_input_.is_valid(); }
  bool has_model_terms_input() const { return terms_in_.is_valid(); }
  const TaskSpaceModel& model() const { return *model_; }

  // Layout of the discrete state (group 0): the held outputs, then the controller's memory.
  int torque_state() const { return 0; }
  int s_state() const { return num_dofs_; }
  int integral_e_state() const { return num_dofs_ + 5; }      ///< I_e [m s]
  int integral_force_state() const { return num_dofs_ + 6; }  ///< I_f = int G_f f_s [m/s]
  int initial_term_state() const { return num_dofs_ + 7; }    ///< e_dot(0) + K_s e(0) [m/s]
  int started_state() const { return num_dofs_ + 8; }         ///< 1 after the first sample

 private:
  void Update(const Context& context, DiscreteValues* next) const;
  void CalcTorque(const Context& context, VectorView y) const;
  void CalcEntry(const Context& context, int entry, VectorView y) const;

  std::shared_ptr<const TaskSpaceModel> model_;
  int num_dofs_;
  double period_;
  bool with_derivatives_;
  // Input port indices (invalid: not declared).
  InputPortIndex q_in_, qd_in_, r_d_in_, r_d_dot_in_, r_d_ddot_in_, f_s_in_, g_f_input_;
  InputPortIndex k_s_input_, k_i_input_;
  InputPortIndex terms_in_;  ///< "model_terms" (invalid: the model is evaluated here)
  // Parameter indices (g_f_ is invalid with G_f_input, k_s_ and k_i_ with gains_input).
  ParameterIndex k_s_, k_i_, g_f_, gamma_0_, delta_, scale_;
};

}  // namespace handsim
