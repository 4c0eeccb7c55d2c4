#include "plants/robots/variable_stiffness_joints.h"

#include <algorithm>
#include <string>

namespace handsim {

VariableStiffnessJoints::VariableStiffnessJoints(const VariableStiffnessOptions& o)
    : n_(static_cast<int>(o.stiffness_table.rows())),
      k_(static_cast<int>(o.stiffness_table.cols())),
      group_(o.group) {
  const std::string who = "VariableStiffnessJoints: ";
  if (n_ < 1 || k_ < 2)
    throw DiagramError(who + "stiffness_table must be n_joints x k with k >= 2 points, got " +
                       std::to_string(n_) + " x " + std::to_string(k_));
  if (static_cast<int>(group_.size()) != n_)
    throw DiagramError(who + "group must have one entry per joint (" + std::to_string(n_) +
                       "), got " + std::to_string(group_.size()));
  m_ = 0;
  for (const int g : group_) {
    if (g < 0) throw DiagramError(who + "group entries must be >= 0");
    m_ = std::max(m_, g + 1);
  }
  for (int j = 0; j < n_; ++j)
    for (int c = 1; c < k_; ++c)
      if (o.stiffness_table(j, c) < o.stiffness_table(j, c - 1))
        throw DiagramError(who + "row " + std::to_string(j) +
                           " of stiffness_table decreases: a higher setting must not be softer");
  const Vector damping = o.damping.size() == 0 ? Vector::Zero(n_) : o.damping;
  if (damping.size() != n_) throw DiagramError(who + "damping must have one entry per joint");
  if (o.fixed_table)
    fixed_ = o.stiffness_table;
  else
    table_ = DeclareNumericParameter(MakeParameterSpec(
        "stiffness_table", o.stiffness_table, "N*m/rad", 0, kInfinity,
        "feasible joint stiffness at evenly spaced settings s = 0 .. 1, one row per joint"));
  if (o.stiffness_only) {
    if (o.damping.size() != 0) throw DiagramError(who + "stiffness_only has no damping");
    s_ = DeclareVectorInputPort("s", m_).index();
  } else {
    damping_ = DeclareNumericParameter(MakeParameterSpec(
        "damping", damping, "N*m*s/rad", 0, kInfinity, "damping of each elastic element"));
    DeclareVectorInputPort("q", n_);
    DeclareVectorInputPort("qd", n_);
    DeclareVectorInputPort("theta", n_);
    s_ = DeclareVectorInputPort("s", m_).index();
    DeclareVectorOutputPort("torque", n_, &VariableStiffnessJoints::CalcTorque);
  }
  DeclareVectorOutputPort("stiffness", n_, &VariableStiffnessJoints::CalcStiffness,
                          DependsOn::Inputs({"s"}));
}

double VariableStiffnessJoints::Stiffness(const Context& context, int joint, double s) const {
  const ConstMatrixView table = fixed_.size() > 0
                                    ? ConstMatrixView(fixed_.data(), fixed_.rows(), fixed_.cols())
                                    : context.get_numeric_parameter_matrix(table_);
  const double x = std::clamp(s, 0.0, 1.0) * (k_ - 1);
  const int i = std::min(static_cast<int>(x), k_ - 2);
  const double f = x - i;
  return (1 - f) * table(joint, i) + f * table(joint, i + 1);
}

void VariableStiffnessJoints::CalcTorque(const Context& context, VectorView torque) const {
  const ConstVectorView q = EvalVectorInput(context, InputPortIndex(0));
  const ConstVectorView qd = EvalVectorInput(context, InputPortIndex(1));
  const ConstVectorView theta = EvalVectorInput(context, InputPortIndex(2));
  const ConstVectorView s = EvalVectorInput(context, s_);
  const ConstVectorView d = context.get_numeric_parameter(damping_);
  for (int j = 0; j < n_; ++j)
    torque[j] = Stiffness(context, j, s[group_[j]]) * (theta[j] - q[j]) - d[j] * qd[j];
}

void VariableStiffnessJoints::CalcStiffness(const Context& context, VectorView stiffness) const {
  const ConstVectorView s = EvalVectorInput(context, s_);
  for (int j = 0; j < n_; ++j) stiffness[j] = Stiffness(context, j, s[group_[j]]);
}

}  // namespace handsim
