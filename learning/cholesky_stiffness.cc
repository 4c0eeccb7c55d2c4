#include "learning/cholesky_stiffness.h"

#include <Eigen/Cholesky>

#include "learning/validation.h"

namespace handsim::learning {

CholeskyVector CholeskyVectorFromStiffness(const Eigen::Matrix3d& stiffness) {
  constexpr const char* kLearner = "CholeskyVectorFromStiffness";
  RequireFinite(stiffness, kLearner, "stiffness");
  if (!stiffness.isApprox(stiffness.transpose(), 1e-12)) {
    ThrowInvalidInput(kLearner, "stiffness", "is not symmetric; symmetrise it first");
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(stiffness);
  if (llt.info() != Eigen::Success) {
    ThrowInvalidInput(kLearner, "stiffness", "is not positive definite");
  }
  // Eigen gives K = G G^T with G lower; L = G^T is upper with K = L^T L (paper 004, eq 15).
  const Eigen::Matrix3d upper = llt.matrixU();
  CholeskyVector l;
  l << upper(0, 0), upper(0, 1), upper(0, 2), upper(1, 1), upper(1, 2), upper(2, 2);
  return l;
}

Eigen::Matrix3d StiffnessFromCholeskyVector(const Eigen::Ref<const Eigen::VectorXd>& l) {
  if (l.size() != 6) {
    ThrowInvalidInput("StiffnessFromCholeskyVector", "l", "needs 6 elements [L1 ... L6]");
  }
  Eigen::Matrix3d upper;
  upper << l[0], l[1], l[2], 0.0, l[3], l[4], 0.0, 0.0, l[5];
  return upper.transpose() * upper;  // paper 004, eq 15
}

}  // namespace handsim::learning
