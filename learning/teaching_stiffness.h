// Paper 004 section 4: stiffness taught by physical interaction.
//  - WindowedCovariance: the empirical covariance of the filtered interaction signal xi over the
//    last M samples (the window [t - S, t]), eq 7a/7b (normalised by M), and its
//    eigen-decomposition Sigma = Q Lambda Q^T, eq 9.
//  - eq 8 (bars restored by the errata): k = k_max for sigma < lambda_low, linear from k_max down
//    to k_min for lambda_low < sigma < lambda_high, k_min above lambda_high. In joint space it maps
//    each diagonal element of Sigma; in Cartesian space each eigenvalue, and K = Q Gamma Q^T
//    (eq 10).
//  - eq 11: grasp pressure psi from the agonist and antagonist skin pressures.
//  - eq 12: stiffness raised by pressure and lowered by perturbation, clipped to [k_min, k_max]
//    (errata).
// Units: xi in its own unit u (m of position error, or N / N*m of sensed interaction); sigma,
// lambda_low, lambda_high in u^2; stiffness in N/m (Cartesian) or N*m/rad (joints); pressures in
// the skin's unit p (e.g. Pa) for psi, psi_low, psi_high, epsilon.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <vector>

namespace handsim::learning {

/// Eq 8's parameters: stiffness bounds [k_min, k_max] and the intensities at which the stiffness
/// starts dropping (lambda_low) and reaches k_min (lambda_high). 0 <= k_min <= k_max,
/// 0 <= lambda_low < lambda_high. Paper 004: k_max = 1000 N/m, k_min = 70 N/m.
struct PerturbationStiffnessMap {
  double k_min = 70.0;      ///< [N/m]
  double k_max = 1000.0;    ///< [N/m]
  double lambda_low = 0.0;  ///< [u^2]
  double lambda_high = 1.0; ///< [u^2]
};

/// Eq 12's parameters (with the default stiffness k_d and the pressure thresholds).
/// k_min <= k_d <= k_max, 0 <= psi_low < psi_high, 0 <= lambda_low < lambda_high.
struct PressureStiffnessMap {
  double k_min = 70.0;      ///< [N/m]
  double k_default = 535.0; ///< k_d [N/m]
  double k_max = 1000.0;    ///< [N/m]
  double psi_low = 0.0;     ///< [p]
  double psi_high = 1.0;    ///< [p]
  double lambda_low = 0.0;  ///< [u^2]
  double lambda_high = 1.0; ///< [u^2]
};

/// Eq 8 for one intensity sigma (a variance or an eigenvalue) [u^2] -> stiffness.
double PerturbationStiffness(double sigma, const PerturbationStiffnessMap& map);
/// Joint space: eq 8 applied to each diagonal element of Sigma.
Eigen::VectorXd JointStiffnessFromCovariance(const Eigen::Ref<const Eigen::MatrixXd>& covariance,
                                             const PerturbationStiffnessMap& map);
/// Cartesian space: eq 9-10, K = Q diag(eq 8 of lambda_i) Q^T.
Eigen::MatrixXd CartesianStiffnessFromCovariance(const Eigen::Ref<const Eigen::MatrixXd>& covariance,
                                                 const PerturbationStiffnessMap& map);

/// Eq 11: psi = h (max Psi_a + max Psi_b) / 2, h = 1 if |max Psi_a - max Psi_b| < epsilon, else 0.
double GraspPressure(const Eigen::Ref<const Eigen::VectorXd>& agonist,
                     const Eigen::Ref<const Eigen::VectorXd>& antagonist, double epsilon);
/// Eq 12 for one eigenvalue lambda [u^2] at pressure psi [p], clipped to [k_min, k_max].
double PressureAndPerturbationStiffness(double psi, double lambda, const PressureStiffnessMap& map);
/// Eq 10 with eq 12's eigenvalues.
Eigen::MatrixXd CartesianStiffnessFromPressure(const Eigen::Ref<const Eigen::MatrixXd>& covariance,
                                               double psi, const PressureStiffnessMap& map);

/// Eq 9-10 with fixed-size matrices (no allocation, for blocks): K = Q diag(map(lambda_i)) Q^T
/// from Sigma = Q Lambda Q^T, `eigenvalue_map` eq 8 or eq 12 of one eigenvalue.
template <class EigenvalueMap>
Eigen::Matrix3d StiffnessAlongCovarianceAxes(const Eigen::Matrix3d& covariance,
                                             const EigenvalueMap& eigenvalue_map) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);  // eq 9
  Eigen::Vector3d gamma;
  for (int i = 0; i < 3; ++i) gamma[i] = eigenvalue_map(eigen.eigenvalues()[i]);
  return eigen.eigenvectors() * gamma.asDiagonal() * eigen.eigenvectors().transpose();  // eq 10
}

/// Eq 7 over the columns of `samples` (dimension x M, in any order), 1/M normalisation, into
/// `covariance` (dimension x dimension). No allocation.
void SampleCovariance(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                      Eigen::Ref<Eigen::MatrixXd> covariance);

/// The covariance of the last `window_samples` samples (eq 7): a ring buffer, no allocation per
/// sample.
class WindowedCovariance {
 public:
  /// dimension >= 1; window_samples M >= 2 (S = M * sample period).
  WindowedCovariance(int dimension, int window_samples);
  void Push(const Eigen::Ref<const Eigen::VectorXd>& xi);
  /// True once M samples have been pushed; before that the statistics use the samples so far.
  bool full() const { return count_ >= window_; }
  int size() const { return std::min(count_, window_); }
  /// mu_t of eq 7b.
  Eigen::VectorXd Mean() const;
  /// Sigma_t of eq 7a (1/M normalisation, as printed). Zero before two samples.
  Eigen::MatrixXd Covariance() const;
  void Reset() { count_ = 0; next_ = 0; }

 private:
  int dimension_;
  int window_;
  int count_ = 0;
  int next_ = 0;
  Eigen::MatrixXd samples_;  // dimension x M
};

}  // namespace handsim::learning
