#include "blocks/stiffness/achievable_stiffness.h"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/check.h"

namespace handsim::stiffness {

namespace {

[[noreturn]] void Fail(const std::string& function, const std::string& what) {
  throw std::invalid_argument("handsim::stiffness::" + function + ": " + what);
}

void CheckBounds(const std::string& function, double k_min, double k_max) {
  if (!(k_min > 0) || !std::isfinite(k_min) || !(k_max >= k_min) || !std::isfinite(k_max))
    Fail(function, "the joint stiffness bounds must be finite with 0 < k_min <= k_max, not [" +
                       FormatNumber(k_min) + ", " + FormatNumber(k_max) + "] N*m/rad");
}

// The forward model K_C(u) (eq 5-11) with its derivatives: dK_C/du_j = c_j b_j b_j^T, c_j = 1/k_j,
// b_j = G^T K_P (H J) e_j (the contact compliance H J diag(c) J^T H^T + H C_s H^T loses
// c_j a_j a_j^T per unit of u_j, so K_P gains c_j K_P a_j a_j^T K_P).
class GraspModel {
 public:
  explicit GraspModel(const HandStiffnessModel& hand)
      : hand_(hand),
        grasp_matrix_(GraspMatrix(hand)),
        contact_jacobian_(ContactSelectionMatrix(hand) * HandJacobian(hand)) {}

  int num_joints() const { return hand_.num_joints(); }

  // K_C at u; `b` (6 x m) and `c` (m) for the derivatives.
  Matrix6d Evaluate(const Eigen::VectorXd& u, Matrix6Xd* b, Eigen::VectorXd* c) const {
    const Eigen::VectorXd k = u.array().exp();
    const Eigen::MatrixXd KP = ContactStiffness(hand_, k);
    const Eigen::MatrixXd GtKP = grasp_matrix_.transpose() * KP;
    *b = GtKP * contact_jacobian_;
    *c = k.cwiseInverse();
    const Matrix6d K = GtKP * grasp_matrix_;
    return 0.5 * (K + K.transpose());
  }

 private:
  const HandStiffnessModel& hand_;
  Eigen::MatrixXd grasp_matrix_;      // G, h x 6
  Eigen::MatrixXd contact_jacobian_;  // H J, h x m
};

// A function of the grasp stiffness K_C(u) and its derivatives' factors b, c (see GraspModel),
// writing its gradient in u when asked.
using GraspFunction = std::function<double(const Matrix6d& K, const Matrix6Xd& b,
                                           const Eigen::VectorXd& c, Eigen::VectorXd* gradient)>;

// -log(K_aa / r) <= 0, i.e. K_aa >= r: d/du_j = -c_j b_aj^2 / K_aa.
GraspFunction AtLeast(int axis, double r) {
  return [axis, r](const Matrix6d& K, const Matrix6Xd& b, const Eigen::VectorXd& c,
                   Eigen::VectorXd* g) {
    if (g != nullptr)
      *g = -(c.array() * b.row(axis).transpose().array().square() / K(axis, axis)).matrix();
    return -std::log(K(axis, axis) / r);
  };
}

AchievableExtreme Maximise(const std::string& function, const HandStiffnessModel& hand,
                           double k_min, double k_max,
                           const solvers::GlobalBoxSearchOptions& search,
                           const GraspFunction& negated_value,
                           const std::vector<GraspFunction>& constraints = {}) {
  CheckBounds(function, k_min, k_max);
  const GraspModel model(hand);
  const int m = model.num_joints();
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(m, std::log(k_min));
  const Eigen::VectorXd upper = Eigen::VectorXd::Constant(m, std::log(k_max));
  // Refuse a hand the forward model refuses before searching (it would only throw inside NLopt).
  GraspStiffness(hand, Eigen::VectorXd::Constant(m, std::sqrt(k_min * k_max)));
  auto in_u = [&model](const GraspFunction& f) -> solvers::BoxObjective {
    return [&model, &f](const Eigen::VectorXd& u, Eigen::VectorXd* gradient) {
      Matrix6Xd b;
      Eigen::VectorXd c;
      const Matrix6d K = model.Evaluate(u, &b, &c);
      return f(K, b, c, gradient);
    };
  };
  std::vector<solvers::BoxObjective> constraints_in_u;
  for (const GraspFunction& c : constraints) constraints_in_u.push_back(in_u(c));
  const solvers::GlobalBoxSearchResult found =
      constraints.empty() ? solvers::MinimiseOverBox(in_u(negated_value), lower, upper, search)
                          : solvers::MinimiseOverBoxSubjectTo(in_u(negated_value), constraints_in_u,
                                                              lower, upper, search);
  AchievableExtreme extreme;
  extreme.joint_stiffness = found.x.array().exp();
  extreme.joint_stiffness = extreme.joint_stiffness.cwiseMax(k_min).cwiseMin(k_max);
  extreme.grasp_stiffness = GraspStiffness(hand, extreme.joint_stiffness);
  extreme.evaluations = found.evaluations;
  return extreme;
}

}  // namespace

double LateralStiffnessRatio(const Matrix6d& grasp_stiffness) {
  if (!(grasp_stiffness(1, 1) > 0))
    Fail("LateralStiffnessRatio",
         "K(1, 1) must be > 0, not " + FormatNumber(grasp_stiffness(1, 1)));
  return grasp_stiffness(0, 0) / grasp_stiffness(1, 1);
}

double ComplianceCentreHeight(const Matrix6d& grasp_stiffness) {
  Eigen::LLT<Matrix6d> llt(grasp_stiffness);
  if (llt.info() != Eigen::Success)
    Fail("ComplianceCentreHeight", "the grasp stiffness must be positive definite");
  const Matrix6d C = llt.solve(Matrix6d::Identity());
  return -C(4, 0) / C(4, 4);
}

AchievableExtreme MaximiseLateralStiffnessRatio(const HandStiffnessModel& hand, double k_min,
                                                double k_max,
                                                const solvers::GlobalBoxSearchOptions& search,
                                                double min_rotational_stiffness) {
  const std::string f = "MaximiseLateralStiffnessRatio";
  if (!(min_rotational_stiffness >= 0) || !std::isfinite(min_rotational_stiffness))
    Fail(f, "min_rotational_stiffness must be finite and >= 0 N*m/rad, not " +
                FormatNumber(min_rotational_stiffness));
  std::vector<GraspFunction> constraints;
  if (min_rotational_stiffness > 0)
    constraints = {AtLeast(3, min_rotational_stiffness), AtLeast(4, min_rotational_stiffness)};
  // Minimise -log(K_00 / K_11): d/du_j = -c_j (b_0j^2 / K_00 - b_1j^2 / K_11).
  AchievableExtreme e = Maximise(
      f, hand, k_min, k_max, search,
      [](const Matrix6d& K, const Matrix6Xd& b, const Eigen::VectorXd& c, Eigen::VectorXd* g) {
        if (g != nullptr)
          *g = -(c.array() * (b.row(0).transpose().array().square() / K(0, 0) -
                              b.row(1).transpose().array().square() / K(1, 1)))
                    .matrix();
        return -std::log(K(0, 0) / K(1, 1));
      },
      constraints);
  e.value = LateralStiffnessRatio(e.grasp_stiffness);
  return e;
}

AchievableExtreme MaximiseComplianceCentreHeight(const HandStiffnessModel& hand, double k_min,
                                                 double k_max,
                                                 const solvers::GlobalBoxSearchOptions& search) {
  // Minimise -z, z = -C_40 / C_44. With q_j = C b_j, dC/du_j = -c_j q_j q_j^T, so
  // dz/du_j = c_j q_4j (q_0j C_44 - C_40 q_4j) / C_44^2.
  AchievableExtreme e = Maximise(
      "MaximiseComplianceCentreHeight", hand, k_min, k_max, search,
      [](const Matrix6d& K, const Matrix6Xd& b, const Eigen::VectorXd& c, Eigen::VectorXd* g) {
        const Matrix6d C = K.llt().solve(Matrix6d::Identity());
        if (g != nullptr) {
          const Matrix6Xd q = C * b;
          const Eigen::ArrayXd q0 = q.row(0).transpose().array(), q4 = q.row(4).transpose().array();
          *g = -(c.array() * q4 * (q0 * C(4, 4) - C(4, 0) * q4) / (C(4, 4) * C(4, 4))).matrix();
        }
        return C(4, 0) / C(4, 4);
      });
  e.value = ComplianceCentreHeight(e.grasp_stiffness);
  return e;
}

}  // namespace handsim::stiffness
