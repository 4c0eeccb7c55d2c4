// The rotation error of an impedance law, shared by the Cartesian and the object-level
// controllers (papers 002 and 004 represent orientations as unit quaternions).
#pragma once

#include <Eigen/Geometry>

namespace handsim {

/// The turn from orientation R to the set point R_d as a vector in base axes: with (eta, eps) the
/// unit quaternion of R_d R^T, e_R = 2 sign(eta) eps = 2 sin(theta / 2) * axis, the shorter way
/// round. It is theta * axis for small errors and grows up to 180 degrees, where the sum of
/// cross products 1/2 sum_i r_i x r_d,i (= sin(theta) * axis) falls back to zero. Allocates
/// nothing.
inline Eigen::Vector3d OrientationError(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_d) {
  const Eigen::Matrix3d turn = R_d * R.transpose();
  const Eigen::Quaterniond q(turn);
  return (q.w() < 0 ? -2.0 : 2.0) * q.vec();
}

}  // namespace handsim
