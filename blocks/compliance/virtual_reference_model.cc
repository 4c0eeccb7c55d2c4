#include "blocks/compliance/virtual_reference_model.h"

#include <cmath>
#include <string>

#include "framework/check.h"

namespace handsim {

namespace {
// The static helpers' one check, named by the function that failed.
void RequirePositive(double value, const char* function, const char* what) {
  HANDSIM_THROW_UNLESS(value > 0 && std::isfinite(value),
                       std::string("VirtualReferenceModel::") + function,
                       std::string(what) + " must be > 0 and finite, not " + FormatNumber(value));
}
}  // namespace

VirtualReferenceModel::VirtualReferenceModel(const ReferenceModelGains& gains, double initial_r_r,
                                             double initial_r_r_dot, bool demand_derivative_inputs,
                                             bool G_f_input)
    : with_derivatives_(demand_derivative_inputs) {
  HANDSIM_THROW_UNLESS(std::isfinite(initial_r_r), *this,
                       "initial_r_r must be finite, not " + FormatNumber(initial_r_r));
  HANDSIM_THROW_UNLESS(std::isfinite(initial_r_r_dot), *this,
                       "initial_r_r_dot must be finite, not " + FormatNumber(initial_r_r_dot));
  HANDSIM_THROW_UNLESS(gains.K_s > 0 && std::isfinite(gains.K_s), *this,
                       "K_s must be > 0 1/s and finite, not " + FormatNumber(gains.K_s));
  HANDSIM_THROW_UNLESS(gains.K_i > 0 && std::isfinite(gains.K_i), *this,
                       "K_i must be > 0 1/s^2 and finite, not " + FormatNumber(gains.K_i));
  HANDSIM_THROW_UNLESS(G_f_input || (gains.G_f >= 0 && std::isfinite(gains.G_f)), *this,
                       "G_f must be >= 0 m/(N*s^2) and finite, not " + FormatNumber(gains.G_f));
  k_s_ = DeclarePositiveParameter("K_s", gains.K_s, "1/s",
                                  "damping coefficient of the reference model (2 zeta omega_n)");
  k_i_ = DeclarePositiveParameter("K_i", gains.K_i, "1/s^2",
                                  "stiffness coefficient of the reference model (omega_n^2)");
  if (!G_f_input)
    g_f_ = DeclareNumericParameter("G_f", gains.G_f, "m/(N*s^2)", 0, kInfinity,
                                   "force input gain (1 / virtual mass); 0: no compliance");
  DeclareVectorInputPort("r_d", 1);
  DeclareVectorInputPort("f_s", 1);
  if (with_derivatives_) {
    DeclareVectorInputPort("r_d_dot", 1);
    DeclareVectorInputPort("r_d_ddot", 1);
  }
  if (G_f_input) g_f_input_ = DeclareVectorInputPort("G_f", 1).index();
  DeclareContinuousState(Eigen::Vector2d(initial_r_r, initial_r_r_dot));
  DeclareVectorOutputPort("r_r", 1, &VirtualReferenceModel::CalcRr, DependsOn::NoInputs());
  DeclareVectorOutputPort("r_r_dot", 1, &VirtualReferenceModel::CalcRrDot, DependsOn::NoInputs());
  // Parameters only: kept until a parameter changes.
  DeclareVectorOutputPort("K_s", 1, &VirtualReferenceModel::CalcKs,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("K_i", 1, &VirtualReferenceModel::CalcKi,
                          DependsOn::NoInputs().Sampled());
}

void VirtualReferenceModel::DoCalcTimeDerivatives(const Context& context,
                                                  VectorView derivatives) const {
  const double k_s = context.get_numeric_parameter_scalar(k_s_);
  const double k_i = context.get_numeric_parameter_scalar(k_i_);
  const double g_f = g_f_input_.is_valid() ? EvalVectorInput(context, g_f_input_)[0]
                                           : context.get_numeric_parameter_scalar(g_f_);
  const ConstVectorView x = context.get_continuous_state();
  const double r_d = EvalVectorInput(context, InputPortIndex{0})[0];
  const double f_s = EvalVectorInput(context, InputPortIndex{1})[0];
  const double r_d_dot = with_derivatives_ ? EvalVectorInput(context, InputPortIndex{2})[0] : 0.0;
  const double r_d_ddot = with_derivatives_ ? EvalVectorInput(context, InputPortIndex{3})[0] : 0.0;
  derivatives[0] = x[1];
  // +G_f f_s: with f_s >= 0 the compressive contact force and r measured outwards from the
  // object, contact pushes r_r outwards (the fingertip yields). Eq 9's r_e = r_d - r would give
  // the opposite sign; eq 19 is the physically meaningful one (errata of paper 003).
  derivatives[1] = -k_s * x[1] - k_i * x[0] + g_f * f_s + k_s * r_d_dot + k_i * r_d + r_d_ddot;
}

void VirtualReferenceModel::CalcRr(const Context& context, VectorView y) const {
  y[0] = context.get_continuous_state()[0];
}

void VirtualReferenceModel::CalcRrDot(const Context& context, VectorView y) const {
  y[0] = context.get_continuous_state()[1];
}

void VirtualReferenceModel::CalcKs(const Context& context, VectorView y) const {
  y[0] = context.get_numeric_parameter_scalar(k_s_);
}

void VirtualReferenceModel::CalcKi(const Context& context, VectorView y) const {
  y[0] = context.get_numeric_parameter_scalar(k_i_);
}

double VirtualReferenceModel::NaturalFrequency(double K_i) {
  RequirePositive(K_i, "NaturalFrequency", "K_i");
  return std::sqrt(K_i);
}

double VirtualReferenceModel::DampingRatio(double K_s, double K_i) {
  RequirePositive(K_i, "DampingRatio", "K_i");
  HANDSIM_THROW_UNLESS(K_s >= 0 && std::isfinite(K_s), "VirtualReferenceModel::DampingRatio",
                       "K_s must be >= 0 and finite, not " + FormatNumber(K_s));
  return K_s / (2 * std::sqrt(K_i));
}

ReferenceModelGains VirtualReferenceModel::FromDampingRatio(double zeta, double omega_n,
                                                            double G_f) {
  RequirePositive(zeta, "FromDampingRatio", "zeta");
  RequirePositive(omega_n, "FromDampingRatio", "omega_n");
  return {2 * zeta * omega_n, omega_n * omega_n, G_f};
}

VirtualMassSpringDamper VirtualReferenceModel::ToMassSpringDamper(
    const ReferenceModelGains& gains) {
  RequirePositive(gains.G_f, "ToMassSpringDamper", "G_f");
  const double m_v = 1 / gains.G_f;
  return {m_v, gains.K_s * m_v, gains.K_i * m_v};
}

ReferenceModelGains VirtualReferenceModel::FromMassSpringDamper(
    const VirtualMassSpringDamper& msd) {
  RequirePositive(msd.m_v, "FromMassSpringDamper", "m_v");
  return {msd.c_v / msd.m_v, msd.k_v / msd.m_v, 1 / msd.m_v};
}

ReferenceModelGains VirtualReferenceModel::FromPaperGains(double K_s, double K_i, double G_f_paper,
                                                          double metres_per_paper_length_unit,
                                                          double sensor_newtons_per_volt) {
  RequirePositive(metres_per_paper_length_unit, "FromPaperGains", "metres_per_paper_length_unit");
  RequirePositive(sensor_newtons_per_volt, "FromPaperGains", "sensor_newtons_per_volt");
  // G_f_paper * f_V = G_f * f_N with f_N = sensor_newtons_per_volt * f_V, in the paper's length.
  return {K_s, K_i, G_f_paper * metres_per_paper_length_unit / sensor_newtons_per_volt};
}

double VirtualReferenceModel::UnitStepResponse(double K_s, double K_i, double t) {
  const double w = NaturalFrequency(K_i), zeta = DampingRatio(K_s, K_i);
  if (t <= 0) return 0;
  if (zeta < 1) {
    const double wd = w * std::sqrt(1 - zeta * zeta);
    return 1 - std::exp(-zeta * w * t) *
                   (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
  }
  if (zeta == 1) return 1 - std::exp(-w * t) * (1 + w * t);
  const double root = w * std::sqrt(zeta * zeta - 1);
  const double p1 = -zeta * w + root, p2 = -zeta * w - root;
  return 1 + (p2 * std::exp(p1 * t) - p1 * std::exp(p2 * t)) / (p1 - p2);
}

}  // namespace handsim
