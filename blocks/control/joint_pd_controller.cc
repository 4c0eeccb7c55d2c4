#include "blocks/control/joint_pd_controller.h"

#include <cmath>
#include <string>

#include "framework/check.h"

namespace handsim {

JointPdController::JointPdController(int num_joints, JointDamping damping, const Vector& nu)
    : n_(num_joints), damping_(damping) {
  if (num_joints < 1)
    throw DiagramError("JointPdController: num_joints must be >= 1, got " +
                       std::to_string(num_joints));
  if (nu.size() != 0 && (damping != JointDamping::kFromStiffness || nu.size() != n_))
    throw DiagramError("JointPdController: nu needs kFromStiffness and " + std::to_string(n_) +
                       " elements, got " + std::to_string(nu.size()));
  q_ = DeclareVectorInputPort("q", n_).index();
  qd_ = DeclareVectorInputPort("qd", n_).index();
  q_d_ = DeclareVectorInputPort("q_d", n_).index();
  qd_d_ = DeclareVectorInputPort("qd_d", n_).index();
  kp_ = DeclareVectorInputPort("kp", n_).index();
  if (damping_ == JointDamping::kInput) {
    kd_ = DeclareVectorInputPort("kd", n_).index();
  } else {
    // One factor per joint: critical damping of joint i needs nu_i = 2 sqrt(M_ii), and a
    // robot's joint inertias differ by 100x from shoulder to wrist.
    nu_ = DeclareNumericParameter(MakeParameterSpec(
        "nu", nu.size() != 0 ? nu : Vector::Constant(n_, 2.0), "kg^(1/2)*m", 0, kInfinity,
        "damping factor of paper 004 eq 6 per joint: D_i = nu_i K_i^1/2", true));
  }
  feedforward_ = DeclareVectorInputPort("feedforward", n_).index();
  DeclareVectorOutputPort("torque", n_, &JointPdController::CalcTorque);
}

void JointPdController::CalcTorque(const Context& context, VectorView torque) const {
  const ConstVectorView q = EvalVectorInput(context, q_), qd = EvalVectorInput(context, qd_);
  const ConstVectorView q_d = EvalVectorInput(context, q_d_),
                        qd_d = EvalVectorInput(context, qd_d_);
  const ConstVectorView kp = EvalVectorInput(context, kp_);
  const ConstVectorView ff = EvalVectorInput(context, feedforward_);
  if (damping_ == JointDamping::kInput) {
    const ConstVectorView kd = EvalVectorInput(context, kd_);
    for (int i = 0; i < n_; ++i)
      torque[i] = kp[i] * (q_d[i] - q[i]) + kd[i] * (qd_d[i] - qd[i]) + ff[i];
    return;
  }
  const ConstVectorView nu = context.get_numeric_parameter(nu_);
  for (int i = 0; i < n_; ++i) {
    HANDSIM_THROW_UNLESS(kp[i] >= 0, *this,
                         "input 'kp': joint " + std::to_string(i) + " stiffness " +
                             FormatNumber(kp[i]) + " N*m/rad must be >= 0");
    const double kd = nu[i] * std::sqrt(kp[i]);                            // paper 004 eq 6
    torque[i] = kp[i] * (q_d[i] - q[i]) + kd * (qd_d[i] - qd[i]) + ff[i];  // eq 5
  }
}

}  // namespace handsim
