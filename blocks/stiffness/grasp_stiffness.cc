#include "blocks/stiffness/grasp_stiffness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

#include "framework/check.h"
#include "solvers/levenberg_marquardt.h"

namespace handsim::stiffness {

namespace {

constexpr double kLargeCost = std::numeric_limits<double>::infinity();

[[noreturn]] void Fail(const std::string& function, const std::string& what) {
  throw std::invalid_argument("handsim::stiffness::" + function + ": " + what);
}

void RequirePositive(const std::string& function, const std::string& name, double value,
                     const std::string& unit) {
  if (!(value > 0) || !std::isfinite(value))
    Fail(function, name + " must be finite and > 0 " + unit + ", not " + FormatNumber(value));
}

// The inverse of a symmetric positive semi-definite matrix, refused (with `why`) when it is
// numerically singular: smallest eigenvalue <= 1e-12 times the largest.
Eigen::MatrixXd InvertSymmetric(const std::string& function, const Eigen::MatrixXd& C,
                                const std::string& why) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (C + C.transpose()));
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  if (eig.info() != Eigen::Success || !(lambda.minCoeff() > 1e-12 * lambda.cwiseAbs().maxCoeff()))
    Fail(function, why);
  return eig.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& p) {
  Eigen::Matrix3d s;
  s << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
  return s;
}

void CheckJointStiffness(const std::string& function, const HandStiffnessModel& hand,
                         const Eigen::VectorXd& joint_stiffness) {
  if (joint_stiffness.size() != hand.num_joints())
    Fail(function, "the hand has " + std::to_string(hand.num_joints()) + " joints but " +
                       std::to_string(joint_stiffness.size()) + " joint stiffnesses were given");
  for (Eigen::Index j = 0; j < joint_stiffness.size(); ++j)
    RequirePositive(function, "joint stiffness " + std::to_string(j), joint_stiffness[j],
                    "N*m/rad");
}

Eigen::MatrixXd FingerSelection(const FingerStiffnessModel& finger) {
  return Eigen::MatrixXd::Identity(6, 6).topRows(finger.num_transmitted());
}

// The fingers' pieces of the forward model that do not depend on the joint stiffness: the
// transmitted rows of the Jacobian (A = H J), of the structural compliance (H C_s H^T) and of the
// grasp matrix. The inverse model evaluates the forward model many times from these.
struct FingerTerms {
  Eigen::MatrixXd transmitted_jacobian;   // h_i x m_i
  Eigen::MatrixXd structural_compliance;  // h_i x h_i
  Eigen::MatrixXd grasp_rows;             // h_i x 6
  int first_joint = 0;
};

std::vector<FingerTerms> MakeFingerTerms(const HandStiffnessModel& hand) {
  std::vector<FingerTerms> terms;
  int joint = 0;
  for (const FingerStiffnessModel& finger : hand.fingers) {
    const Eigen::MatrixXd H = FingerSelection(finger);
    FingerTerms t;
    t.transmitted_jacobian = H * finger.jacobian;
    t.structural_compliance = H * FingerStructuralCompliance(finger.links) * H.transpose();
    t.grasp_rows = H * TwistTransform(InversePose(finger.fingertip_in_object));
    t.first_joint = joint;
    joint += finger.num_joints();
    terms.push_back(std::move(t));
  }
  return terms;
}

void CheckHand(const std::string& function, const HandStiffnessModel& hand) {
  if (hand.fingers.empty()) Fail(function, "the hand has no fingers");
  for (std::size_t i = 0; i < hand.fingers.size(); ++i) {
    const FingerStiffnessModel& f = hand.fingers[i];
    if (f.jacobian.cols() < 1)
      Fail(function, "finger " + std::to_string(i) + " has no joints (an empty Jacobian)");
    if (!f.jacobian.allFinite())
      Fail(function, "finger " + std::to_string(i) + " has a non-finite Jacobian");
  }
}

}  // namespace

FramePose InversePose(const FramePose& b_in_a) {
  FramePose a_in_b;
  a_in_b.rotation = b_in_a.rotation.transpose();
  a_in_b.position = -(a_in_b.rotation * b_in_a.position);
  return a_in_b;
}

// ---- Eq 1-4 ----

Eigen::MatrixXd JointStiffnessMatrix(const Eigen::VectorXd& joint_stiffness) {
  for (Eigen::Index j = 0; j < joint_stiffness.size(); ++j)
    RequirePositive("JointStiffnessMatrix", "joint stiffness " + std::to_string(j),
                    joint_stiffness[j], "N*m/rad");
  return joint_stiffness.asDiagonal();
}

Eigen::MatrixXd HandJointStiffnessMatrix(const std::vector<Eigen::VectorXd>& finger_stiffness) {
  Eigen::Index m = 0;
  for (const Eigen::VectorXd& k : finger_stiffness) m += k.size();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m, m);
  Eigen::Index at = 0;
  for (const Eigen::VectorXd& k : finger_stiffness) {
    K.block(at, at, k.size(), k.size()) = JointStiffnessMatrix(k);
    at += k.size();
  }
  return K;
}

Eigen::MatrixXd JointComplianceMatrix(const Eigen::VectorXd& joint_stiffness) {
  for (Eigen::Index j = 0; j < joint_stiffness.size(); ++j)
    RequirePositive("JointComplianceMatrix", "joint stiffness " + std::to_string(j),
                    joint_stiffness[j], "N*m/rad");
  return joint_stiffness.cwiseInverse().asDiagonal();
}

// ---- Eq 5-8 ----

Matrix6d ServoCompliance(const Matrix6Xd& jacobian, const Eigen::VectorXd& joint_stiffness) {
  if (jacobian.cols() != joint_stiffness.size())
    Fail("ServoCompliance", "the Jacobian has " + std::to_string(jacobian.cols()) +
                                " columns but " + std::to_string(joint_stiffness.size()) +
                                " joint stiffnesses were given");
  return jacobian * JointComplianceMatrix(joint_stiffness) * jacobian.transpose();
}

LinkSection SolidCircularSection(double length, double diameter, double youngs_modulus,
                                 double shear_modulus) {
  RequirePositive("SolidCircularSection", "the diameter", diameter, "m");
  const double pi = std::numbers::pi;
  LinkSection s;
  s.length = length;
  s.E = youngs_modulus;
  s.G = shear_modulus;
  s.A = pi * diameter * diameter / 4;
  s.I_y = pi * std::pow(diameter, 4) / 64;
  s.I_z = s.I_y;
  s.I_p = 2 * s.I_y;
  return s;
}

Matrix6d CantileverCompliance(const LinkSection& link) {
  const std::string f = "CantileverCompliance";
  RequirePositive(f, "the length l", link.length, "m");
  RequirePositive(f, "Young's modulus E", link.E, "Pa");
  RequirePositive(f, "the shear modulus G", link.G, "Pa");
  RequirePositive(f, "the area A", link.A, "m^2");
  RequirePositive(f, "I_y", link.I_y, "m^4");
  RequirePositive(f, "I_z", link.I_z, "m^4");
  RequirePositive(f, "I_p", link.I_p, "m^4");
  const double l = link.length, E = link.E;
  Matrix6d C = Matrix6d::Zero();
  C(0, 0) = l / (E * link.A);
  // Torsion: the paper prints 1/(G I_p), which is not a compliance (its unit is 1/(N m^2)); the
  // twist of a shaft of length l under a torque M_x is M_x l / (G I_p).
  C(3, 3) = l / (link.G * link.I_p);
  // Bending in the x-y plane (about z, I_z) and in the x-z plane (about y, I_y). Beam theory for
  // a cantilever loaded at its free end: a tip force P gives the deflection P l^3/(3EI) and the
  // slope P l^2/(2EI); a tip moment M gives the deflection M l^2/(2EI) and the slope M l/(EI)
  // (Maxwell-Betti: the two couplings are equal). The paper prints l^2/(3EI) for the coupling and
  // l/(3EI) for the rotation: with those, the 2 x 2 bending block [l^3/3, l^2/3; l^2/3, l/3]/(EI)
  // has determinant 0, so the link would have a direction of zero compliance (infinitely stiff
  // against a particular force-moment combination), which no beam has. We use beam theory.
  for (const auto& [axis, rotation, I, sign] :
       {std::tuple{1, 5, link.I_z, +1.0}, std::tuple{2, 4, link.I_y, -1.0}}) {
    C(axis, axis) = l * l * l / (3 * E * I);
    C(rotation, rotation) = l / (E * I);
    // +f_y turns the tip about +z; +f_z turns it about -y (see the header).
    C(axis, rotation) = C(rotation, axis) = sign * l * l / (2 * E * I);
  }
  return C;
}

Matrix6d TwistTransform(const FramePose& o_in_d) {
  const Eigen::Matrix3d& R = o_in_d.rotation;
  Matrix6d T = Matrix6d::Zero();
  T.topLeftCorner<3, 3>() = R;
  // The translation of D's origin picks up the rotation times the lever from O to D:
  // v_D = v_O + omega x (r_D - r_O) = v_O + p x omega, with p = r_O - r_D.
  T.topRightCorner<3, 3>() = Skew(o_in_d.position) * R;
  T.bottomRightCorner<3, 3>() = R;
  return T;
}

Matrix6d TransformCompliance(const Matrix6d& compliance_in_o, const FramePose& o_in_d) {
  // Wrench at D -> the same load about O: w_O = T^T w_D; twist at O -> twist at D: t_D = T t_O.
  const Matrix6d T = TwistTransform(o_in_d);
  return T * compliance_in_o * T.transpose();
}

Matrix6d TransformStiffness(const Matrix6d& stiffness_in_o, const FramePose& o_in_d) {
  // w_D = T^-T w_O and t_O = T^-1 t_D; T^-1 is the twist transformation of D in O.
  const Matrix6d T_inv = TwistTransform(InversePose(o_in_d));
  return T_inv.transpose() * stiffness_in_o * T_inv;
}

Matrix6d FingerStructuralCompliance(const std::vector<FingerLink>& links) {
  Matrix6d C = Matrix6d::Zero();
  for (const FingerLink& link : links)
    C += TransformCompliance(CantileverCompliance(link.section), link.pose_in_fingertip);
  return C;
}

// ---- Eq 9-16 ----

int HandStiffnessModel::num_joints() const {
  int m = 0;
  for (const FingerStiffnessModel& f : fingers) m += f.num_joints();
  return m;
}

int HandStiffnessModel::num_transmitted() const {
  int h = 0;
  for (const FingerStiffnessModel& f : fingers) h += f.num_transmitted();
  return h;
}

Eigen::MatrixXd HandStructuralCompliance(const HandStiffnessModel& hand) {
  const auto n = static_cast<Eigen::Index>(hand.fingers.size());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (Eigen::Index i = 0; i < n; ++i)
    C.block<6, 6>(6 * i, 6 * i) = FingerStructuralCompliance(hand.fingers[i].links);
  return C;
}

Eigen::MatrixXd HandServoCompliance(const HandStiffnessModel& hand,
                                    const Eigen::VectorXd& joint_stiffness) {
  CheckHand("HandServoCompliance", hand);
  CheckJointStiffness("HandServoCompliance", hand, joint_stiffness);
  const auto n = static_cast<Eigen::Index>(hand.fingers.size());
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  Eigen::Index joint = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const FingerStiffnessModel& f = hand.fingers[i];
    C.block<6, 6>(6 * i, 6 * i) =
        ServoCompliance(f.jacobian, joint_stiffness.segment(joint, f.num_joints()));
    joint += f.num_joints();
  }
  return C;
}

Eigen::MatrixXd HandFingertipCompliance(const HandStiffnessModel& hand,
                                        const Eigen::VectorXd& joint_stiffness) {
  return HandServoCompliance(hand, joint_stiffness) + HandStructuralCompliance(hand);
}

Eigen::MatrixXd HandFingertipStiffness(const HandStiffnessModel& hand,
                                       const Eigen::VectorXd& joint_stiffness) {
  return InvertSymmetric(
      "HandFingertipStiffness", HandFingertipCompliance(hand, joint_stiffness),
      "the fingertip compliance C (eq 10) is singular: a finger with fewer than 6 joints needs "
      "structural compliance (links) to have a fingertip stiffness");
}

Eigen::MatrixXd ContactSelectionMatrix(const HandStiffnessModel& hand) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(hand.num_transmitted(),
                                            6 * static_cast<Eigen::Index>(hand.fingers.size()));
  Eigen::Index row = 0;
  for (std::size_t i = 0; i < hand.fingers.size(); ++i) {
    const int h = hand.fingers[i].num_transmitted();
    H.block(row, 6 * static_cast<Eigen::Index>(i), h, 6) = FingerSelection(hand.fingers[i]);
    row += h;
  }
  return H;
}

Eigen::MatrixXd HandJacobian(const HandStiffnessModel& hand) {
  const auto n = static_cast<Eigen::Index>(hand.fingers.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6 * n, hand.num_joints());
  Eigen::Index joint = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const FingerStiffnessModel& f = hand.fingers[i];
    J.block(6 * i, joint, 6, f.num_joints()) = f.jacobian;
    joint += f.num_joints();
  }
  return J;
}

Eigen::MatrixXd GraspMatrix(const HandStiffnessModel& hand) {
  Eigen::MatrixXd G(hand.num_transmitted(), 6);
  Eigen::Index row = 0;
  for (const FingerStiffnessModel& f : hand.fingers) {
    // The object point at D's origin moves with the object: t_D = T(C in D) t_C.
    G.middleRows(row, f.num_transmitted()) =
        FingerSelection(f) * TwistTransform(InversePose(f.fingertip_in_object));
    row += f.num_transmitted();
  }
  return G;
}

Eigen::MatrixXd ContactStiffness(const HandStiffnessModel& hand,
                                 const Eigen::VectorXd& joint_stiffness) {
  const Eigen::MatrixXd H = ContactSelectionMatrix(hand);
  const Eigen::MatrixXd contact_compliance =
      H * HandFingertipCompliance(hand, joint_stiffness) * H.transpose();
  return InvertSymmetric("ContactStiffness", contact_compliance,
                         "the contact compliance H C H^T is singular: a finger cannot yield along "
                         "some transmitted direction (too few joints and no structural "
                         "compliance)");
}

Matrix6d GraspStiffness(const Eigen::MatrixXd& grasp_matrix,
                        const Eigen::MatrixXd& contact_stiffness) {
  if (grasp_matrix.cols() != 6 || contact_stiffness.rows() != grasp_matrix.rows() ||
      contact_stiffness.cols() != grasp_matrix.rows())
    Fail("GraspStiffness", "G must be h x 6 and K_P h x h");
  const Matrix6d K = grasp_matrix.transpose() * contact_stiffness * grasp_matrix;
  return 0.5 * (K + K.transpose());
}

Matrix6d GraspStiffness(const HandStiffnessModel& hand, const Eigen::VectorXd& joint_stiffness) {
  return GraspStiffness(GraspMatrix(hand), ContactStiffness(hand, joint_stiffness));
}

GraspStiffnessBreakdown EvaluateGraspStiffness(const HandStiffnessModel& hand,
                                               const Eigen::VectorXd& joint_stiffness) {
  GraspStiffnessBreakdown b;
  b.fingertip_compliance = HandFingertipCompliance(hand, joint_stiffness);
  b.selection = ContactSelectionMatrix(hand);
  b.grasp_matrix = GraspMatrix(hand);
  b.contact_stiffness = ContactStiffness(hand, joint_stiffness);
  b.grasp_stiffness = GraspStiffness(b.grasp_matrix, b.contact_stiffness);
  return b;
}

Vector6d ObjectDisplacement(const Matrix6d& grasp_stiffness, const Vector6d& external_wrench) {
  const Eigen::MatrixXd compliance = InvertSymmetric(
      "ObjectDisplacement", grasp_stiffness,
      "the grasp stiffness K_C is singular (the contacts do not restrain every motion of the "
      "object, e.g. two point contacts leave the rotation about their line free)");
  return compliance * external_wrench;
}

Eigen::VectorXd ContactForceVariation(const Eigen::MatrixXd& contact_stiffness,
                                      const Eigen::MatrixXd& grasp_matrix,
                                      const Matrix6d& grasp_stiffness,
                                      const Vector6d& external_wrench) {
  if (grasp_matrix.cols() != 6 || contact_stiffness.rows() != grasp_matrix.rows() ||
      contact_stiffness.cols() != grasp_matrix.rows())
    Fail("ContactForceVariation", "G must be h x 6 and K_P h x h");
  // The object moves by dX = K_C^-1 F_ext, its contact points by G dX, and the fingertips,
  // pushed by as much, carry K_P G dX.
  const Eigen::VectorXd contact_motion =
      grasp_matrix * ObjectDisplacement(grasp_stiffness, external_wrench);
  return contact_stiffness * contact_motion;
}

Eigen::VectorXd JointTorqueVariation(const HandStiffnessModel& hand,
                                     const Eigen::VectorXd& contact_force_variation) {
  const Eigen::MatrixXd H = ContactSelectionMatrix(hand);
  if (contact_force_variation.size() != H.rows())
    Fail("JointTorqueVariation", "expected " + std::to_string(H.rows()) +
                                     " contact load components, not " +
                                     std::to_string(contact_force_variation.size()));
  return HandJacobian(hand).transpose() * (H.transpose() * contact_force_variation);
}

Eigen::VectorXd GraspJointTorques(const HandStiffnessModel& hand,
                                  const Eigen::VectorXd& grasp_loads) {
  return JointTorqueVariation(hand, grasp_loads);
}

Eigen::VectorXd TotalContactForces(const Eigen::VectorXd& grasp_loads,
                                   const Eigen::VectorXd& contact_force_variation) {
  if (grasp_loads.size() != contact_force_variation.size())
    Fail("TotalContactForces", "F_0 and dF differ in size");
  return grasp_loads + contact_force_variation;
}

Eigen::VectorXd TotalJointTorques(const Eigen::VectorXd& grasp_joint_torques,
                                  const Eigen::VectorXd& joint_torque_variation) {
  if (grasp_joint_torques.size() != joint_torque_variation.size())
    Fail("TotalJointTorques", "Gamma_0 and dGamma differ in size");
  return grasp_joint_torques + joint_torque_variation;
}

// ---- The inverse model ----

namespace {

// The symmetric square root of the inverse, K^-1/2, of a symmetric positive definite K.
Matrix6d InverseSquareRoot(const std::string& function, const std::string& name,
                           const Matrix6d& K) {
  if (!K.allFinite() || !K.isApprox(K.transpose(), 1e-9))
    Fail(function, name + " must be finite and symmetric");
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (K + K.transpose()));
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0))
    Fail(function, name + " must be positive definite (smallest eigenvalue " +
                       FormatNumber(eig.eigenvalues().minCoeff()) + ")");
  return eig.eigenvectors() * eig.eigenvalues().cwiseInverse().cwiseSqrt().asDiagonal() *
         eig.eigenvectors().transpose();
}

// vech with off-diagonal entries weighted by sqrt(2): ||Vech(X)|| = ||X||_F for symmetric X.
Eigen::Matrix<double, 21, 1> Vech(const Matrix6d& X) {
  Eigen::Matrix<double, 21, 1> v;
  int k = 0;
  for (int c = 0; c < 6; ++c)
    for (int r = c; r < 6; ++r) v[k++] = (r == c ? 1.0 : std::sqrt(2.0)) * X(r, c);
  return v;
}

// (log a - log b) / (a - b), the divided difference of log, for a, b > 0.
double LogDividedDifference(double a, double b) {
  if (std::abs(a - b) <= 1e-9 * std::max(a, b)) return 2 / (a + b);
  return (std::log(a) - std::log(b)) / (a - b);
}

// The forward model and its Jacobian in u = log k, for one hand and one desired stiffness.
class InverseProblem {
 public:
  InverseProblem(const HandStiffnessModel& hand, const Matrix6d& desired, const Vector6d& weights)
      : terms_(MakeFingerTerms(hand)),
        m_(hand.num_joints()),
        s_(InverseSquareRoot("SolveJointStiffness", "the desired grasp stiffness", desired)),
        w_(weights.asDiagonal()) {}

  int num_joints() const { return m_; }

  // K_C(u); with `b`, also the 6 x m matrix of b_j = G_i^T K_P,i a_j (dK_C/du_j = c_j b_j b_j^T).
  Matrix6d GraspStiffnessAt(const Eigen::VectorXd& u, Matrix6Xd* b = nullptr) const {
    Matrix6d K = Matrix6d::Zero();
    if (b != nullptr) b->resize(6, m_);
    for (const FingerTerms& t : terms_) {
      const auto m = static_cast<int>(t.transmitted_jacobian.cols());
      const Eigen::VectorXd c = (-u.segment(t.first_joint, m)).array().exp();
      const Eigen::MatrixXd contact_compliance =
          t.transmitted_jacobian * c.asDiagonal() * t.transmitted_jacobian.transpose() +
          t.structural_compliance;
      Eigen::LLT<Eigen::MatrixXd> llt(contact_compliance);
      if (llt.info() != Eigen::Success)
        Fail("SolveJointStiffness",
             "a contact compliance H C H^T is singular: a finger cannot yield along some "
             "transmitted direction (too few joints and no structural compliance)");
      const Eigen::MatrixXd KG = llt.solve(t.grasp_rows);  // K_P,i G_i
      K += t.grasp_rows.transpose() * KG;
      if (b != nullptr) b->middleCols(t.first_joint, m) = KG.transpose() * t.transmitted_jacobian;
    }
    return 0.5 * (K + K.transpose());
  }

  // The residual r(u) = Vech(log(S K_C S)), ||r|| = the distance, and optionally dr/du.
  Eigen::Matrix<double, 21, 1> Residual(const Eigen::VectorXd& u,
                                        Eigen::Matrix<double, 21, Eigen::Dynamic>* jac) const {
    Matrix6Xd b;
    const Matrix6d K = GraspStiffnessAt(u, jac != nullptr ? &b : nullptr);
    const Matrix6d M = s_ * K * s_;
    Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (M + M.transpose()));
    const Vector6d lambda = eig.eigenvalues().cwiseMax(1e-300);
    const Matrix6d& V = eig.eigenvectors();
    const Matrix6d log_m = V * lambda.array().log().matrix().asDiagonal() * V.transpose();
    if (jac != nullptr) {
      // Daleckii-Krein: d log(M)[E] = V (Phi o (V^T E V)) V^T, Phi_kl the divided difference of
      // log at (lambda_k, lambda_l); here E = dM/du_j = c_j (S b_j)(S b_j)^T.
      Matrix6d phi;
      for (int k = 0; k < 6; ++k)
        for (int l = 0; l < 6; ++l) phi(k, l) = LogDividedDifference(lambda[k], lambda[l]);
      jac->resize(21, m_);
      for (int j = 0; j < m_; ++j) {
        const Vector6d q = V.transpose() * (s_ * b.col(j));
        const Matrix6d dlog =
            std::exp(-u[j]) * V * phi.cwiseProduct(q * q.transpose()) * V.transpose();
        jac->col(j) = Vech(w_ * dlog * w_);
      }
    }
    return Vech(w_ * log_m * w_);
  }

 private:
  std::vector<FingerTerms> terms_;
  int m_;
  Matrix6d s_;  // K_d^-1/2
  Matrix6d w_;  // diag(weights)
};

}  // namespace

double GraspStiffnessDistance(const Matrix6d& realised, const Matrix6d& desired) {
  const Matrix6d s = InverseSquareRoot("GraspStiffnessDistance", "the desired stiffness", desired);
  InverseSquareRoot("GraspStiffnessDistance", "the realised stiffness", realised);
  const Matrix6d M = s * realised * s;
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (M + M.transpose()));
  return eig.eigenvalues().array().log().matrix().norm();
}

namespace {

// The checks shared by SolveJointStiffness and SolveJointStiffnessGlobally (named `f` in the
// messages); the bounds in u = log k.
void CheckInverseProblem(const std::string& f, const HandStiffnessModel& hand,
                         const InverseStiffnessOptions& options) {
  CheckHand(f, hand);
  RequirePositive(f, "k_min", options.k_min, "N*m/rad");
  RequirePositive(f, "k_max", options.k_max, "N*m/rad");
  if (options.k_min > options.k_max)
    Fail(f, "k_min (" + FormatNumber(options.k_min) + " N*m/rad) must not exceed k_max (" +
                FormatNumber(options.k_max) + " N*m/rad)");
  if (options.max_iterations < 1) Fail(f, "max_iterations must be >= 1");
  const Eigen::MatrixXd G = GraspMatrix(hand);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(G);
  lu.setThreshold(1e-9);
  if (lu.rank() < 6)
    Fail(f, "singular configuration: the grasp matrix has rank " + std::to_string(lu.rank()) +
                " < 6, so the contacts cannot restrain every motion of the object and no joint "
                "stiffness gives a positive definite grasp stiffness");
  for (std::size_t i = 0; i < hand.fingers.size(); ++i) {
    const FingerStiffnessModel& finger = hand.fingers[i];
    Eigen::FullPivLU<Eigen::MatrixXd> finger_lu(FingerSelection(finger) * finger.jacobian);
    finger_lu.setThreshold(1e-9);
    const int needed = std::min(finger.num_joints(), finger.num_transmitted());
    if (finger_lu.rank() < needed)
      Fail(f, "singular configuration: the contact Jacobian H J of finger " + std::to_string(i) +
                  " has rank " + std::to_string(finger_lu.rank()) + " < " + std::to_string(needed) +
                  ", so its joints do not move the contact point independently and their "
                  "stiffnesses cannot be told apart");
  }
  for (int a = 0; a < 6; ++a)
    if (!(options.weights[a] >= 0) || !std::isfinite(options.weights[a]))
      Fail(f, "weight " + std::to_string(a) + " must be finite and >= 0, not " +
                  FormatNumber(options.weights[a]));
  if (!(options.weights.maxCoeff() > 0)) Fail(f, "at least one weight must be > 0");
}

InverseStiffnessResult MakeResult(const HandStiffnessModel& hand,
                                  const InverseStiffnessOptions& options,
                                  const solvers::LevenbergMarquardtResult& best) {
  InverseStiffnessResult result;
  result.joint_stiffness = best.u.array().exp();
  // Exactly within the bounds despite exp(log(.)) round-off.
  result.joint_stiffness = result.joint_stiffness.cwiseMax(options.k_min).cwiseMin(options.k_max);
  result.grasp_stiffness = GraspStiffness(hand, result.joint_stiffness);
  result.residual = std::sqrt(2 * best.cost);
  result.iterations = best.iterations;
  result.converged = best.converged;
  return result;
}

}  // namespace

InverseStiffnessResult SolveJointStiffness(const HandStiffnessModel& hand,
                                           const Matrix6d& desired_grasp_stiffness,
                                           const InverseStiffnessOptions& options) {
  CheckInverseProblem("SolveJointStiffness", hand, options);
  const InverseProblem problem(hand, desired_grasp_stiffness, options.weights);
  const int m = problem.num_joints();
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(m, std::log(options.k_min));
  const Eigen::VectorXd upper = Eigen::VectorXd::Constant(m, std::log(options.k_max));

  // Starts: the geometric mean of the bounds and the best of a few uniform stiffnesses (the
  // problem is not convex; each start runs to its local minimum and the best one is kept).
  std::vector<Eigen::VectorXd> starts{0.5 * (lower + upper)};
  double best_uniform_cost = kLargeCost;
  Eigen::VectorXd best_uniform;
  for (int s = 0; s <= 8; ++s) {
    const Eigen::VectorXd u = lower + (upper - lower) * (s / 8.0);
    const double cost = 0.5 * problem.Residual(u, nullptr).squaredNorm();
    if (cost < best_uniform_cost) {
      best_uniform_cost = cost;
      best_uniform = u;
    }
  }
  starts.push_back(best_uniform);

  solvers::LevenbergMarquardtResult best;
  best.cost = kLargeCost;
  for (const Eigen::VectorXd& start : starts) {
    solvers::LevenbergMarquardtResult r = solvers::MinimiseLeastSquares<21>(
        problem, start, lower, upper, {options.max_iterations, options.tolerance});
    if (r.cost < best.cost) best = std::move(r);
  }
  return MakeResult(hand, options, best);
}

InverseStiffnessResult SolveJointStiffnessGlobally(const HandStiffnessModel& hand,
                                                   const Matrix6d& desired_grasp_stiffness,
                                                   const InverseStiffnessOptions& options,
                                                   const solvers::GlobalBoxSearchOptions& search) {
  CheckInverseProblem("SolveJointStiffnessGlobally", hand, options);
  const InverseProblem problem(hand, desired_grasp_stiffness, options.weights);
  const int m = problem.num_joints();
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(m, std::log(options.k_min));
  const Eigen::VectorXd upper = Eigen::VectorXd::Constant(m, std::log(options.k_max));
  // 0.5 ||r||^2 and its gradient J^T r.
  const solvers::BoxObjective cost = [&](const Eigen::VectorXd& u, Eigen::VectorXd* gradient) {
    Eigen::Matrix<double, 21, Eigen::Dynamic> jac;
    const Eigen::Matrix<double, 21, 1> r =
        problem.Residual(u, gradient != nullptr ? &jac : nullptr);
    if (gradient != nullptr) *gradient = jac.transpose() * r;
    return 0.5 * r.squaredNorm();
  };
  const solvers::GlobalBoxSearchResult found = solvers::MinimiseOverBox(cost, lower, upper, search);
  // Levenberg-Marquardt from there: the exact Jacobian converges fast near the minimum (a
  // quasi-Newton search on the squared distance is slow where the residual is nearly zero). It only
  // accepts steps that lower the cost, so it keeps the global point's basin.
  solvers::LevenbergMarquardtResult best = solvers::MinimiseLeastSquares<21>(
      problem, found.x, lower, upper, {options.max_iterations, options.tolerance});
  if (!(best.cost <= found.value)) {
    best.u = found.x;
    best.cost = found.value;
  }
  return MakeResult(hand, options, best);
}

}  // namespace handsim::stiffness
