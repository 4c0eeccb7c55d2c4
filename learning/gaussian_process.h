// Gaussian process regression of trajectories (paper 004 eq 17), one input t [s] and any number
// of outputs q^i (joint angles [rad], ...) sharing the hyperparameters:
//   q^i(t) = c_t^T (C + sigma_q I)^-1 q^i,                                   eq 17a
//   c(t, t') = sigma_n exp(-(t - t')^2 / l^2),                               eq 17b
// exactly as printed: the length scale l divides (t - t')^2 without the usual factor 2, i.e. it is
// sqrt(2) times the "2 l^2" convention's. sigma_n is the signal variance [output unit^2],
// sigma_q the noise variance [output unit^2], l the length scale [s]. The system is solved by a
// Cholesky factorisation; if C + sigma_q I is numerically singular (noise-free data sampled
// densely), a jitter of 1e-12 sigma_n, then 10x more up to 1e-6 sigma_n, is added to the diagonal.
// Hyperparameters are given, or fitted by maximising the log marginal likelihood with NLopt.
#pragma once

#include <Eigen/Core>

namespace handsim::learning {

struct GaussianProcessHyperparameters {
  double signal_variance = 1.0;  ///< sigma_n [output unit^2], > 0
  double length_scale = 1.0;     ///< l [s], > 0
  double noise_variance = 1e-6;  ///< sigma_q [output unit^2], >= 0
};

/// The squared-exponential covariance of eq 17b.
double SquaredExponential(double t, double t_prime, const GaussianProcessHyperparameters& h);

class GaussianProcess {
 public:
  /// times: N distinct finite times [s] (N >= 1); outputs: N x m (one row per time).
  GaussianProcess(const Eigen::Ref<const Eigen::VectorXd>& times,
                  const Eigen::Ref<const Eigen::MatrixXd>& outputs,
                  const GaussianProcessHyperparameters& hyperparameters);

  int num_outputs() const { return static_cast<int>(weights_.cols()); }
  const GaussianProcessHyperparameters& hyperparameters() const { return hyperparameters_; }
  /// The jitter added to the diagonal (0 if none was needed) [output unit^2].
  double jitter() const { return jitter_; }

  /// Posterior mean of eq 17a at t, all outputs (mean.size() == num_outputs()). No allocation:
  /// O(N m) per query.
  void Predict(double t, Eigen::Ref<Eigen::VectorXd> mean) const;
  /// Time derivative of the posterior mean at t, all outputs: d/dt of eq 17a, with
  /// dc(t, t_i)/dt = -2 (t - t_i) / l^2 c(t, t_i). No allocation.
  void PredictDerivative(double t, Eigen::Ref<Eigen::VectorXd> rate) const;
  /// Posterior variance of any output at t (without the noise): c(t,t) - c_t^T (C + s I)^-1 c_t.
  double PredictVariance(double t) const;
  /// Log marginal likelihood of the training outputs, summed over the outputs.
  double LogMarginalLikelihood() const { return log_marginal_likelihood_; }

 private:
  Eigen::VectorXd times_;
  GaussianProcessHyperparameters hyperparameters_;
  double jitter_ = 0.0;
  Eigen::MatrixXd cholesky_;  // lower factor of C + (sigma_q + jitter) I
  Eigen::MatrixXd weights_;   // (C + sigma_q I)^-1 q, N x m
  double log_marginal_likelihood_ = 0.0;
};

struct GaussianProcessFitOptions {
  GaussianProcessHyperparameters initial;  ///< start of the search
  double min_length_scale = 1e-3;          ///< [s]
  double max_length_scale = 1e3;           ///< [s]
  double min_noise_variance = 1e-10;       ///< [output unit^2]
  int max_evaluations = 400;
};

/// Hyperparameters maximising the log marginal likelihood (NLopt, derivative-free BOBYQA in
/// log-parameters within the bounds; deterministic).
GaussianProcessHyperparameters FitGaussianProcessHyperparameters(
    const Eigen::Ref<const Eigen::VectorXd>& times, const Eigen::Ref<const Eigen::MatrixXd>& outputs,
    const GaussianProcessFitOptions& options = {});

}  // namespace handsim::learning
