#include "blocks/control/cartesian_impedance_controller.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "blocks/control/orientation_error.h"
#include "framework/check.h"

namespace handsim {

CartesianImpedanceController::CartesianImpedanceController(int num_joints, double period,
                                                           CartesianGains gains)
    : n_(num_joints), sampled_(period > 0), gains_(gains) {
  if (num_joints < 1)
    throw DiagramError("CartesianImpedanceController: num_joints must be >= 1, got " +
                       std::to_string(num_joints));
  frame_ = DeclareVectorInputPort("frame", 18 + 6 * n_).index();
  pose_d_ = DeclareVectorInputPort("pose_d", 12).index();
  if (gains_ == CartesianGains::kDiagonal) {
    stiffness_ = DeclareVectorInputPort("stiffness", 6).index();
    damping_ = DeclareVectorInputPort("damping", 6).index();
  } else {
    stiffness_ = DeclareVectorInputPort("stiffness", 12).index();
    nu_ = DeclarePositiveParameter("nu", 2.0, "kg^(1/2)",
                                   "damping factor of paper 004 eq 4 and 6: D = nu K^1/2");
  }
  feedforward_ = DeclareVectorInputPort("feedforward", n_).index();
  if (!(period >= 0))
    throw DiagramError("CartesianImpedanceController: period must be >= 0 s (0: continuous)");
  if (sampled_) {
    DeclareDiscreteState(n_);
    DeclareVectorOutputPort("torque", n_, &CartesianImpedanceController::CalcTorque,
                            DependsOn::NoInputs().Sampled());
    DeclarePeriodicDiscreteUpdateEvent(period, 0.0, &CartesianImpedanceController::Update);
  } else {
    DeclareVectorOutputPort("torque", n_, &CartesianImpedanceController::CalcTorque);
  }
}

void CartesianImpedanceController::Update(const Context& context, DiscreteValues* next) const {
  CalcLaw(context, next->get_mutable_vector(DiscreteStateIndex{0}).data());
}

void CartesianImpedanceController::CalcLaw(const Context& context, double* tau) const {
  const ConstVectorView frame = EvalVectorInput(context, frame_);
  const ConstVectorView pose_d = EvalVectorInput(context, pose_d_);
  const ConstVectorView feedforward = EvalVectorInput(context, feedforward_);
  const double* p = frame.data();
  const double* R = frame.data() + 3;
  const double* v = frame.data() + 12;
  const double* J = frame.data() + 18;
  const double* pd = pose_d.data();
  const double* Rd = pose_d.data() + 3;
  // The pose error e = [p_d - p; e_R] in base axes, e_R from the quaternion of R_d R^T.
  double e[6] = {pd[0] - p[0], pd[1] - p[1], pd[2] - p[2], 0, 0, 0};
  const Eigen::Vector3d e_R = OrientationError(Eigen::Map<const Eigen::Matrix3d>(R),
                                               Eigen::Map<const Eigen::Matrix3d>(Rd));
  for (int i = 0; i < 3; ++i) e[3 + i] = e_R[i];
  double F[6];
  if (gains_ == CartesianGains::kDiagonal) {
    DiagonalWrench(context, e, v, F);
  } else {
    EigenbasisWrench(context, R, e, v, F);
  }
  for (int j = 0; j < n_; ++j) {
    double s = feedforward[j];
    for (int r = 0; r < 6; ++r) s += J[6 * j + r] * F[r];  // eq 2b: tau = J^T F + tau_F
    tau[j] = s;
  }
}

void CartesianImpedanceController::DiagonalWrench(const Context& context, const double* e,
                                                  const double* v, double* F) const {
  const ConstVectorView k = EvalVectorInput(context, stiffness_);
  const ConstVectorView d = EvalVectorInput(context, damping_);
  for (int i = 0; i < 6; ++i) F[i] = k[i] * e[i] - d[i] * v[i];
}

void CartesianImpedanceController::EigenbasisWrench(const Context& context, const double* R,
                                                    const double* e, const double* v,
                                                    double* F) const {
  const ConstVectorView k = EvalVectorInput(context, stiffness_);
  const double nu = context.get_numeric_parameter_scalar(nu_);
  const Eigen::Map<const Eigen::Matrix3d> K_P(k.data());
  const double scale = std::max(1.0, K_P.cwiseAbs().maxCoeff());
  HANDSIM_THROW_UNLESS((K_P - K_P.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale, *this,
                       "input 'stiffness': K_P must be symmetric (paper 004 eq 3-4)");
  // Fixed-size solver: no allocation on the control path.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(K_P);
  const Eigen::Vector3d lambda = eigen.eigenvalues();
  HANDSIM_THROW_UNLESS(lambda.minCoeff() >= -1e-9 * scale, *this,
                       "input 'stiffness': K_P has the negative eigenvalue " +
                           FormatNumber(lambda.minCoeff()) +
                           " N/m; it must be positive semi-definite");
  const Eigen::Matrix3d& Q = eigen.eigenvectors();
  // eq 4b: D_P = Q (nu Lambda^1/2) Q^T, the damping in K_P's own principal directions.
  const Eigen::Vector3d d_lambda = nu * lambda.cwiseMax(0.0).cwiseSqrt();
  const Eigen::Matrix3d D_P = Q * d_lambda.asDiagonal() * Q.transpose();
  const Eigen::Map<const Eigen::Vector3d> e_p(e), v_p(v);
  Eigen::Map<Eigen::Vector3d> force(F), moment(F + 3);
  force = K_P * e_p - D_P * v_p;  // eq 2a, translational part
  // K_R and D_R = nu K_R^1/2 (eq 4c) are diagonal about the end-effector's axes (paper 004
  // section 3.1): rotate the error and the angular velocity into them and the moment back.
  const Eigen::Map<const Eigen::Matrix3d> Rm(R);
  const Eigen::Vector3d e_ee = Rm.transpose() * Eigen::Map<const Eigen::Vector3d>(e + 3);
  const Eigen::Vector3d w_ee = Rm.transpose() * Eigen::Map<const Eigen::Vector3d>(v + 3);
  Eigen::Vector3d m_ee;
  for (int i = 0; i < 3; ++i) {
    const double k_r = k[9 + i];
    HANDSIM_THROW_UNLESS(k_r >= 0, *this,
                         "input 'stiffness': k_R[" + std::to_string(i) +
                             "] = " + FormatNumber(k_r) + " N*m/rad must be >= 0");
    m_ee[i] = k_r * e_ee[i] - nu * std::sqrt(k_r) * w_ee[i];
  }
  moment = Rm * m_ee;
}

void CartesianImpedanceController::CalcTorque(const Context& context, VectorView torque) const {
  if (sampled_) {
    torque = context.get_discrete_state(DiscreteStateIndex{0});
  } else {
    CalcLaw(context, torque.data());
  }
}

}  // namespace handsim
