#include "blocks/compliance/ismc_task_controller.h"

#include <cmath>
#include <string>

#include "blocks/compliance/task_space_model_evaluator.h"
#include "framework/check.h"

namespace handsim {
namespace {

// Offsets of the held outputs after the n torques.
constexpr int kS = 0, kF0 = 1, kF1 = 2, kR = 3, kRDot = 4;

}  // namespace

IsmcTaskController::IsmcTaskController(std::shared_ptr<const TaskSpaceModel> model,
                                       const IsmcSettings& s)
    : model_(std::move(model)), period_(s.period), with_derivatives_(s.demand_derivative_inputs) {
  num_dofs_ = CheckedNumDofs(model_.get(), *this);
  HANDSIM_THROW_UNLESS(s.period > 0 && std::isfinite(s.period), *this,
                       "the sample period must be > 0 s and finite, not " + FormatNumber(s.period));
  if (!s.gains_input) {
    HANDSIM_THROW_UNLESS(s.gains.K_s > 0 && std::isfinite(s.gains.K_s), *this,
                         "K_s must be > 0 1/s and finite, not " + FormatNumber(s.gains.K_s));
    HANDSIM_THROW_UNLESS(s.gains.K_i > 0 && std::isfinite(s.gains.K_i), *this,
                         "K_i must be > 0 1/s^2 and finite, not " + FormatNumber(s.gains.K_i));
  }
  if (!s.G_f_input)
    HANDSIM_THROW_UNLESS(s.gains.G_f >= 0 && std::isfinite(s.gains.G_f), *this,
                         "G_f must be >= 0 m/(N*s^2) and finite, not " + FormatNumber(s.gains.G_f));
  HANDSIM_THROW_UNLESS(s.Gamma_0 >= 0 && std::isfinite(s.Gamma_0), *this,
                       "Gamma_0 must be >= 0 N and finite, not " + FormatNumber(s.Gamma_0));
  HANDSIM_THROW_UNLESS(s.delta > 0 && std::isfinite(s.delta), *this,
                       "delta must be > 0 m/s and finite, not " + FormatNumber(s.delta));
  HANDSIM_THROW_UNLESS(
      s.mass_estimate_scale > 0 && std::isfinite(s.mass_estimate_scale), *this,
      "mass_estimate_scale must be > 0 and finite, not " + FormatNumber(s.mass_estimate_scale));

  if (!s.gains_input) {
    k_s_ = DeclarePositiveParameter("K_s", s.gains.K_s, "1/s",
                                    "damping coefficient of the sliding surface (2 zeta omega_n)");
    k_i_ = DeclarePositiveParameter("K_i", s.gains.K_i, "1/s^2",
                                    "stiffness coefficient of the sliding surface (omega_n^2)");
  }
  if (!s.G_f_input)
    g_f_ = DeclareNumericParameter("G_f", s.gains.G_f, "m/(N*s^2)", 0, kInfinity,
                                   "contact force gain of the sliding surface (1 / virtual mass)");
  gamma_0_ = DeclareNumericParameter("Gamma_0", s.Gamma_0, "N", 0, kInfinity,
                                     "sliding mode gain: bound on the unmodelled task force");
  delta_ = DeclarePositiveParameter("delta", s.delta, "m/s",
                                    "boundary layer of the sliding mode term (against chattering)");
  scale_ = DeclarePositiveParameter("mass_estimate_scale", s.mass_estimate_scale, "1",
                                    "M-hat, V-hat, G-hat as this multiple of the model");

  const int n = num_dofs_;
  q_in_ = DeclareVectorInputPort("q", n).index();
  qd_in_ = DeclareVectorInputPort("qd", n).index();
  r_d_in_ = DeclareVectorInputPort("r_d", 1).index();
  if (with_derivatives_) {
    r_d_dot_in_ = DeclareVectorInputPort("r_d_dot", 1).index();
    r_d_ddot_in_ = DeclareVectorInputPort("r_d_ddot", 1).index();
  }
  f_s_in_ = DeclareVectorInputPort("f_s", 1).index();
  if (s.G_f_input) g_f_input_ = DeclareVectorInputPort("G_f", 1).index();
  if (s.gains_input) {
    k_s_input_ = DeclareVectorInputPort("K_s", 1).index();
    k_i_input_ = DeclareVectorInputPort("K_i", 1).index();
  }
  // Last, so that the other inputs keep their indices.
  if (s.model_terms_input)
    terms_in_ = DeclareAbstractInputPort<TaskSpaceTerms>("model_terms").index();

  DeclareDiscreteState(Vector::Zero(n + 9));
  DeclareVectorOutputPort("torque", n, &IsmcTaskController::CalcTorque,
                          DependsOn::NoInputs().Sampled());
  const char* names[] = {"s", "F_0", "F_1", "r", "r_dot"};
  for (int entry = kS; entry <= kRDot; ++entry)
    DeclareVectorOutputPort(
        names[entry], 1, [this, entry](const Context& c, VectorView y) { CalcEntry(c, entry, y); },
        DependsOn::NoInputs().Sampled());
  DeclarePeriodicDiscreteUpdateEvent(period_, 0.0, &IsmcTaskController::Update);
}

void IsmcTaskController::Update(const Context& context, DiscreteValues* next) const {
  const int n = num_dofs_;
  const ConstVectorView x = context.get_discrete_state();
  VectorView out = next->get_mutable_vector();
  out = x;

  const DofVector q = EvalVectorInput(context, q_in_);
  const DofVector qd = EvalVectorInput(context, qd_in_);
  const double r_d = EvalVectorInput(context, r_d_in_)[0];
  const double r_d_dot = with_derivatives_ ? EvalVectorInput(context, r_d_dot_in_)[0] : 0.0;
  const double r_d_ddot = with_derivatives_ ? EvalVectorInput(context, r_d_ddot_in_)[0] : 0.0;
  const double f_s = EvalVectorInput(context, f_s_in_)[0];
  const double g_f = g_f_input_.is_valid() ? EvalVectorInput(context, g_f_input_)[0]
                                           : context.get_numeric_parameter_scalar(g_f_);
  double k_s, k_i;
  if (k_s_input_.is_valid()) {
    k_s = EvalVectorInput(context, k_s_input_)[0];
    k_i = EvalVectorInput(context, k_i_input_)[0];
    HANDSIM_THROW_UNLESS(k_s > 0 && std::isfinite(k_s) && k_i > 0 && std::isfinite(k_i), *this,
                         "the inputs K_s and K_i must be > 0 and finite, not " + FormatNumber(k_s) +
                             " 1/s and " + FormatNumber(k_i) +
                             " 1/s^2: check the block feeding them");
  } else {
    k_s = context.get_numeric_parameter_scalar(k_s_);
    k_i = context.get_numeric_parameter_scalar(k_i_);
  }
  const double gamma_0 = context.get_numeric_parameter_scalar(gamma_0_);
  const double delta = context.get_numeric_parameter_scalar(delta_);
  const double scale = context.get_numeric_parameter_scalar(scale_);

  TaskSpaceTerms own_terms;
  const TaskSpaceTerms& terms =
      SampledModelTerms(context, terms_in_, *model_, q, qd, &own_terms, *this);
  const TaskSpaceDynamics task = ProjectToTaskSpace(terms, scale);

  const double r = terms.r;
  const double r_dot = terms.jacobian.dot(qd);
  // e = r - r_d, r measured outwards from the object. Then eq 8 written with e is eq 20's s, and
  // the sign of F_1 below makes V_s = s^2 / 2 decrease: with the closed loop
  // M_bar s' = F_1 + d (d: what the model does not explain), s F_1 < 0. With the printed
  // r_e = r_d - r the sliding variable is -s and the same F_1 would push s away from 0
  // (errata of paper 003, eq 7 against the appendix).
  const double e = r - r_d;
  const double e_dot = r_dot - r_d_dot;
  const double pd_term = e_dot + k_s * e;
  if (x[started_state()] == 0) {
    out[initial_term_state()] = pd_term;
    out[started_state()] = 1;
  }
  const double s =
      pd_term + k_i * x[integral_e_state()] - x[integral_force_state()] - out[initial_term_state()];
  const double f_star = r_d_ddot - k_s * e_dot - k_i * e;
  double f_0 = 0, f_1 = 0;
  if (task.valid) {
    f_0 = task.m_bar * f_star + task.v_bar_r_dot + task.g_bar;
    f_1 = -gamma_0 * s / (std::abs(s) + delta);
    out.head(n) = terms.jacobian * (f_0 + f_1);
  } else {
    out.head(n).setZero();
  }
  out[n + kS] = s;
  out[n + kF0] = f_0;
  out[n + kF1] = f_1;
  out[n + kR] = r;
  out[n + kRDot] = r_dot;
  out[integral_e_state()] = x[integral_e_state()] + period_ * e;
  out[integral_force_state()] = x[integral_force_state()] + period_ * g_f * f_s;
}

void IsmcTaskController::CalcTorque(const Context& context, VectorView y) const {
  y = context.get_discrete_state().head(num_dofs_);
}

void IsmcTaskController::CalcEntry(const Context& context, int entry, VectorView y) const {
  y[0] = context.get_discrete_state()[num_dofs_ + entry];
}

}  // namespace handsim
