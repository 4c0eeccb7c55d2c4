// Testing entries into the training problems of stable_ds.cc and windowed_impedance.cc: their
// objectives and constraints with the analytic gradients that the NLopt solvers use, for given
// parameters, so that tests can check the gradients against finite differences. Not for
// applications: the parameter layouts are those of the solvers and may change with them.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace handsim::learning::testing {

/// The SEDS training objective (stable_ds.cc): mean squared velocity error, scaled by
/// 1 / sum |x'_i|^2, for positions and velocities (N x d each), target x*, the gating covariances
/// S_k (kept fixed) and epsilon. parameters: for each component k the d^2 matrix parameters (L_k's
/// lower triangle column by column, then U_k's strict upper triangle column by column), then the
/// K gating means (d each), then the K log-priors: K (d^2 + d + 1) values. Writes dJ/dparameters
/// into gradient (same size) and returns J.
double StableDsObjective(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                         const Eigen::Ref<const Eigen::MatrixXd>& velocities,
                         const Eigen::Ref<const Eigen::VectorXd>& target,
                         const std::vector<Eigen::MatrixXd>& gating_covariances,
                         double min_contraction,
                         const Eigen::Ref<const Eigen::VectorXd>& parameters,
                         Eigen::Ref<Eigen::VectorXd> gradient);

/// The bounded windowed-impedance problem (windowed_impedance.cc) in its scaled variables z =
/// [K / k_scale (d^2, or L with K = k_scale L L^T when positive_semidefinite), D / d_scale (d^2,
/// only with velocities), (x_r - centre) / x_scale (d)], column-major blocks.
struct ImpedanceProblem {
  Eigen::MatrixXd positions;   ///< N x d [m]
  Eigen::MatrixXd velocities;  ///< N x d [m/s]; empty: no damping
  Eigen::MatrixXd forces;      ///< N x d [N]
  bool positive_semidefinite = false;
  double k_scale = 1.0;                ///< [N/m]
  double d_scale = 1.0;                ///< [N*s/m]
  double x_scale = 1.0;                ///< [m]
  Eigen::VectorXd centre;              ///< [m]
  Eigen::VectorXd reference_velocity;  ///< x_r' [m/s] (only with velocities)
  double objective_scale = 1.0;        ///< [1/N^2]
};

/// Eq 13 (eq 12 with damping), scaled; gradient in z.
double ImpedanceObjective(const ImpedanceProblem& problem,
                          const Eigen::Ref<const Eigen::VectorXd>& z,
                          Eigen::Ref<Eigen::VectorXd> gradient);
/// (|x_r - x(sample)|^2 - limit^2) / x_scale^2 (eq 14); gradient in z.
double ImpedanceDistanceConstraint(const ImpedanceProblem& problem, int sample, double limit,
                                   const Eigen::Ref<const Eigen::VectorXd>& z,
                                   Eigen::Ref<Eigen::VectorXd> gradient);
/// (L L^T)_row,col - limit, row >= col (eq 14 under K = k_scale L L^T); gradient in z.
double ImpedanceEntryConstraint(const ImpedanceProblem& problem, int row, int col, double limit,
                                const Eigen::Ref<const Eigen::VectorXd>& z,
                                Eigen::Ref<Eigen::VectorXd> gradient);

}  // namespace handsim::learning::testing
