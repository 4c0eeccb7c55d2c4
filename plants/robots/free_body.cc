#include "plants/robots/free_body.h"

#include <string>

#include "framework/check.h"

namespace handsim {

FreeBody::FreeBody(const FreeBodyOptions& o) {
  const Eigen::Vector3d& I = o.inertia;
  const bool unphysical =
      !(I.minCoeff() > 0) || I[0] + I[1] < I[2] || I[1] + I[2] < I[0] || I[0] + I[2] < I[1];
  HANDSIM_THROW_UNLESS(
      !unphysical, *this,
      "inertia must be positive principal moments obeying the triangle inequality, got " +
          FormatNumber(I[0]) + ", " + FormatNumber(I[1]) + ", " + FormatNumber(I[2]) + " kg*m^2");
  mass_ = DeclarePositiveParameter("mass", o.mass, "kg", "mass of the object");
  inertia_ =
      DeclareNumericParameter(MakeParameterSpec("inertia", Vector(I), "kg*m^2", 0, kInfinity,
                                                "principal moments of inertia, body axes", true));
  gravity_ = DeclareNumericParameter(
      MakeParameterSpec("gravity", Vector(o.gravity), "m/s^2", -100, 100, "gravity, world axes"));
  DeclareVectorInputPort("contact_wrench", 6);
  DeclareVectorInputPort("external_wrench", 6);
  Vector x0 = Vector::Zero(13);
  x0.head(3) = o.position;
  const Eigen::Quaterniond q = o.orientation.normalized();
  x0.segment(3, 4) << q.w(), q.x(), q.y(), q.z();
  DeclareContinuousState(x0);
  DeclareVectorOutputPort("pose", 7, &FreeBody::CalcPose, DependsOn::NoInputs());
  DeclareVectorOutputPort("velocity", 6, &FreeBody::CalcVelocity, DependsOn::NoInputs());
}

void FreeBody::DoCalcTimeDerivatives(const Context& context, VectorView d) const {
  const ConstVectorView x = context.get_continuous_state();
  const Eigen::Quaterniond q = Eigen::Quaterniond(x[3], x[4], x[5], x[6]).normalized();
  const Eigen::Vector3d v = x.segment<3>(7), w = x.segment<3>(10);
  const ConstVectorView a = EvalVectorInput(context, InputPortIndex(0)),
                        b = EvalVectorInput(context, InputPortIndex(1));
  const double m = context.get_numeric_parameter_scalar(mass_);
  const ConstVectorView Ib = context.get_numeric_parameter(inertia_);
  const ConstVectorView g = context.get_numeric_parameter(gravity_);
  d.segment<3>(0) = v;
  // q' = 1/2 (0, w) q for w in world axes.
  const Eigen::Quaterniond wq(0, w.x(), w.y(), w.z());
  const Eigen::Quaterniond qdot = wq * q;
  d[3] = 0.5 * qdot.w();
  d[4] = 0.5 * qdot.x();
  d[5] = 0.5 * qdot.y();
  d[6] = 0.5 * qdot.z();
  for (int i = 0; i < 3; ++i) d[7 + i] = (a[i] + b[i]) / m + g[i];
  // Euler's equations in world axes, I = R diag(Ib) R^T.
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Matrix3d I = R * Eigen::Vector3d(Ib[0], Ib[1], Ib[2]).asDiagonal() * R.transpose();
  const Eigen::Vector3d tau(a[3] + b[3], a[4] + b[4], a[5] + b[5]);
  d.segment<3>(10) = I.ldlt().solve(tau - w.cross(I * w));
}

void FreeBody::CalcPose(const Context& context, VectorView pose) const {
  const ConstVectorView x = context.get_continuous_state();
  pose.head(3) = x.head(3);
  const Eigen::Vector4d q = x.segment<4>(3);
  pose.tail(4) = q / q.norm();
}

void FreeBody::CalcVelocity(const Context& context, VectorView velocity) const {
  velocity = context.get_continuous_state().segment(7, 6);
}

}  // namespace handsim
