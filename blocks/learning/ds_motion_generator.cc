#include "blocks/learning/ds_motion_generator.h"

#include <cmath>

#include "framework/check.h"

namespace handsim {

DsMotionGenerator::DsMotionGenerator(std::shared_ptr<const learning::StableDynamicalSystem> ds,
                                     const DsMotionOptions& options)
    : ds_(std::move(ds)), period_(options.period), rest_(options.rest), pour_(options.pour) {
  HANDSIM_THROW_UNLESS(ds_ != nullptr, *this, "the dynamical system is null");
  HANDSIM_THROW_UNLESS(ds_->dimension() == 3, *this,
                       "the dynamical system must be three-dimensional (a position), not " +
                           std::to_string(ds_->dimension()));
  HANDSIM_THROW_UNLESS(ds_->target().norm() == 0, *this,
                       "the dynamical system's target must be the origin: train it on positions "
                       "relative to the target (eq 13a); it is at " +
                           FormatNumber(ds_->target().norm()) + " m");
  HANDSIM_THROW_UNLESS(period_ > 0, *this, "period must be > 0 s, not " + FormatNumber(period_));
  for (const auto* q : {&rest_, &pour_})
    HANDSIM_THROW_UNLESS(std::abs(q->norm() - 1) <= 1e-9, *this,
                         std::string(q == &rest_ ? "rest" : "pour") +
                             " must be a unit quaternion; its norm is " + FormatNumber(q->norm()));
  // eq 14a as printed takes the long way round when r^a . r^b < 0; -r^b is the same
  // orientation, and with it the interpolation turns the bottle the shorter way.
  if (rest_.dot(pour_) < 0) pour_.coeffs() = -pour_.coeffs();
  kappa_ = DeclarePositiveParameter("kappa", options.kappa, "1/m^2",
                                    "how fast the orientation follows the distance to the "
                                    "target, w = exp(-kappa d^2) (eq 14b)");
  target_ = DeclareVectorInputPort("target", 3).index();
  position_ = DeclareVectorInputPort("position", 3).index();
  DeclareDiscreteState(Vector::Zero(3));
  DeclareVectorOutputPort("pose_d", 12, &DsMotionGenerator::CalcPose, DependsOn::AllInputs());
  DeclareVectorOutputPort("w", 1, &DsMotionGenerator::CalcWeight, DependsOn::AllInputs());
  DeclareInitializationDiscreteUpdateEvent(&DsMotionGenerator::Start);
  DeclarePeriodicDiscreteUpdateEvent(period_, 0.0, &DsMotionGenerator::Step);
}

void DsMotionGenerator::Start(const Context& context, DiscreteValues* next) const {
  // eq 13a: the motion starts where the end-effector is.
  next->get_mutable_vector() = EvalVectorInput(context, position_);
}

void DsMotionGenerator::Step(const Context& context, DiscreteValues* next) const {
  const ConstVectorView set_point = context.get_discrete_state();
  const ConstVectorView target = EvalVectorInput(context, target_);
  // eq 13d with the target's latest position, then eq 13b-c.
  const Eigen::Vector3d relative(set_point[0] - target[0], set_point[1] - target[1],
                                 set_point[2] - target[2]);
  Eigen::Vector3d velocity;
  ds_->Velocity(relative, velocity);
  VectorView n = next->get_mutable_vector();
  for (int i = 0; i < 3; ++i) n[i] = relative[i] + period_ * velocity[i] + target[i];
}

double DsMotionGenerator::Weight(const Context& context) const {
  const ConstVectorView target = EvalVectorInput(context, target_);
  const ConstVectorView position = EvalVectorInput(context, position_);
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += (position[i] - target[i]) * (position[i] - target[i]);
  return std::exp(-context.get_numeric_parameter_scalar(kappa_) * d2);  // eq 14b
}

void DsMotionGenerator::CalcPose(const Context& context, VectorView pose) const {
  const double w = Weight(context);
  // eq 14a: slerp from r^a to r^b by w; cos Omega = r^a . r^b >= 0 (see the constructor).
  const double cos_omega = std::min(1.0, rest_.dot(pour_));
  const double omega = std::acos(cos_omega), sin_omega = std::sin(omega);
  Eigen::Quaterniond r;
  if (sin_omega < 1e-12) {
    r = rest_;  // the two orientations coincide
  } else {
    r.coeffs() =
        (std::sin(omega * (1 - w)) * rest_.coeffs() + std::sin(omega * w) * pour_.coeffs()) /
        sin_omega;
  }
  pose.head<3>() = context.get_discrete_state();
  const Eigen::Matrix3d R = r.normalized().toRotationMatrix();
  for (int c = 0; c < 3; ++c) pose.segment<3>(3 + 3 * c) = R.col(c);
}

void DsMotionGenerator::CalcWeight(const Context& context, VectorView w) const {
  w[0] = Weight(context);
}

}  // namespace handsim
