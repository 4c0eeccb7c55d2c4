#include "plants/robots/bulb_in_socket.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "framework/check.h"

namespace handsim {

BulbInSocket::BulbInSocket(const BulbInSocketOptions& o)
    : centre_(o.centre), axis_(o.axis), orientation_(o.orientation.normalized()) {
  HANDSIM_THROW_UNLESS(std::abs(o.axis.norm() - 1) <= 1e-9, *this,
                       "axis must be a unit vector; its norm is " + FormatNumber(o.axis.norm()));
  inertia_ =
      DeclarePositiveParameter("inertia", o.inertia, "kg*m^2", "moment of inertia about the axis");
  max_angle_ = DeclarePositiveParameter("max_angle", o.max_angle, "rad",
                                        "angle at which the bulb is seated (phi = 1)");
  run_torque_ = DeclareNumericParameter("run_torque", o.run_torque, "N*m", 0, 10,
                                        "resistance while the thread runs (phi <= break_point)");
  seat_torque_ =
      DeclareNumericParameter("seat_torque", o.seat_torque, "N*m", 0, 10, "resistance at phi = 1");
  ParameterSpec b{"break_point",
                  Matrix::Constant(1, 1, o.break_point),
                  "1",
                  0,
                  1,
                  "completion phi past which the resistance rises"};
  b.min_exclusive = b.max_exclusive = true;
  break_point_ = DeclareNumericParameter(std::move(b));
  pitch_ = DeclareNumericParameter("pitch", o.pitch, "m", 0, 0.1,
                                   "advance along -axis per turn screwed in");
  slip_speed_ = DeclarePositiveParameter("slip_speed", o.slip_speed, "rad/s",
                                         "speed scale of the regularised Coulomb resistance");
  stop_stiffness_ = DeclareNumericParameter("stop_stiffness", o.stop_stiffness, "N*m/rad", 0, 1e6,
                                            "stiffness of the seat past theta_max");
  DeclareVectorInputPort("contact_wrench", 6);
  DeclareVectorInputPort("external_wrench", 6);
  DeclareContinuousState(Eigen::Vector2d::Zero());
  DeclareVectorOutputPort("pose", 7, &BulbInSocket::CalcPose, DependsOn::NoInputs());
  DeclareVectorOutputPort("velocity", 6, &BulbInSocket::CalcVelocity, DependsOn::NoInputs());
  DeclareVectorOutputPort(
      "angle", 1, [](const Context& c, VectorView y) { y[0] = c.get_continuous_state()[0]; },
      DependsOn::NoInputs());
  DeclareVectorOutputPort(
      "completion", 1,
      [this](const Context& c, VectorView y) {
        y[0] = c.get_continuous_state()[0] / c.get_numeric_parameter_scalar(max_angle_);
      },
      DependsOn::NoInputs());
  DeclareVectorOutputPort(
      "resistance", 1,
      [this](const Context& c, VectorView y) { y[0] = Resistance(c, c.get_continuous_state()[0]); },
      DependsOn::NoInputs());
}

double BulbInSocket::Resistance(const Context& context, double theta) const {
  const double phi = theta / context.get_numeric_parameter_scalar(max_angle_);
  const double run = context.get_numeric_parameter_scalar(run_torque_);
  const double b = context.get_numeric_parameter_scalar(break_point_);
  if (phi <= b) return run;
  const double s = std::min(1.0, (phi - b) / (1 - b));
  return run + (context.get_numeric_parameter_scalar(seat_torque_) - run) * s * s;
}

void BulbInSocket::DoCalcTimeDerivatives(const Context& context, VectorView d) const {
  const ConstVectorView x = context.get_continuous_state();
  const ConstVectorView a = EvalVectorInput(context, InputPortIndex(0)),
                        b = EvalVectorInput(context, InputPortIndex(1));
  double axial = 0;
  for (int i = 0; i < 3; ++i) axial += (a[3 + i] + b[3 + i]) * axis_[i];
  const double theta = x[0], omega = x[1];
  double torque = axial - Resistance(context, theta) *
                              std::tanh(omega / context.get_numeric_parameter_scalar(slip_speed_));
  const double past = theta - context.get_numeric_parameter_scalar(max_angle_);
  if (past > 0) torque -= context.get_numeric_parameter_scalar(stop_stiffness_) * past;
  d[0] = omega;
  d[1] = torque / context.get_numeric_parameter_scalar(inertia_);
}

void BulbInSocket::CalcPose(const Context& context, VectorView pose) const {
  const double theta = context.get_continuous_state()[0];
  const double advance =
      context.get_numeric_parameter_scalar(pitch_) * theta / (2 * std::numbers::pi);
  pose.head<3>() = centre_ - advance * axis_;
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(theta, axis_)) * orientation_;
  pose[3] = q.w();
  pose[4] = q.x();
  pose[5] = q.y();
  pose[6] = q.z();
}

void BulbInSocket::CalcVelocity(const Context& context, VectorView velocity) const {
  const double omega = context.get_continuous_state()[1];
  const double rate = context.get_numeric_parameter_scalar(pitch_) / (2 * std::numbers::pi);
  velocity.head<3>() = -rate * omega * axis_;
  velocity.tail<3>() = omega * axis_;
}

}  // namespace handsim
