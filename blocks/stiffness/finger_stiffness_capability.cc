#include "blocks/stiffness/finger_stiffness_capability.h"

#include <cmath>
#include <string>

namespace handsim {

FingerStiffnessCapability::FingerStiffnessCapability(const std::vector<CapabilityFinger>& fingers,
                                                     int num_joints,
                                                     const Eigen::Vector3d& direction)
    : fingers_(fingers) {
  const std::string who = "FingerStiffnessCapability: ";
  if (fingers_.empty()) throw DiagramError(who + "no fingers");
  if (!(direction.norm() > 0)) throw DiagramError(who + "the task direction is zero");
  direction_ = direction.normalized();
  for (const CapabilityFinger& f : fingers_) {
    if (f.jacobian.rows() != 3 || f.jacobian.cols() != static_cast<Eigen::Index>(f.joints.size()))
      throw DiagramError(who + "a finger's jacobian must be 3 x (its joints)");
    for (const int j : f.joints)
      if (j < 0 || j >= num_joints)
        throw DiagramError(who + "joint " + std::to_string(j) +
                           " is outside the input 'joint_stiffness' of size " +
                           std::to_string(num_joints));
  }
  DeclareVectorInputPort("joint_stiffness", num_joints);
  const int n = static_cast<int>(fingers_.size());
  const OutputPort& all =
      DeclareVectorOutputPort("all", n + 1, &FingerStiffnessCapability::CalcAll);
  DeclareVectorOutputSlice("sigma", all, 0, n);
  for (int i = 0; i < n; ++i)
    DeclareVectorOutputSlice("sigma_" + fingers_[static_cast<std::size_t>(i)].name, all, i, 1);
  DeclareVectorOutputSlice("collective_sigma", all, n, 1);
}

double FingerStiffnessCapability::Sigma(int finger, const ConstVectorView& k_q) const {
  const CapabilityFinger& f = fingers_[static_cast<std::size_t>(finger)];
  // Eq 5's compliance J K_q^-1 J^T, joint by joint (fixed-size: no allocation).
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < f.joints.size(); ++j) {
    const double k = k_q[f.joints[j]];
    if (!(k > 0))
      throw DiagramError("FingerStiffnessCapability '" + name() +
                         "': input 'joint_stiffness' must be > 0");
    const Eigen::Vector3d col = f.jacobian.col(static_cast<Eigen::Index>(j));
    c += col * col.transpose() / k;
  }
  // Eq 3: the radius of the ellipsoid {K u : |u| = 1} along x is 1 / |K^+ x| = 1 / |C x| when x
  // lies in the range of C (K = C^+ there); a direction with a component out of it gets 0.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);
  const double top = eig.eigenvalues().maxCoeff();
  for (int a = 0; a < 3; ++a)
    if (eig.eigenvalues()[a] <= 1e-10 * top &&
        std::abs(eig.eigenvectors().col(a).dot(direction_)) > 1e-9)
      return 0;
  return 1 / (c * direction_).norm();
}

void FingerStiffnessCapability::CalcAll(const Context& context, VectorView y) const {
  const ConstVectorView k_q = EvalVectorInput(context, InputPortIndex(0));
  const int n = static_cast<int>(fingers_.size());
  double inverse_sum = 0;
  for (int i = 0; i < n; ++i) {
    y[i] = Sigma(i, k_q);
    inverse_sum += y[i] > 0 ? 1 / y[i] : kInfinity;
  }
  y[n] = 1 / inverse_sum;
}

}  // namespace handsim
