#include "blocks/stiffness/grasp_stiffness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

namespace handsim::stiffness {

namespace {

constexpr double kLargeCost = std::numeric_limits<double>::infinity();

[[noreturn]] void Fail(const std::string& function, const std::string& what) {
  throw std::invalid_argument("handsim::stiffness::" + function + ": " + what);
}

std::string Number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

void RequirePositive(const std::string& function, const std::string& name, double value,
                     const std::string& unit) {
  if (!(value > 0) || !std::isfinite(value))
    Fail(function, name + " must be finite and > 0 " + unit + ", not " + Number(value));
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
  return contact_stiffness * (grasp_matrix * ObjectDisplacement(grasp_stiffness, external_wrench));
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
                       Number(eig.eigenvalues().minCoeff()) + ")");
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

// Levenberg-Marquardt on 0.5 ||r(u)||^2 within lower <= u <= upper.
struct LmResult {
  Eigen::VectorXd u;
  double cost = 0;
  int iterations = 0;
  bool converged = false;
};

LmResult Minimise(const InverseProblem& problem, Eigen::VectorXd u, const Eigen::VectorXd& lower,
                  const Eigen::VectorXd& upper, const InverseStiffnessOptions& options) {
  const int m = problem.num_joints();
  Eigen::Matrix<double, 21, Eigen::Dynamic> jac;
  Eigen::Matrix<double, 21, 1> r = problem.Residual(u, &jac);
  LmResult result;
  double cost = 0.5 * r.squaredNorm();
  double lambda = -1;
  for (int it = 0; it < options.max_iterations; ++it) {
    result.iterations = it + 1;
    // Stationary within the box: the projected gradient step is (numerically) zero.
    const Eigen::VectorXd gradient = jac.transpose() * r;
    const Eigen::VectorXd projected = (u - gradient).cwiseMax(lower).cwiseMin(upper) - u;
    if (cost < 1e-30 || projected.lpNorm<Eigen::Infinity>() <= 1e-14 * (1 + cost)) {
      result.converged = true;
      break;
    }
    const Eigen::VectorXd scale =
        (jac.colwise().squaredNorm().transpose().array() + 1e-12).matrix();
    if (lambda < 0) lambda = 1e-3;
    bool accepted = false;
    while (!accepted && lambda < 1e16) {
      Eigen::MatrixXd A(21 + m, m);
      A.topRows(21) = jac;
      A.bottomRows(m) = (lambda * scale).cwiseSqrt().asDiagonal();
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(21 + m);
      rhs.head(21) = -r;
      const Eigen::VectorXd step = SolveBoxConstrainedLeastSquares(A, rhs, lower - u, upper - u);
      const Eigen::VectorXd u_try = (u + step).cwiseMax(lower).cwiseMin(upper);
      Eigen::Matrix<double, 21, Eigen::Dynamic> jac_try;
      const Eigen::Matrix<double, 21, 1> r_try = problem.Residual(u_try, &jac_try);
      const double cost_try = 0.5 * r_try.squaredNorm();
      if (cost_try < cost) {
        const double decrease = cost - cost_try;
        u = u_try;
        r = r_try;
        jac = jac_try;
        lambda = std::max(lambda / 3, 1e-12);
        accepted = true;
        if (decrease <= options.tolerance * cost_try || cost_try < 1e-30) {
          cost = cost_try;
          result.converged = true;
          break;
        }
        cost = cost_try;
      } else {
        lambda *= 4;
      }
    }
    if (result.converged) break;
    if (!accepted) {  // no step lowers the cost: a (numerical) minimum
      result.converged = true;
      break;
    }
  }
  result.u = u;
  result.cost = cost;
  return result;
}

}  // namespace

double GraspStiffnessDistance(const Matrix6d& realised, const Matrix6d& desired) {
  const Matrix6d s = InverseSquareRoot("GraspStiffnessDistance", "the desired stiffness", desired);
  InverseSquareRoot("GraspStiffnessDistance", "the realised stiffness", realised);
  const Matrix6d M = s * realised * s;
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (M + M.transpose()));
  return eig.eigenvalues().array().log().matrix().norm();
}

InverseStiffnessResult SolveJointStiffness(const HandStiffnessModel& hand,
                                           const Matrix6d& desired_grasp_stiffness,
                                           const InverseStiffnessOptions& options) {
  const std::string f = "SolveJointStiffness";
  CheckHand(f, hand);
  RequirePositive(f, "k_min", options.k_min, "N*m/rad");
  RequirePositive(f, "k_max", options.k_max, "N*m/rad");
  if (options.k_min > options.k_max)
    Fail(f, "k_min (" + Number(options.k_min) + " N*m/rad) must not exceed k_max (" +
                Number(options.k_max) + " N*m/rad)");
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
                  Number(options.weights[a]));
  if (!(options.weights.maxCoeff() > 0)) Fail(f, "at least one weight must be > 0");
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

  LmResult best;
  best.cost = kLargeCost;
  for (const Eigen::VectorXd& start : starts) {
    LmResult r = Minimise(problem, start, lower, upper, options);
    if (r.cost < best.cost) best = std::move(r);
  }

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

Eigen::VectorXd SolveBoxConstrainedLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                                const Eigen::VectorXd& lower,
                                                const Eigen::VectorXd& upper) {
  const std::string f = "SolveBoxConstrainedLeastSquares";
  const Eigen::Index n = A.cols();
  if (b.size() != A.rows() || lower.size() != n || upper.size() != n)
    Fail(f, "A is " + std::to_string(A.rows()) + " x " + std::to_string(n) + " but b has " +
                std::to_string(b.size()) + " rows and the bounds " + std::to_string(lower.size()) +
                ", " + std::to_string(upper.size()));
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(lower[i] <= upper[i]))
      Fail(f, "bound " + std::to_string(i) + ": lower " + Number(lower[i]) + " > upper " +
                  Number(upper[i]));
  enum State { kFree, kAtLower, kAtUpper };
  std::vector<State> state(n, kFree);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  {  // Start from the unconstrained solution clipped to the box.
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if (qr.rank() < n) Fail(f, "A must have full column rank");
    x = qr.solve(b);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (x[i] <= lower[i]) {
      x[i] = lower[i];
      state[i] = kAtLower;
    } else if (x[i] >= upper[i]) {
      x[i] = upper[i];
      state[i] = kAtUpper;
    }
  }
  const double gradient_tolerance = 1e-13 * (A.norm() * (b.norm() + A.norm() * x.norm()) + 1e-300);
  const int max_steps = static_cast<int>(20 * n + 20);
  for (int step = 0; step < max_steps; ++step) {
    // Minimise over the free variables with the bound ones held; step back into the box when
    // the minimiser leaves it, binding the variable that hits its bound first.
    for (int inner = 0; inner <= n; ++inner) {
      std::vector<Eigen::Index> free;
      for (Eigen::Index i = 0; i < n; ++i)
        if (state[i] == kFree) free.push_back(i);
      if (free.empty()) break;
      Eigen::VectorXd rhs = b;
      for (Eigen::Index i = 0; i < n; ++i)
        if (state[i] != kFree) rhs -= A.col(i) * x[i];
      Eigen::MatrixXd A_free(A.rows(), static_cast<Eigen::Index>(free.size()));
      for (std::size_t k = 0; k < free.size(); ++k) A_free.col(k) = A.col(free[k]);
      const Eigen::VectorXd z = A_free.colPivHouseholderQr().solve(rhs);
      double alpha = 1;
      Eigen::Index blocking = -1;
      for (std::size_t k = 0; k < free.size(); ++k) {
        const Eigen::Index i = free[k];
        const double d = z[k] - x[i];
        double a = 1;
        if (z[k] < lower[i]) a = (lower[i] - x[i]) / d;
        if (z[k] > upper[i]) a = (upper[i] - x[i]) / d;
        if (a < alpha) {
          alpha = std::max(a, 0.0);
          blocking = i;
        }
      }
      for (std::size_t k = 0; k < free.size(); ++k) x[free[k]] += alpha * (z[k] - x[free[k]]);
      if (blocking < 0) break;
      x[blocking] =
          z[std::find(free.begin(), free.end(), blocking) - free.begin()] < lower[blocking]
              ? lower[blocking]
              : upper[blocking];
      state[blocking] = x[blocking] == lower[blocking] ? kAtLower : kAtUpper;
    }
    // Optimality: no bound variable wants to move into the box.
    const Eigen::VectorXd descent = A.transpose() * (b - A * x);  // minus the gradient / 2
    Eigen::Index worst = -1;
    double worst_violation = gradient_tolerance;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (lower[i] == upper[i]) continue;
      const double v = state[i] == kAtLower ? descent[i] : state[i] == kAtUpper ? -descent[i] : 0;
      if (v > worst_violation) {
        worst_violation = v;
        worst = i;
      }
    }
    if (worst < 0) break;
    state[worst] = kFree;
  }
  return x;
}

// ---- ThreeFingerBoltGrasp ----

HandStiffnessModel ThreeFingerBoltGrasp() {
  using D = BoltGraspDimensions;
  const double deg = std::numbers::pi / 180;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  HandStiffnessModel hand;
  for (int i = 0; i < 3; ++i) {
    const double psi = D::kFingerAzimuths[i] * deg;
    const Eigen::Vector3d e_r(std::cos(psi), std::sin(psi), 0);
    const Eigen::Vector3d e_t(-std::sin(psi), std::cos(psi), 0);
    // From the fingertip back to the palm: link k goes from root[k] to root[k] + l_k d_k.
    Eigen::Vector3d direction[3], root[3];
    for (int k = 0; k < 3; ++k) {
      const double a = D::kLinkInclinations[k] * deg;
      direction[k] = std::cos(a) * z - std::sin(a) * e_r;
    }
    const Eigen::Vector3d tip = D::kBoltRadius * e_r;
    Eigen::Vector3d end = tip;
    for (int k = 2; k >= 0; --k) {
      root[k] = end - D::kLinkLengths[k] * direction[k];
      end = root[k];
    }
    const Eigen::Vector3d axes[3] = {-e_r, e_t, e_t};

    FingerStiffnessModel finger;
    const Eigen::Vector3d c_axis = -e_r, b_axis = z, a_axis = b_axis.cross(c_axis);
    finger.fingertip_in_object.rotation.col(0) = a_axis;
    finger.fingertip_in_object.rotation.col(1) = b_axis;
    finger.fingertip_in_object.rotation.col(2) = c_axis;
    finger.fingertip_in_object.position = tip;
    const Eigen::Matrix3d R_dc = finger.fingertip_in_object.rotation.transpose();

    finger.jacobian.resize(6, 3);
    for (int k = 0; k < 3; ++k) {
      // A revolute joint at root[k] about axes[k]: the tip moves with axis x (tip - root).
      finger.jacobian.col(k).head<3>() = R_dc * axes[k].cross(tip - root[k]);
      finger.jacobian.col(k).tail<3>() = R_dc * axes[k];
    }
    for (int k = 0; k < 3; ++k) {
      FingerLink link;
      link.section = SolidCircularSection(D::kLinkLengths[k], D::kLinkDiameter,
                                          kAluminiumYoungsModulus, kAluminiumShearModulus);
      Eigen::Matrix3d r_co;
      r_co.col(0) = direction[k];
      r_co.col(2) = e_t;
      r_co.col(1) = e_t.cross(direction[k]);
      const Eigen::Vector3d distal_end = root[k] + D::kLinkLengths[k] * direction[k];
      link.pose_in_fingertip.rotation = R_dc * r_co;
      link.pose_in_fingertip.position = R_dc * (distal_end - tip);
      finger.links.push_back(link);
    }
    hand.fingers.push_back(std::move(finger));
  }
  return hand;
}

}  // namespace handsim::stiffness
