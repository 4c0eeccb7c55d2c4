#include "plants/robots/rigid_body_tree_plant.h"

#include <Eigen/Geometry>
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
    : model_(std::move(model)),
      n_(model_->num_joints()),
      saturate_effort_(options.saturate_effort),
      floating_(options.floating_base) {
  const RobotModel& m = *model_;
  const std::string who = "RigidBodyTreePlant(" + m.name() + ")";
  const int n = n_;
  const Vector q0 = SizedOrDefault(options.q0, Vector::Zero(n), "q0", who);
  const Vector qd0 = SizedOrDefault(options.qd0, Vector::Zero(n), "qd0", who);
  const Vector damping = SizedOrDefault(options.damping, m.damping(), "damping", who);

  gravity_ = DeclareNumericParameter(
      MakeParameterSpec("gravity", Vector(options.gravity), "m/s^2", -100, 100,
                        floating_ ? "gravity in the world frame" : "gravity in the base frame"));
  damping_ = DeclareNumericParameter(MakeParameterSpec("damping", damping, "N*m*s/rad", 0,
                                                       kInfinity, "viscous damping per joint"));
  lower_ = DeclareNumericParameter(
      MakeParameterSpec("lower_limits", m.lower_limits(), "rad", -kInfinity, kInfinity,
                        "lower position limit per joint (m for a prismatic joint); -inf: none"));
  upper_ = DeclareNumericParameter(
      MakeParameterSpec("upper_limits", m.upper_limits(), "rad", -kInfinity, kInfinity,
                        "upper position limit per joint (m for a prismatic joint); inf: none"));
  limit_stiffness_ =
      DeclareNumericParameter("limit_stiffness", options.limit_stiffness, "N*m/rad", 0, 1e9,
                              "stiffness of the one-sided spring beyond a joint limit");
  limit_damping_ = DeclareNumericParameter("limit_damping", options.limit_damping, "N*m*s/rad", 0,
                                           1e9, "damping beyond a joint limit");
  effort_ = DeclareNumericParameter(
      MakeParameterSpec("effort_limits", m.effort_limits(), "N*m", 0, kInfinity,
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

  Vector x0(2 * n + (floating_ ? 13 : 0));
  x0.head(2 * n) << q0, qd0;
  if (floating_) {
    Vector pose0(7), twist0 = Vector::Zero(6);
    pose0 << 0, 0, 0, 1, 0, 0, 0;
    if (options.base_pose0.size() != 0) {
      if (options.base_pose0.size() != 7)
        throw DiagramError(who + ": base_pose0 must be [p (3); w, x, y, z (4)], got " +
                           std::to_string(options.base_pose0.size()) + " values");
      pose0 = options.base_pose0;
      const double norm = pose0.tail<4>().norm();
      if (!(norm > 0) || !std::isfinite(norm))
        throw DiagramError(who + ": base_pose0's quaternion must be nonzero and finite");
      pose0.tail<4>() /= norm;
    }
    if (options.base_twist0.size() != 0) {
      if (options.base_twist0.size() != 6)
        throw DiagramError(who + ": base_twist0 must be [v_b; w_b] (6), got " +
                           std::to_string(options.base_twist0.size()) + " values");
      twist0 = options.base_twist0;
    }
    x0.segment(2 * n, 7) = pose0;
    x0.tail(6) = twist0;
  } else if (options.base_pose0.size() != 0 || options.base_twist0.size() != 0) {
    throw DiagramError(who + ": base_pose0 and base_twist0 need floating_base = true");
  }
  DeclareContinuousState(x0);
  if (!(options.reset_period >= 0) || !std::isfinite(options.reset_period))
    throw DiagramError(who + ": reset_period must be finite and >= 0");
  if (options.reset_period > 0) {
    x0_ = x0;
    DeclarePeriodicUnrestrictedUpdateEvent(options.reset_period, options.reset_period,
                                           &RigidBodyTreePlant::ResetToStart);
  }
  const OutputPort& state = DeclareVectorOutputPort("state", 2 * n, &RigidBodyTreePlant::CalcState,
                                                    DependsOn::NoInputs());
  DeclareVectorOutputSlice("q", state, 0, n);
  DeclareVectorOutputSlice("qd", state, n, n);

  std::vector<int> indices;
  for (const std::string& link : evaluation_links_) indices.push_back(m.FrameIndex(link));
  const int nu = n + (floating_ ? 6 : 0);  // generalized velocities
  // Every member initialised in place: Eigen's sized LLT leaves its info unset, so moving one
  // (as an assignment would) reads an indeterminate value (UBSan).
  RigidBodyTreeTerms model_terms{m.MakeEvaluation(indices, floating_), Eigen::LLT<Matrix>(nu),
                                 Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Vector()};
  model_terms.mass_factor.compute(Matrix::Identity(nu, nu));  // sized now, not in the first step
  if (floating_) model_terms.generalized_force = Vector::Zero(nu);
  terms_port_ = DeclareAbstractOutputPort("rigid_body_terms", std::move(model_terms),
                                          &RigidBodyTreePlant::CalcTerms, DependsOn::NoInputs())
                    .index();
  DeclareVectorOutputPort("gravity_torque", n, &RigidBodyTreePlant::CalcGravityTorque,
                          DependsOn::NoInputs());
  if (floating_) {
    DeclareVectorOutputPort("base_pose", 7, &RigidBodyTreePlant::CalcBasePose,
                            DependsOn::NoInputs());
    DeclareVectorOutputPort("base_velocity", 6, &RigidBodyTreePlant::CalcBaseVelocity,
                            DependsOn::NoInputs());
  }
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
  const Eigen::Vector3d gravity(g[0], g[1], g[2]);
  if (!floating_) {
    model_->Evaluate(x, x + n_, gravity, true, &terms->evaluation);
    terms->mass_factor.compute(terms->evaluation.mass);
    return;
  }
  const double* base = x + 2 * n_;
  terms->base_position = Eigen::Vector3d(base[0], base[1], base[2]);
  // The integrated quaternion drifts off unit length slowly; its direction is the rotation.
  terms->base_rotation =
      Eigen::Quaterniond(base[3], base[4], base[5], base[6]).normalized().toRotationMatrix();
  const Eigen::Vector3d gravity_in_base = terms->base_rotation.transpose() * gravity;
  RobotEvaluation& e = terms->evaluation;
  model_->EvaluateFloatingBase(x, x + n_, base + 7, gravity_in_base, &e);
  terms->mass_factor.compute(e.floating_mass);
}

const RigidBodyTreeTerms& RigidBodyTreePlant::Terms(const Context& context) const {
  return context.EvalAbstractOutput(terms_port_).get<RigidBodyTreeTerms>();
}

template <class Bias>
void RigidBodyTreePlant::JointForces(const Context& context, const double* q, const double* qd,
                                     Bias bias, double* force) const {
  const ConstVectorView tau = EvalVectorInput(context, InputPortIndex(0));
  const ConstVectorView damping = context.get_numeric_parameter(damping_);
  const ConstVectorView effort = context.get_numeric_parameter(effort_);
  LimitTorque(context, q, qd, force);
  for (int i = 0; i < n_; ++i) {
    const double t = saturate_effort_ ? std::clamp(tau[i], -effort[i], effort[i]) : tau[i];
    force[i] += bias(t, i) - damping[i] * qd[i];
  }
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
    if (q[i] > upper[i])
      t = -k * (q[i] - upper[i]) - d * std::max(qd[i], 0.0);
    else if (q[i] < lower[i])
      t = k * (lower[i] - q[i]) - d * std::min(qd[i], 0.0);
    tau[i] = t;
  }
}

void RigidBodyTreePlant::DoCalcTimeDerivatives(const Context& context,
                                               VectorView derivatives) const {
  if (floating_) {
    FloatingDerivatives(context, derivatives);
    return;
  }
  const int n = n_;
  const double* x = context.get_continuous_state().data();
  const double* q = x;
  const double* qd = x + n;
  const RigidBodyTreeTerms& terms = Terms(context);
  const RobotEvaluation& e = terms.evaluation;
  double* qdd = derivatives.data() + n;
  JointForces(
      context, q, qd, [&e](double t, int i) { return t - e.coriolis[i] - e.gravity[i]; }, qdd);
  for (int i = 0; i < n; ++i) derivatives[i] = qd[i];
  for (std::size_t w = 0; w < wrench_frame_.size(); ++w) {
    const ConstVectorView wrench =
        EvalVectorInput(context, InputPortIndex(1 + static_cast<int>(w)));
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

void RigidBodyTreePlant::FloatingDerivatives(const Context& context, VectorView derivatives) const {
  const int n = n_;
  const double* x = context.get_continuous_state().data();
  const double* q = x;
  const double* qd = x + n;
  const double* base = x + 2 * n;
  const Eigen::Map<const Eigen::Vector3d> v_b(base + 7), w_b(base + 10);
  const RigidBodyTreeTerms& terms = Terms(context);
  const RobotEvaluation& e = terms.evaluation;
  const Eigen::Matrix3d& R = terms.base_rotation;
  double* joint_force = derivatives.data() + n;  // qdd's slot holds the joints' forces first
  JointForces(
      context, q, qd, [&e](double t, int i) { return t - e.floating_bias[6 + i]; }, joint_force);
  for (int i = 0; i < n; ++i) derivatives[i] = qd[i];
  Eigen::Matrix<double, 6, 1> base_force = -e.floating_bias.head<6>();
  for (std::size_t w = 0; w < wrench_frame_.size(); ++w) {
    const ConstVectorView wrench =
        EvalVectorInput(context, InputPortIndex(1 + static_cast<int>(w)));
    const RobotEvaluation::FrameState& f = e.frames[wrench_frame_[w]];
    // The world-axes wrench at the frame's origin in the root's axes.
    const Eigen::Vector3d force = R.transpose() * Eigen::Vector3d(wrench[0], wrench[1], wrench[2]);
    const Eigen::Vector3d moment = R.transpose() * Eigen::Vector3d(wrench[3], wrench[4], wrench[5]);
    for (int i = 0; i < n; ++i)
      joint_force[i] +=
          f.jacobian.col(i).head<3>().dot(force) + f.jacobian.col(i).tail<3>().dot(moment);
    base_force.head<3>() += force;
    base_force.tail<3>() += moment + f.position.cross(force);
  }
  // Solve M u' = F with F = [base_force; joint_force] in the model's order (base first).
  Vector& rhs = terms.generalized_force;
  rhs.head<6>() = base_force;
  rhs.tail(n) = Eigen::Map<const Eigen::VectorXd>(joint_force, n);
  double* base_dot = derivatives.data() + 2 * n;
  if (terms.mass_factor.info() != Eigen::Success) {
    for (int i = n; i < 2 * n + 13; ++i) derivatives[i] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  terms.mass_factor.solveInPlace(rhs);
  Eigen::Map<Eigen::VectorXd>(derivatives.data() + n, n) = rhs.tail(n);
  Eigen::Map<Eigen::Vector3d> position_dot(base_dot);
  position_dot = R * v_b;  // p' in world axes
  // q' = q (0, w_b) / 2 for the root's quaternion q = (w, x, y, z), w_b in its own axes.
  const double qw = base[3], qx = base[4], qy = base[5], qz = base[6];
  base_dot[3] = 0.5 * (-qx * w_b.x() - qy * w_b.y() - qz * w_b.z());
  base_dot[4] = 0.5 * (qw * w_b.x() + qy * w_b.z() - qz * w_b.y());
  base_dot[5] = 0.5 * (qw * w_b.y() + qz * w_b.x() - qx * w_b.z());
  base_dot[6] = 0.5 * (qw * w_b.z() + qx * w_b.y() - qy * w_b.x());
  Eigen::Map<Eigen::Matrix<double, 6, 1>>(base_dot + 7) = rhs.head<6>();
}

void RigidBodyTreePlant::CalcBasePose(const Context& context, VectorView y) const {
  const double* base = context.get_continuous_state().data() + 2 * n_;
  y.head<3>() = Eigen::Map<const Eigen::Vector3d>(base);
  y.tail<4>() = Eigen::Map<const Eigen::Vector4d>(base + 3).normalized();
}

void RigidBodyTreePlant::CalcBaseVelocity(const Context& context, VectorView y) const {
  const double* twist = context.get_continuous_state().data() + 2 * n_ + 7;
  const Eigen::Matrix3d& R = Terms(context).base_rotation;
  y.head<3>() = R * Eigen::Map<const Eigen::Vector3d>(twist);
  y.tail<3>() = R * Eigen::Map<const Eigen::Vector3d>(twist + 3);
}

void RigidBodyTreePlant::CalcState(const Context& context, VectorView y) const {
  y = context.get_continuous_state().head(2 * n_);
}

void RigidBodyTreePlant::CalcGravityTorque(const Context& context, VectorView y) const {
  y = Terms(context).evaluation.gravity;
}

void RigidBodyTreePlant::CalcFrame(const Context& context, int k, VectorView y) const {
  const RigidBodyTreeTerms& terms = Terms(context);
  const RobotEvaluation::FrameState& f = terms.evaluation.frames[k];
  if (floating_) {
    // From the root's axes to the world's.
    const Eigen::Matrix3d& R = terms.base_rotation;
    y.segment<3>(0) = terms.base_position + R * f.position;
    for (int c = 0; c < 3; ++c) y.segment<3>(3 + 3 * c) = R * f.rotation.col(c);
    y.segment<3>(12) = R * f.velocity.head<3>();
    y.segment<3>(15) = R * f.velocity.tail<3>();
    for (int j = 0; j < n_; ++j) {
      y.segment<3>(18 + 6 * j) = R * f.jacobian.col(j).head<3>();
      y.segment<3>(21 + 6 * j) = R * f.jacobian.col(j).tail<3>();
    }
    return;
  }
  y.segment<3>(0) = f.position;
  for (int c = 0; c < 3; ++c) y.segment<3>(3 + 3 * c) = f.rotation.col(c);
  y.segment<6>(12) = f.velocity;
  std::copy(f.jacobian.data(), f.jacobian.data() + 6 * n_, y.data() + 18);
}

void RigidBodyTreePlant::ResetToStart(const Context&, State* state) const {
  state->get_mutable_continuous_state() = x0_;
}

}  // namespace handsim
