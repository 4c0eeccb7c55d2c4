// TaskSpaceModel: what a finger controller of paper 003 believes about its finger -- joint-space
// dynamics M, V qd, G (eq 1) and the scalar task coordinate r with its Jacobian (eq 2) -- and the
// projection of those into the task space of r (eq 3-4). Blocks use it without knowing the plant.
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace handsim {

/// The most generalised coordinates a finger model may have.
inline constexpr int kMaxTaskDofs = 4;

/// Fixed-capacity types, so that nothing on the hot path allocates.
using DofVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTaskDofs, 1>;
using DofMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskDofs, kMaxTaskDofs>;

struct TaskSpaceTerms {
  DofMatrix mass;              ///< M(q) [kg m^2]
  DofVector coriolis;          ///< V(q, qd) qd [N m]
  DofVector gravity;           ///< G(q) [N m]
  double r = 0;                ///< task coordinate [m]
  DofVector jacobian;          ///< J = dr/dq, as a column [m/rad]
  double jacobian_dot_qd = 0;  ///< (dJ/dt) qd [m/s^2]
};

/// A controller's model of a finger in its task coordinate r (the controller's *estimate*; the
/// plant's true model may differ). Immutable, thread-safe, allocation-free Compute.
class TaskSpaceModel {
 public:
  virtual ~TaskSpaceModel() = default;
  virtual int num_dofs() const = 0;
  /// Fills every field of `terms` for the generalised coordinates q and rates qd (both
  /// num_dofs()); the vectors and M come out num_dofs() long / square.
  virtual void Compute(const DofVector& q, const DofVector& qd, TaskSpaceTerms* terms) const = 0;
};

/// The task-space view of eq 3-4 (with the errata's eq 4), J a column:
///   M_bar = (J^T M^-1 J)^-1, J_bar = M^-1 J M_bar, V_bar r_dot = J_bar^T (V qd) - M_bar Jdot qd,
///   G_bar = J_bar^T G,
/// so that M_bar r'' + V_bar r' + G_bar = J_bar^T tau for the finger M q'' + V qd + G = tau.
struct TaskSpaceDynamics {
  bool valid = false;  ///< false where J^T M^-1 J is not > 0 (J = 0, or M not positive definite)
  double m_bar = 0;    ///< M_bar [kg]
  DofVector m_inv_j;   ///< M^-1 J [m/(kg m^2)]
  DofVector j_bar;     ///< J_bar = M^-1 J M_bar [rad/m]
  double v_bar_r_dot = 0;  ///< V_bar r_dot [N]
  double g_bar = 0;        ///< G_bar [N]
};

/// Solves (scale M) x = b for a symmetric positive definite M of size n <= kMaxTaskDofs (its lower
/// triangle read; column-major, leading dimension `ld`) by Cholesky in plain loops: the
/// arithmetic of Eigen's LLT without its dynamic-size bookkeeping (the controllers' matrices are
/// 1x1 to 4x4). Returns false where a pivot is not > 0 (not positive definite, or NaN); x is
/// then unspecified.
inline bool SolvePositiveDefinite(int n, const double* M, int ld, double scale, const double* b,
                                  double* x) {
  double L[kMaxTaskDofs][kMaxTaskDofs];
  for (int k = 0; k < n; ++k) {
    double pivot = scale * M[k + k * ld];
    for (int j = 0; j < k; ++j) pivot -= L[k][j] * L[k][j];
    if (!(pivot > 0)) return false;
    L[k][k] = std::sqrt(pivot);
    for (int i = k + 1; i < n; ++i) {
      double v = scale * M[i + k * ld];
      for (int j = 0; j < k; ++j) v -= L[i][j] * L[k][j];
      L[i][k] = v / L[k][k];
    }
  }
  double y[kMaxTaskDofs];
  for (int i = 0; i < n; ++i) {
    double v = b[i];
    for (int j = 0; j < i; ++j) v -= L[i][j] * y[j];
    y[i] = v / L[i][i];
  }
  for (int i = n - 1; i >= 0; --i) {
    double v = y[i];
    for (int j = i + 1; j < n; ++j) v -= L[j][i] * x[j];
    x[i] = v / L[i][i];
  }
  return true;
}

/// Projects `terms` after scaling M, V qd and G by `mass_scale` (a uniform mass error scales all
/// three; J and Jdot qd are kinematic and stay). Allocation-free.
inline TaskSpaceDynamics ProjectToTaskSpace(const TaskSpaceTerms& terms, double mass_scale = 1.0) {
  TaskSpaceDynamics out;
  const int n = static_cast<int>(terms.jacobian.size());
  out.m_inv_j = DofVector::Zero(n);
  out.j_bar = DofVector::Zero(n);
  double m_inv_j[kMaxTaskDofs];
  if (!SolvePositiveDefinite(n, terms.mass.data(), static_cast<int>(terms.mass.rows()), mass_scale,
                             terms.jacobian.data(), m_inv_j))
    return out;
  double w = 0;  // J^T M^-1 J = 1 / M_bar
  for (int i = 0; i < n; ++i) w += terms.jacobian[i] * m_inv_j[i];
  for (int i = 0; i < n; ++i) out.m_inv_j[i] = m_inv_j[i];
  if (!(w > 0) || !std::isfinite(w)) return out;
  out.valid = true;
  out.m_bar = 1.0 / w;
  double coriolis = 0, gravity = 0;
  for (int i = 0; i < n; ++i) {
    out.j_bar[i] = out.m_bar * m_inv_j[i];
    coriolis += out.j_bar[i] * terms.coriolis[i];
    gravity += out.j_bar[i] * terms.gravity[i];
  }
  out.v_bar_r_dot = mass_scale * coriolis - out.m_bar * terms.jacobian_dot_qd;
  out.g_bar = mass_scale * gravity;
  return out;
}

}  // namespace handsim
