#include "blocks/control/pose_spring_damper.h"

#include <Eigen/Geometry>

#include "blocks/control/orientation_error.h"

namespace handsim {

PoseSpringDamper::PoseSpringDamper(const PoseSpringDamperOptions& o) {
  if (o.stiffness.size() != 6 || o.damping.size() != 6)
    throw DiagramError("PoseSpringDamper: stiffness and damping need 6 values each");
  if (o.reference.size() != 7 || !(o.reference.tail<4>().norm() > 0))
    throw DiagramError("PoseSpringDamper: reference must be [p (3); w, x, y, z (4)], nonzero");
  stiffness_ = DeclareNumericParameter(
      MakeParameterSpec("stiffness", o.stiffness, "N/m", 0, kInfinity,
                        "diagonal stiffness in the reference's axes (N/m x3, N*m/rad x3)"));
  damping_ = DeclareNumericParameter(
      MakeParameterSpec("damping", o.damping, "N*s/m", 0, kInfinity,
                        "diagonal damping in the reference's axes (N*s/m x3, N*m*s/rad x3)"));
  reference_ = DeclareNumericParameter(
      MakeParameterSpec("reference", o.reference, "m", -kInfinity, kInfinity,
                        "the pose held: p (3) and the quaternion w, x, y, z (4)"));
  DeclareVectorInputPort("pose", 7);
  DeclareVectorInputPort("velocity", 6);
  DeclareVectorOutputPort("wrench", 6, &PoseSpringDamper::CalcWrench);
}

void PoseSpringDamper::CalcWrench(const Context& context, VectorView wrench) const {
  const ConstVectorView pose = EvalVectorInput(context, InputPortIndex(0));
  const ConstVectorView velocity = EvalVectorInput(context, InputPortIndex(1));
  const ConstVectorView k = context.get_numeric_parameter(stiffness_);
  const ConstVectorView d = context.get_numeric_parameter(damping_);
  const ConstVectorView ref = context.get_numeric_parameter(reference_);
  const Eigen::Matrix3d R_r =
      Eigen::Quaterniond(ref[3], ref[4], ref[5], ref[6]).normalized().toRotationMatrix();
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(pose[3], pose[4], pose[5], pose[6]).normalized().toRotationMatrix();
  const Eigen::Vector3d e_p = R_r.transpose() * (pose.head<3>() - ref.head<3>());
  const Eigen::Vector3d v = R_r.transpose() * velocity.head<3>();
  const Eigen::Vector3d e_R = R_r.transpose() * OrientationError(R, R_r);
  const Eigen::Vector3d w = R_r.transpose() * velocity.tail<3>();
  wrench.head<3>() = -(R_r * (k.head<3>().cwiseProduct(e_p) + d.head<3>().cwiseProduct(v)));
  wrench.tail<3>() = R_r * (k.tail<3>().cwiseProduct(e_R) - d.tail<3>().cwiseProduct(w));
}

}  // namespace handsim
