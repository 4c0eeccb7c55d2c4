// PostureController: the posture controller of paper 003 (eq 10-13) as a 1 kHz discrete block --
// a sliding-mode gradient descent on a posture cost U(q), projected into the null space of the
// finger's task r so that it does not disturb the task controller (Fact 1 of the appendix).
// Its torque is added to IsmcTaskController's.
#pragma once

#include <memory>

#include "blocks/compliance/task_space_model.h"
#include "framework/leaf_system.h"

namespace handsim {

/// The paper's index-finger gains (section 5.2) are K_dp = 2 N m s/rad, K_SL = 16 1/s^2,
/// K_v = 4 rad^2/s, w = (3, 3) 1/rad^2, phi = (0.45, 1.5) rad. Its K_dp and K_SL belong to its hand
/// (motors behind lead screws) and fail on the light rigid fingers of plants/berul: K_dp = 2
/// against joint inertias of 1e-6-1e-4 kg m^2 diverges at 1 kHz (K_dp T / M_null >> 2; here from
/// about 1e-2), and K_SL = 16 cannot hold the null space against gravity (eq 29 needs K_SL above
/// |B M^-1 G|, up to ~300 1/s^2). The defaults below are therefore scaled (K_v is the paper's):
///  - K_dp = 5e-4 N m s/rad, 20x below the sampling limit;
///  - K_SL = 2000 1/s^2 above eq 29's bound;
///  - delta_SL = K_SL T = 2 rad/s: inside the boundary layer s_hat decays at the rate
///    K_SL / delta_SL (exactly, for M-hat a multiple of M: B N B = B), which 1 kHz sampling
///    needs at or below 1 / T.
/// plants/berul/task_space_models.h has the per-finger settings with the paper's posture costs.
/// (With the reflected actuator inertia of the paper-003 loops M is ~5e-4 kg m^2: there the
/// paper's K_SL = 16 / 160 holds the null space and berul_case2_posture uses it, while K_dp = 2
/// still diverges, the limit being ~1.1.)
struct PostureSettings {
  double K_dp = 5e-4;     ///< [N m s/rad] > 0 (the paper's 2 is for its hand)
  double K_SL = 2000;     ///< [1/s^2] > 0 (multiplies M-hat s_hat/(|s_hat|+delta_SL)); paper 16
  double K_v = 4;         ///< [rad^2/s] > 0
  double delta_SL = 2.0;  ///< [rad/s] > 0
  Vector weights;         ///< w_i [1/rad^2] >= 0, one per dof: U = sum w_i (q_i - phi_i)^2
  Vector nominal;         ///< phi_i [rad], one per dof
  double mass_estimate_scale = 1.0;  ///< [1] > 0: M-hat = scale * model
  double period = 1e-3;              ///< [s] sample period, structural
  /// The model's terms from an input port "model_terms" (a TaskSpaceModelEvaluator shared with
  /// the finger's IsmcTaskController: one evaluation per sample) instead of evaluating the model.
  bool model_terms_input = false;
};

/// The projections of eq 10 and 13 with J a column (the paper's J is a row):
///   N^T = I - J J_bar^T = I - J M_bar J^T M^-1   (eq 10; J_bar^T N^T = 0, N^T N^T = N^T)
///   B   = I - J (J^T J)^-1 J^T                   (eq 13; J^T B = 0, B B = B, B = B^T)
/// For J = 0 (no task direction) both are I; for one dof and J != 0 both are 0.
struct NullSpaceProjections {
  DofMatrix N_transpose;
  DofMatrix B;
};
/// With M = `mass` (the estimate M-hat gives N-hat). Allocation-free.
NullSpaceProjections ComputeNullSpaceProjections(const DofMatrix& mass, const DofVector& jacobian);

class PostureController final : public LeafSystem {
 public:
  /// Inputs "q" (n) [rad], "qd" (n) [rad/s] and, with model_terms_input, "model_terms"
  /// (abstract TaskSpaceTerms: the model at the sampled (q, qd), from a TaskSpaceModelEvaluator;
  /// the model then only gives n, and the results are bit-identical to evaluating it here; terms
  /// of another dof count throw DiagramError at the sample). Outputs (held discrete state, no
  /// direct feedthrough) "torque" (n) [N m], "U" (1) [1] and "s_hat" (n) [rad/s] as sampled.
  /// Parameters "K_dp" [N*m*s/rad], "K_SL" [1/s^2], "K_v" [rad^2/s], "delta_SL" [rad/s] (all
  /// > 0), "weights" [1/rad^2] (n, >= 0), "nominal" [rad] (n), "mass_estimate_scale" [1] (> 0).
  /// `weights` and `nominal` must have n entries (empty: all zero). Throws DiagramError naming
  /// PostureController otherwise, for a null model or a gain outside its range.
  ///
  /// At each sample, with M-hat = scale * M and J from the model at the sampled (q, qd):
  ///   U = sum w_i (q_i - phi_i)^2,  dU/dq_i = 2 w_i (q_i - phi_i)
  ///   s_hat = B (qd + K_v dU/dq^T)                                        (eq 12)
  ///   torque = N-hat^T (-K_dp qd - K_SL M-hat s_hat / (|s_hat| + delta_SL))  (eq 11, 2nd term)
  /// A one-dof finger (the ring finger) has N = 0: the torque is then exactly zero.
  PostureController(std::shared_ptr<const TaskSpaceModel> model, const PostureSettings& settings);

  int num_dofs() const { return num_dofs_; }
  double period() const { return period_; }
  const InputPort& get_q_input_port() const { return get_input_port("q"); }
  const InputPort& get_qd_input_port() const { return get_input_port("qd"); }
  const OutputPort& get_torque_output_port() const { return get_output_port("torque"); }
  bool has_model_terms_input() const { return terms_in_.is_valid(); }

 private:
  void Update(const Context& context, DiscreteValues* next) const;
  void CalcTorque(const Context& context, VectorView y) const;
  void CalcU(const Context& context, VectorView y) const;
  void CalcSHat(const Context& context, VectorView y) const;

  std::shared_ptr<const TaskSpaceModel> model_;
  int num_dofs_;
  double period_;
  ParameterIndex k_dp_, k_sl_, k_v_, delta_sl_, weights_, nominal_, scale_;
  InputPortIndex terms_in_;  ///< the "model_terms" input (invalid: the model is evaluated here)
};

}  // namespace handsim
