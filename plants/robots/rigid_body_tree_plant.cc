#include "plants/robots/rigid_body_tree_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace handsim {
namespace {

Vector SizedOrDefault(const Vector& v, const Vector& fallback, const char* name,
                      const std::string& who) {
  if (v.size() == 0) return fallback;
  if (v.size() != fallback.size())
    throw DiagramError(who + ": " + name + " must have one entry per joint (" +
                       std::to_string(fallback.size()) + "), got " + std::to_string(v.size()));
  return v;
}

}  // namespace

RigidBodyTreePlant::RigidBodyTreePlant(std::shared_ptr<const RobotModel> model,
                                       RigidBodyTreeOptions options)
    : model_(std::move(model)), n_(model_->num_joints()), saturate_effort_(options.saturate_effort) {
  const RobotModel& m = *model_;
  const std::string who = "RigidBodyTreePlant(" + m.name() + ")";
  const int n = n_;
  const Vector q0 = SizedOrDefault(options.q0, Vector::Zero(n), "q0", who);
  const Vector qd0 = SizedOrDefault(options.qd0, Vector::Zero(n), "qd0", who);
  const Vector damping = SizedOrDefault(options.damping, m.damping(), "damping", who);

  gravity_ = DeclareNumericParameter(MakeParameterSpec(
      "gravity", Vector(options.gravity), "m/s^2", -100, 100, "gravity in the base frame"));
  damping_ = DeclareNumericParameter(MakeParameterSpec("damping", damping, "N*m*s/rad", 0,
                                                       kInfinity, "viscous damping per joint"));
  lower_ = DeclareNumericParameter(MakeParameterSpec(
      "lower_limits", m.lower_limits(), "rad", -kInfinity, kInfinity,
      "lower position limit per joint (m for a prismatic joint); -inf: none"));
  upper_ = DeclareNumericParameter(MakeParameterSpec(
      "upper_limits", m.upper_limits(), "rad", -kInfinity, kInfinity,
      "upper position limit per joint (m for a prismatic joint); inf: none"));
  limit_stiffness_ = DeclareNumericParameter(
      "limit_stiffness", options.limit_stiffness, "N*m/rad", 0, 1e9,
      "stiffness of the one-sided spring beyond a joint limit");
  limit_damping_ = DeclareNumericParameter("limit_damping", options.limit_damping, "N*m*s/rad",
                                           0, 1e9, "damping beyond a joint limit");
  effort_ = DeclareNumericParameter(MakeParameterSpec(
      "effort_limits", m.effort_limits(), "N*m", 0, kInfinity,
      "largest torque each actuator gives (N for a prismatic joint)", true));

  DeclareVectorInputPort("torque", n);
  for (const std::string& link : options.frames) {
    m.FrameIndex(link);  // unknown names throw, naming the links there are
    if (std::count(options.frames.begin(), options.frames.end(), link) > 1)
      throw DiagramError(who + ": frame '" + link + "' is requested twice");
    evaluation_links_.push_back(link);
  }
  for (const std::string& link : options.wrench_frames) {
    m.FrameIndex(link);
    auto it = std::find(evaluation_links_.begin(), evaluation_links_.end(), link);
    if (it == evaluation_links_.end()) {
      evaluation_links_.push_back(link);
      it = evaluation_links_.end() - 1;
    }
    wrench_frame_.push_back(static_cast<int>(it - evaluation_links_.begin()));
    DeclareVectorInputPort("wrench_" + link, 6);
  }

  Vector x0(2 * n);
  x0 << q0, qd0;
  DeclareContinuousState(x0);
  const OutputPort& state =
      DeclareVectorOutputPort("state", 2 * n, &RigidBodyTreePlant::CalcState, DependsOn::NoInputs());
  DeclareVectorOutputSlice("q", state, 0, n);
  DeclareVectorOutputSlice("qd", state, n, n);

  std::vector<int> indices;
  for (const std::string& link : evaluation_links_) indices.push_back(m.FrameIndex(link));
  RigidBodyTreeTerms model_terms{m.MakeEvaluation(indices), Eigen::LLT<Matrix>(n)};
  model_terms.mass_factor.compute(Matrix::Identity(n, n));  // sized now, not in the first step
  terms_port_ = DeclareAbstractOutputPort("rigid_body_terms", std::move(model_terms),
                                          &RigidBodyTreePlant::CalcTerms, DependsOn::NoInputs())
                    .index();
  DeclareVectorOutputPort("gravity_torque", n, &RigidBodyTreePlant::CalcGravityTorque,
                          DependsOn::NoInputs());
  for (std::size_t k = 0; k < options.frames.size(); ++k) {
    const std::string& link = options.frames[k];
    const int kk = static_cast<int>(k);
    const OutputPort& whole = DeclareVectorOutputPort(
        link, 18 + 6 * n, [this, kk](const Context& c, VectorView y) { CalcFrame(c, kk, y); },
        DependsOn::NoInputs());
    DeclareVectorOutputSlice(link + "_position", whole, 0, 3);
    DeclareVectorOutputSlice(link + "_rotation", whole, 3, 9);
    DeclareVectorOutputSlice(link + "_velocity", whole, 12, 6);
    DeclareVectorOutputSlice(link + "_jacobian", whole, 18, 6 * n);
  }
}

int RigidBodyTreePlant::EvaluationFrame(const std::string& link) const {
  const auto it = std::find(evaluation_links_.begin(), evaluation_links_.end(), link);
  if (it == evaluation_links_.end())
    throw DiagramError("RigidBodyTreePlant(" + model_->name() + "): '" + link +
                       "' is not an exported frame");
  return static_cast<int>(it - evaluation_links_.begin());
}

void RigidBodyTreePlant::CalcTerms(const Context& context, RigidBodyTreeTerms* terms) const {
  const double* x = context.get_continuous_state().data();
  const ConstVectorView g = context.get_numeric_parameter(gravity_);
  model_->Evaluate(x, x + n_, Eigen::Vector3d(g[0], g[1], g[2]), true, &terms->evaluation);
  terms->mass_factor.compute(terms->evaluation.mass);
}

const RigidBodyTreeTerms& RigidBodyTreePlant::Terms(const Context& context) const {
  return context.EvalAbstractOutput(terms_port_).get<RigidBodyTreeTerms>();
}

void RigidBodyTreePlant::LimitTorque(const Context& context, const double* q, const double* qd,
                                     double* tau) const {
  const ConstVectorView lower = context.get_numeric_parameter(lower_);
  const ConstVectorView upper = context.get_numeric_parameter(upper_);
  const double k = context.get_numeric_parameter_scalar(limit_stiffness_);
  const double d = context.get_numeric_parameter_scalar(limit_damping_);
  for (int i = 0; i < n_; ++i) {
    // Beyond a limit: a spring pushing back and a damper that only resists going further in, so
    // that the stop never pulls the joint back towards itself.
    double t = 0;
    if (q[i] > upper[i]) t = -k * (q[i] - upper[i]) - d * std::max(qd[i], 0.0);
    else if (q[i] < lower[i]) t = k * (lower[i] - q[i]) - d * std::min(qd[i], 0.0);
    tau[i] = t;
  }
}

void RigidBodyTreePlant::DoCalcTimeDerivatives(const Context& context,
                                               VectorView derivatives) const {
  const int n = n_;
  const double* x = context.get_continuous_state().data();
  const double* q = x;
  const double* qd = x + n;
  const RigidBodyTreeTerms& terms = Terms(context);
  const RobotEvaluation& e = terms.evaluation;
  const ConstVectorView tau = EvalVectorInput(context, InputPortIndex(0));
  const ConstVectorView damping = context.get_numeric_parameter(damping_);
  const ConstVectorView effort = context.get_numeric_parameter(effort_);
  double* qdd = derivatives.data() + n;
  LimitTorque(context, q, qd, qdd);
  for (int i = 0; i < n; ++i) {
    const double t = saturate_effort_ ? std::clamp(tau[i], -effort[i], effort[i]) : tau[i];
    qdd[i] += t - e.coriolis[i] - e.gravity[i] - damping[i] * qd[i];
    derivatives[i] = qd[i];
  }
  for (std::size_t w = 0; w < wrench_frame_.size(); ++w) {
    const ConstVectorView wrench = EvalVectorInput(context, InputPortIndex(1 + static_cast<int>(w)));
    const Matrix& J = e.frames[wrench_frame_[w]].jacobian;
    for (int i = 0; i < n; ++i) {
      double s = 0;
      for (int r = 0; r < 6; ++r) s += J(r, i) * wrench[r];
      qdd[i] += s;
    }
  }
  Eigen::Map<Eigen::VectorXd> acceleration(qdd, n);
  // M is positive definite for a validated model (every moving body has mass and inertia); a
  // failed factorisation means a state far outside reason: NaN stops the integrator with it.
  if (terms.mass_factor.info() != Eigen::Success) {
    acceleration.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  terms.mass_factor.solveInPlace(acceleration);
}

void RigidBodyTreePlant::CalcState(const Context& context, VectorView y) const {
  y = context.get_continuous_state();
}

void RigidBodyTreePlant::CalcGravityTorque(const Context& context, VectorView y) const {
  y = Terms(context).evaluation.gravity;
}

void RigidBodyTreePlant::CalcFrame(const Context& context, int k, VectorView y) const {
  const RobotEvaluation::FrameState& f = Terms(context).evaluation.frames[k];
  y.segment<3>(0) = f.position;
  for (int c = 0; c < 3; ++c) y.segment<3>(3 + 3 * c) = f.rotation.col(c);
  y.segment<6>(12) = f.velocity;
  std::copy(f.jacobian.data(), f.jacobian.data() + 6 * n_, y.data() + 18);
}

}  // namespace handsim
