#include "blocks/control/object_impedance_controller.h"

#include <cmath>
#include <string>

#include "blocks/control/orientation_error.h"

namespace handsim {

namespace {
// Input indices.
constexpr int kXr = 6, kXdr = 7, kK = 8, kD = 9, kKg = 10, kL = 11, kFeedforward = 12;
}  // namespace

ObjectImpedanceController::ObjectImpedanceController(int num_joints, ImpedanceAxes axes)
    : n_(num_joints), axes_(axes) {
  if (num_joints < 1)
    throw DiagramError("ObjectImpedanceController: num_joints must be >= 1, got " +
                       std::to_string(num_joints));
  for (int i = 1; i <= 3; ++i) {
    DeclareVectorInputPort("frame_" + std::to_string(i), 18 + 6 * n_);
    DeclareVectorInputPort("point_" + std::to_string(i), 3);
  }
  DeclareVectorInputPort("x_r", 12);
  DeclareVectorInputPort("xd_r", 6);
  DeclareVectorInputPort("stiffness", 6);
  DeclareVectorInputPort("damping", 6);
  DeclareVectorInputPort("grasp_stiffness", 3);
  DeclareVectorInputPort("grasp_distance", 3);
  DeclareVectorInputPort("feedforward", n_);
  DeclareVectorOutputPort("torque", n_, &ObjectImpedanceController::CalcTorque);
  DeclareVectorOutputPort("virtual_frame", 12, &ObjectImpedanceController::CalcFrame);
}

ObjectImpedanceController::VirtualFrame ObjectImpedanceController::ComputeVirtualFrame(
    const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3) {
  VirtualFrame vf;
  vf.origin = (p1 + p2 + p3) / 3;
  const Eigen::Vector3d rx = (p3 - p1).normalized();
  const Eigen::Vector3d rz = (p2 - p1).cross(rx).normalized();
  vf.rotation.col(0) = rx;
  vf.rotation.col(1) = rz.cross(rx);
  vf.rotation.col(2) = rz;
  return vf;
}

void ObjectImpedanceController::CalcFrame(const Context& context, VectorView frame) const {
  const VirtualFrame vf = ComputeVirtualFrame(EvalVectorInput(context, InputPortIndex{1}),
                                              EvalVectorInput(context, InputPortIndex{3}),
                                              EvalVectorInput(context, InputPortIndex{5}));
  frame.head<3>() = vf.origin;
  for (int c = 0; c < 3; ++c) frame.segment<3>(3 + 3 * c) = vf.rotation.col(c);
}

void ObjectImpedanceController::CalcTorque(const Context& context, VectorView tau) const {
  Eigen::Vector3d p[3], v[3];
  const double* J[3];
  for (int i = 0; i < 3; ++i) {
    const ConstVectorView frame = EvalVectorInput(context, InputPortIndex{2 * i});
    p[i] = EvalVectorInput(context, InputPortIndex{2 * i + 1});
    v[i] = frame.segment<3>(12);
    J[i] = frame.data() + 18;
  }
  const VirtualFrame vf = ComputeVirtualFrame(p[0], p[1], p[2]);
  // The VF's motion: the mean velocity, and the angular velocity of the least-squares rigid
  // motion of the points about their centroid, A w = sum r_i x (v_i - v_o),
  // A = sum (|r_i|^2 I - r_i r_i^T).
  const Eigen::Vector3d vo = (v[0] + v[1] + v[2]) / 3;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Vector3d r[3];
  for (int i = 0; i < 3; ++i) {
    r[i] = p[i] - vf.origin;
    A += r[i].squaredNorm() * Eigen::Matrix3d::Identity() - r[i] * r[i].transpose();
    b += r[i].cross(v[i] - vo);
  }
  const Eigen::LDLT<Eigen::Matrix3d> A_factor(A);
  const Eigen::Vector3d wo = A_factor.solve(b);
  // Eq 4: f_o = D (xd_r - xd) + K (x_r - x); the rotation error in base axes from the
  // quaternion of R_r R^T (OrientationError).
  const ConstVectorView xr = EvalVectorInput(context, InputPortIndex{kXr});
  const ConstVectorView xdr = EvalVectorInput(context, InputPortIndex{kXdr});
  const ConstVectorView K = EvalVectorInput(context, InputPortIndex{kK}),
                        D = EvalVectorInput(context, InputPortIndex{kD});
  const Eigen::Vector3d eR =
      OrientationError(vf.rotation, Eigen::Map<const Eigen::Matrix3d>(xr.data() + 3));
  Eigen::Vector3d e_p = Eigen::Map<const Eigen::Vector3d>(xr.data()) - vf.origin,
                  e_v = Eigen::Map<const Eigen::Vector3d>(xdr.data()) - vo, e_R = eR,
                  e_w = Eigen::Map<const Eigen::Vector3d>(xdr.data() + 3) - wo;
  const bool in_frame = axes_ == ImpedanceAxes::kVirtualFrame;
  if (in_frame) {  // the errors in the VF's axes, where K and D are diagonal
    e_p = vf.rotation.transpose() * e_p;
    e_v = vf.rotation.transpose() * e_v;
    e_R = vf.rotation.transpose() * e_R;
    e_w = vf.rotation.transpose() * e_w;
  }
  Eigen::Vector3d force, moment;
  for (int k = 0; k < 3; ++k) {
    force[k] = D[k] * e_v[k] + K[k] * e_p[k];
    moment[k] = D[3 + k] * e_w[k] + K[3 + k] * e_R[k];
  }
  if (in_frame) {
    force = vf.rotation * force;
    moment = vf.rotation * moment;
  }
  // Least-norm sharing: f_i = force / 3 + a x r_i with A a = moment (sum r_i = 0, so the
  // moments of force / 3 and the forces of a x r_i vanish).
  const Eigen::Vector3d a = A_factor.solve(moment);
  const ConstVectorView kg = EvalVectorInput(context, InputPortIndex{kKg}),
                        L = EvalVectorInput(context, InputPortIndex{kL});
  tau = EvalVectorInput(context, InputPortIndex{kFeedforward});
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d f = force / 3 + a.cross(r[i]);
    const Eigen::Vector3d dp = vf.origin - p[i];
    const double distance = dp.norm();
    if (distance > 0) f += kg[i] * (distance - L[i]) * dp / distance;  // eq 5
    for (int j = 0; j < n_; ++j) {
      const double* column = J[i] + 6 * j;
      tau[j] += column[0] * f[0] + column[1] * f[1] + column[2] * f[2];  // eq 6
    }
  }
}

}  // namespace handsim
