#include "blocks/compliance/posture_controller.h"

#include <cmath>
#include <string>

#include "blocks/compliance/task_space_model_evaluator.h"
#include "framework/check.h"

namespace handsim {
namespace {

// An empty vector means all zeros; otherwise it must have `n` finite entries.
Vector SizedOrZero(const System& who, const Vector& v, int n, const char* name) {
  if (v.size() == 0) return Vector::Zero(n);
  HANDSIM_THROW_UNLESS(v.size() == n, who,
                       std::string(name) + " must have one entry per dof (" + std::to_string(n) +
                           "), got " + std::to_string(v.size()));
  HANDSIM_THROW_UNLESS(v.allFinite(), who, std::string(name) + " must be finite");
  return v;
}

}  // namespace

NullSpaceProjections ComputeNullSpaceProjections(const DofMatrix& mass, const DofVector& jacobian) {
  const int n = static_cast<int>(jacobian.size());
  NullSpaceProjections out;
  out.N_transpose = DofMatrix::Identity(n, n);
  out.B = DofMatrix::Identity(n, n);
  const double jj = jacobian.squaredNorm();
  if (!(jj > 0)) return out;  // no task direction: nothing to protect
  if (n == 1) {  // the task takes the only dof: exactly nothing is left (no rounding residue)
    out.N_transpose.setZero();
    out.B.setZero();
    return out;
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out.B(i, j) -= jacobian[i] * (jacobian[j] / jj);
  double m_inv_j[kMaxTaskDofs];
  if (!SolvePositiveDefinite(n, mass.data(), static_cast<int>(mass.rows()), 1.0, jacobian.data(),
                             m_inv_j))
    return out;
  double w = 0;  // J^T M^-1 J = 1 / M_bar
  for (int i = 0; i < n; ++i) w += jacobian[i] * m_inv_j[i];
  if (!(w > 0) || !std::isfinite(w)) return out;
  // N^T = I - J M_bar J^T M^-1 = I - J (M^-1 J)^T / w, M symmetric.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out.N_transpose(i, j) -= jacobian[i] * (m_inv_j[j] / w);
  return out;
}

PostureController::PostureController(std::shared_ptr<const TaskSpaceModel> model,
                                     const PostureSettings& s)
    : model_(std::move(model)), period_(s.period) {
  num_dofs_ = CheckedNumDofs(model_.get(), *this);
  const int n = num_dofs_;
  const struct {
    double value;
    const char* name_and_unit;
  } positive[] = {{s.period, "the sample period must be > 0 s"},
                  {s.K_dp, "K_dp must be > 0 N*m*s/rad"},
                  {s.K_SL, "K_SL must be > 0 1/s^2"},
                  {s.K_v, "K_v must be > 0 rad^2/s"},
                  {s.delta_SL, "delta_SL must be > 0 rad/s"},
                  {s.mass_estimate_scale, "mass_estimate_scale must be > 0"}};
  for (const auto& [value, what] : positive)
    HANDSIM_THROW_UNLESS(value > 0 && std::isfinite(value), *this,
                         std::string(what) + " and finite, not " + FormatNumber(value));
  const Vector weights = SizedOrZero(*this, s.weights, n, "weights");
  const Vector nominal = SizedOrZero(*this, s.nominal, n, "nominal");
  HANDSIM_THROW_UNLESS(!(weights.array() < 0).any(), *this, "weights must be >= 0 1/rad^2");

  k_dp_ = DeclarePositiveParameter("K_dp", s.K_dp, "N*m*s/rad",
                                   "joint damping of the posture motion (null space)");
  k_sl_ = DeclarePositiveParameter("K_SL", s.K_SL, "1/s^2",
                                   "sliding mode gain of the posture (multiplies M-hat)");
  k_v_ = DeclarePositiveParameter("K_v", s.K_v, "rad^2/s",
                                  "gradient descent rate on the posture cost U");
  delta_sl_ = DeclarePositiveParameter("delta_SL", s.delta_SL, "rad/s",
                                       "boundary layer of the posture sliding mode term");
  weights_ = DeclareNumericParameter(
      MakeParameterSpec("weights", weights, "1/rad^2", 0, kInfinity, "posture cost weights w_i"));
  nominal_ = DeclareNumericParameter(MakeParameterSpec(
      "nominal", nominal, "rad", -kInfinity, kInfinity, "nominal posture phi_i (minimum of U)"));
  scale_ = DeclarePositiveParameter("mass_estimate_scale", s.mass_estimate_scale, "1",
                                    "M-hat as this multiple of the model");

  DeclareVectorInputPort("q", n);
  DeclareVectorInputPort("qd", n);
  if (s.model_terms_input)
    terms_in_ = DeclareAbstractInputPort<TaskSpaceTerms>("model_terms").index();
  DeclareDiscreteState(Vector::Zero(2 * n + 1));
  DeclareVectorOutputPort("torque", n, &PostureController::CalcTorque,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("U", 1, &PostureController::CalcU, DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("s_hat", n, &PostureController::CalcSHat,
                          DependsOn::NoInputs().Sampled());
  DeclarePeriodicDiscreteUpdateEvent(period_, 0.0, &PostureController::Update);
}

void PostureController::Update(const Context& context, DiscreteValues* next) const {
  const int n = num_dofs_;
  VectorView out = next->get_mutable_vector();
  const DofVector q = EvalVectorInput(context, InputPortIndex{0});
  const DofVector qd = EvalVectorInput(context, InputPortIndex{1});
  const double k_dp = context.get_numeric_parameter_scalar(k_dp_);
  const double k_sl = context.get_numeric_parameter_scalar(k_sl_);
  const double k_v = context.get_numeric_parameter_scalar(k_v_);
  const double delta_sl = context.get_numeric_parameter_scalar(delta_sl_);
  const ConstVectorView w = context.get_numeric_parameter(weights_);
  const ConstVectorView phi = context.get_numeric_parameter(nominal_);
  const double scale = context.get_numeric_parameter_scalar(scale_);

  const DofVector offset = q - DofVector(phi);
  const double U = w.dot(offset.cwiseProduct(offset));
  const DofVector gradient = 2.0 * w.cwiseProduct(offset);  // (dU/dq)^T

  TaskSpaceTerms own_terms;
  const TaskSpaceTerms& terms =
      SampledModelTerms(context, terms_in_, *model_, q, qd, &own_terms, *this);
  const DofMatrix mass_hat = scale * terms.mass;
  const NullSpaceProjections p = ComputeNullSpaceProjections(mass_hat, terms.jacobian);
  const DofVector s_hat = p.B * (qd + k_v * gradient);
  if (n == 1) {
    // The only motion is the task's: N = 0 exactly (up to rounding, which is dropped here).
    out.head(n).setZero();
  } else {
    const DofVector v = -k_dp * qd - (k_sl / (s_hat.norm() + delta_sl)) * (mass_hat * s_hat);
    out.head(n) = p.N_transpose * v;
  }
  out[n] = U;
  out.tail(n) = s_hat;
}

void PostureController::CalcTorque(const Context& context, VectorView y) const {
  y = context.get_discrete_state().head(num_dofs_);
}

void PostureController::CalcU(const Context& context, VectorView y) const {
  y[0] = context.get_discrete_state()[num_dofs_];
}

void PostureController::CalcSHat(const Context& context, VectorView y) const {
  y = context.get_discrete_state().tail(num_dofs_);
}

}  // namespace handsim
