// Gaussian mixture models with full covariances: the density of paper 002 eq 10 and paper 004
// eq 16/18, fitted by EM (from a seeded k-means++ start, with a covariance floor, the
// log-likelihood in log-sum-exp form, stopping on its relative change), model selection by BIC,
// and paper 002's "inside the workspace" likelihood threshold set from a coverage fraction.
//
// Units: a mixture lives in the units of its data (SI: m, rad, N/m, ...). A density has the units
// of 1 / (product of the data's units); its logarithm is therefore only meaningful for a fixed
// choice of units.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace handsim::learning {

class GaussianMixture {
 public:
  /// The largest dimension whose density queries run without heap allocation.
  static constexpr int kMaxDimension = 32;

  /// weights > 0 summing to 1 (within 1e-9; they are then normalised exactly), means of one
  /// dimension d <= kMaxDimension, covariances d x d symmetric positive definite. Throws
  /// std::invalid_argument otherwise.
  GaussianMixture(std::vector<double> weights, std::vector<Eigen::VectorXd> means,
                  std::vector<Eigen::MatrixXd> covariances);

  int dimension() const { return dimension_; }
  int num_components() const { return static_cast<int>(weights_.size()); }
  double weight(int k) const { return weights_[static_cast<std::size_t>(k)]; }
  const Eigen::VectorXd& mean(int k) const { return means_[static_cast<std::size_t>(k)]; }
  const Eigen::MatrixXd& covariance(int k) const { return covariances_[static_cast<std::size_t>(k)]; }

  /// log N(x; m_k, C_k). No heap allocation.
  double ComponentLogDensity(int k, const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// log p(x), p(x) = sum_k pi_k N(x; m_k, C_k) (paper 002 eq 10), by log-sum-exp. No allocation.
  double LogDensity(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  double Density(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// log p of each row of `samples` (n x d).
  Eigen::VectorXd LogDensities(const Eigen::Ref<const Eigen::MatrixXd>& samples) const;
  /// sum over the rows of `samples` of log p.
  double LogLikelihood(const Eigen::Ref<const Eigen::MatrixXd>& samples) const;
  /// Free parameters: (K - 1) weights + K d means + K d (d + 1) / 2 covariances.
  int NumFreeParameters() const;
  /// Bayesian information criterion, -2 log L + (free parameters) ln n; lower is better.
  double Bic(const Eigen::Ref<const Eigen::MatrixXd>& samples) const;

 private:
  int dimension_;
  std::vector<double> weights_;
  std::vector<Eigen::VectorXd> means_;
  std::vector<Eigen::MatrixXd> covariances_;
  std::vector<Eigen::MatrixXd> inverse_cholesky_;  // W_k = L_k^-1, C_k = L_k L_k^T, lower
  std::vector<double> log_normalisers_;  // log pi_k - d/2 log(2 pi) - log det L_k
};

struct EmOptions {
  int components = 2;                  ///< K, >= 1
  int max_iterations = 500;            ///< >= 1
  double relative_tolerance = 1e-10;   ///< stop when |L_t - L_t-1| <= tol |L_t-1|; [0, 1)
  /// Added to every covariance's diagonal at each M-step [data units^2], >= 0. Keeps a component
  /// that collapses onto few points (or data without spread along an axis) invertible. 0 gives
  /// plain maximum likelihood, whose log-likelihood never decreases.
  double covariance_floor = 1e-9;
  std::uint64_t seed = 1;              ///< k-means++ start
  int kmeans_iterations = 10;          ///< Lloyd iterations after the k-means++ seeding, >= 0
};

struct EmResult {
  GaussianMixture model;
  /// Total log-likelihood of the samples under each successive parameter set; the last entry is
  /// that of `model`.
  std::vector<double> log_likelihood_history;
  int iterations = 0;
  bool converged = false;
};

/// EM for a full-covariance mixture. `samples`: one sample per row (n x d, d <= kMaxDimension),
/// at least d + 1 samples and at least K, all finite. Deterministic for a given options.seed.
EmResult FitGaussianMixture(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                            const EmOptions& options = {});

struct BicSelection {
  EmResult best;
  std::vector<int> components;  ///< the K tried
  std::vector<double> bic;      ///< the BIC of each
};

/// Fits K = min_components ... max_components and keeps the lowest BIC.
BicSelection SelectComponentsByBic(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                   int min_components, int max_components, EmOptions options = {});

/// The density threshold L_thresh of paper 002 (section IV.A) as a log-density: the largest
/// log L such that at least `coverage` of the training samples have log p(x) >= log L ("about
/// 95 %": 0.9545, two standard deviations). coverage in (0, 1]. Prefer it to
/// CoverageDensityThreshold: in many dimensions, or in small units, p(x) itself under- or
/// overflows a double while log p(x) does not.
double CoverageLogDensityThreshold(const GaussianMixture& model,
                                   const Eigen::Ref<const Eigen::MatrixXd>& training_samples,
                                   double coverage = 0.9545);

/// exp(CoverageLogDensityThreshold(...)): L_thresh itself. A point x is inside the workspace if
/// p(x) >= L_thresh. Can be 0 or inf where the log-density is not representable as a density.
double CoverageDensityThreshold(const GaussianMixture& model,
                                const Eigen::Ref<const Eigen::MatrixXd>& training_samples,
                                double coverage = 0.9545);

/// Paper 002's "inside the workspace" test in log-densities: log p(x) >= log_threshold (from
/// CoverageLogDensityThreshold). No allocation.
inline bool InsideWorkspace(const GaussianMixture& model,
                            const Eigen::Ref<const Eigen::VectorXd>& x, double log_threshold) {
  return model.LogDensity(x) >= log_threshold;
}

}  // namespace handsim::learning
