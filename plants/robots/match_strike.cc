#include "plants/robots/match_strike.h"

#include <algorithm>
#include <cmath>

#include "framework/check.h"

namespace handsim {

const char* MatchOutcomeName(MatchOutcome outcome) {
  switch (outcome) {
    case MatchOutcome::kNotLit:
      return "not lit";
    case MatchOutcome::kLit:
      return "lit";
    case MatchOutcome::kBroke:
      return "broke";
    case MatchOutcome::kBrokeAndLit:
      return "broke and was lit";
  }
  return "";
}

MatchOutcome ClassifyMatch(bool lit, bool broken) {
  if (broken) return lit ? MatchOutcome::kBrokeAndLit : MatchOutcome::kBroke;
  return lit ? MatchOutcome::kLit : MatchOutcome::kNotLit;
}

MatchStrike::MatchStrike(const MatchStrikeOptions& o) : period_(o.period) {
  HANDSIM_THROW_UNLESS(o.surface_normal.norm() > 0, *this, "surface_normal must not be zero");
  HANDSIM_THROW_UNLESS(o.period > 0 && std::isfinite(o.period), *this,
                       "period must be > 0 s and finite, not " + FormatNumber(o.period));
  normal_ = o.surface_normal.normalized();
  point_ = DeclareNumericParameter({"surface_point", Matrix(o.surface_point), "m", -kInfinity,
                                    kInfinity, "a point of the striking surface (world)"});
  offset_ = DeclareNumericParameter("surface_offset", o.surface_offset, "m", -0.02, 0.02,
                                    "the surface moved along its normal (a box misplaced)");
  stiffness_ = DeclarePositiveParameter("stiffness", o.stiffness, "N/m",
                                        "k: the match's compliance against the surface", 1e6);
  damping_ = DeclareNumericParameter("damping", o.damping, "N*s/m", 0, 1e4,
                                     "c: damping of the normal force");
  friction_ =
      DeclareNumericParameter("friction", o.friction, "1", 0, 2, "mu of the striking surface");
  slip_speed_ = DeclarePositiveParameter("slip_speed", o.slip_speed, "m/s",
                                         "the friction's regularisation", 1);
  break_force_ = DeclarePositiveParameter("break_force", o.break_force, "N",
                                          "normal force above which the match breaks");
  light_force_ = DeclareNumericParameter("light_force", o.light_force, "N", 0, kInfinity,
                                         "normal force from which the stroke counts");
  ignition_distance_ =
      DeclarePositiveParameter("ignition_distance", o.ignition_distance, "m",
                               "distance struck at or above light_force that lights the match");
  DeclareVectorInputPort("head_position", 3);
  DeclareVectorInputPort("head_velocity", 3);
  DeclareDiscreteState(Eigen::Vector3d::Zero());
  DeclareVectorOutputPort("force", 3, &MatchStrike::CalcForce, DependsOn::AllInputs());
  DeclareVectorOutputPort("normal_force", 1, &MatchStrike::CalcNormalForce, DependsOn::AllInputs());
  DeclareVectorOutputPort("condition", 3, &MatchStrike::CalcCondition,
                          DependsOn::NoInputs().Sampled());
  DeclarePeriodicDiscreteUpdateEvent(o.period, 0.0, &MatchStrike::Update);
}

double MatchStrike::Penetration(const Context& context, double* rate) const {
  const ConstVectorView x = EvalVectorInput(context, InputPortIndex{0});
  const ConstVectorView v = EvalVectorInput(context, InputPortIndex{1});
  const ConstVectorView p = context.get_numeric_parameter(point_);
  const Eigen::Vector3d head(x[0], x[1], x[2]), point(p[0], p[1], p[2]);
  *rate = -Eigen::Vector3d(v[0], v[1], v[2]).dot(normal_);
  return (point - head).dot(normal_) + context.get_numeric_parameter_scalar(offset_);
}

double MatchStrike::NormalForce(const Context& context) const {
  if (context.get_discrete_state()[kBroken] != 0) return 0;  // the head is gone
  double rate = 0;
  const double delta = Penetration(context, &rate);
  if (delta <= 0) return 0;
  return std::max(0.0, context.get_numeric_parameter_scalar(stiffness_) * delta +
                           context.get_numeric_parameter_scalar(damping_) * rate);
}

void MatchStrike::CalcForce(const Context& context, VectorView y) const {
  const double f_n = NormalForce(context);
  const ConstVectorView v = EvalVectorInput(context, InputPortIndex{1});
  const Eigen::Vector3d velocity(v[0], v[1], v[2]);
  const Eigen::Vector3d tangential = velocity - velocity.dot(normal_) * normal_;
  const double slip =
      std::max(tangential.norm(), context.get_numeric_parameter_scalar(slip_speed_));
  const Eigen::Vector3d f =
      f_n * normal_ - context.get_numeric_parameter_scalar(friction_) * f_n * tangential / slip;
  for (int i = 0; i < 3; ++i) y[i] = f[i];
}

void MatchStrike::CalcNormalForce(const Context& context, VectorView y) const {
  y[0] = NormalForce(context);
}

void MatchStrike::CalcCondition(const Context& context, VectorView y) const {
  const ConstVectorView s = context.get_discrete_state();
  for (int i = 0; i < 3; ++i) y[i] = s[i];
}

void MatchStrike::Update(const Context& context, DiscreteValues* next) const {
  const ConstVectorView s = context.get_discrete_state();
  VectorView n = next->get_mutable_vector();
  n = s;
  if (s[kBroken] != 0) return;
  const double f_n = NormalForce(context);
  if (f_n > context.get_numeric_parameter_scalar(break_force_)) {
    n[kBroken] = 1;
    return;
  }
  if (f_n < context.get_numeric_parameter_scalar(light_force_) || f_n == 0) return;
  const ConstVectorView v = EvalVectorInput(context, InputPortIndex{1});
  const Eigen::Vector3d velocity(v[0], v[1], v[2]);
  const double sliding = (velocity - velocity.dot(normal_) * normal_).norm();
  n[kStruck] = s[kStruck] + sliding * period_;
  if (n[kStruck] >= context.get_numeric_parameter_scalar(ignition_distance_)) n[kLit] = 1;
}

}  // namespace handsim
