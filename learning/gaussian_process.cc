#include "learning/gaussian_process.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "learning/validation.h"

namespace handsim::learning {

namespace {

constexpr const char* kLearner = "GaussianProcess";

void CheckData(const Eigen::Ref<const Eigen::VectorXd>& times,
               const Eigen::Ref<const Eigen::MatrixXd>& outputs) {
  if (times.size() < 1 || outputs.rows() != times.size() || outputs.cols() < 1) {
    ThrowInvalidInput(kLearner, "times/outputs",
                      "need N >= 1 times and an N x m output matrix (got " +
                          std::to_string(times.size()) + " times, " + std::to_string(outputs.rows()) +
                          " x " + std::to_string(outputs.cols()) + " outputs)");
  }
  RequireFinite(times, kLearner, "times");
  RequireFinite(outputs, kLearner, "outputs");
}

}  // namespace

double SquaredExponential(double t, double t_prime, const GaussianProcessHyperparameters& h) {
  const double difference = t - t_prime;
  // paper 004, eq 17b as printed: exp(-(t - t')^2 / l^2), no factor 2.
  return h.signal_variance * std::exp(-difference * difference / (h.length_scale * h.length_scale));
}

GaussianProcess::GaussianProcess(const Eigen::Ref<const Eigen::VectorXd>& times,
                                 const Eigen::Ref<const Eigen::MatrixXd>& outputs,
                                 const GaussianProcessHyperparameters& hyperparameters)
    : times_(times), hyperparameters_(hyperparameters) {
  CheckData(times, outputs);
  const double kMax = std::numeric_limits<double>::max();
  RequireInRange(hyperparameters.signal_variance, std::numeric_limits<double>::min(), kMax, kLearner,
                 "signal_variance sigma_n", "output unit^2");
  RequireInRange(hyperparameters.length_scale, std::numeric_limits<double>::min(), kMax, kLearner,
                 "length_scale l", "s");
  RequireInRange(hyperparameters.noise_variance, 0.0, kMax, kLearner, "noise_variance sigma_q",
                 "output unit^2");
  const Eigen::Index n = times.size();
  Eigen::MatrixXd covariance(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) covariance(i, j) = SquaredExponential(times[i], times[j], hyperparameters);
  }
  covariance.diagonal().array() += hyperparameters.noise_variance;
  // Cholesky with jitter: noise-free, densely sampled smooth data make C numerically singular.
  // A factorisation counts only if its smallest pivot^2 exceeds 1e-14 sigma_n (condition number
  // below ~1e14), so that the weights are not rounding noise.
  Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  auto acceptable = [&] {
    if (llt.info() != Eigen::Success) return false;
    const double pivot = llt.matrixLLT().diagonal().minCoeff();
    return pivot * pivot > 1e-14 * hyperparameters.signal_variance;
  };
  for (double scale = 1e-12; !acceptable(); scale *= 10.0) {
    if (scale > 1e-6) {
      ThrowInvalidInput(kLearner, "times",
                        "C + sigma_q I is singular even with a jitter of 1e-6 sigma_n (duplicate "
                        "times with different outputs, or sigma_q = 0 on dense samples): raise "
                        "noise_variance or remove duplicates");
    }
    jitter_ = scale * hyperparameters.signal_variance;
    Eigen::MatrixXd jittered = covariance;
    jittered.diagonal().array() += jitter_;
    llt.compute(jittered);
  }
  cholesky_ = llt.matrixL();
  weights_ = llt.solve(outputs);  // (C + sigma_q I)^-1 q of eq 17a, precomputed
  // log p(q | t) = -1/2 q^T A^-1 q - 1/2 log det A - N/2 log 2 pi, per output.
  const double log_det = 2.0 * cholesky_.diagonal().array().log().sum();
  log_marginal_likelihood_ = 0.0;
  for (Eigen::Index k = 0; k < outputs.cols(); ++k) {
    log_marginal_likelihood_ += -0.5 * outputs.col(k).dot(weights_.col(k)) - 0.5 * log_det -
                                0.5 * static_cast<double>(n) * std::log(2.0 * std::numbers::pi);
  }
}

void GaussianProcess::Predict(double t, Eigen::Ref<Eigen::VectorXd> mean) const {
  if (mean.size() != weights_.cols()) {
    ThrowInvalidInput(kLearner, "prediction", "output needs " + std::to_string(weights_.cols()) + " elements");
  }
  mean.setZero();
  for (Eigen::Index i = 0; i < times_.size(); ++i) {  // paper 004, eq 17a: c_t^T weights
    const double c = SquaredExponential(t, times_[i], hyperparameters_);
    for (Eigen::Index k = 0; k < weights_.cols(); ++k) mean[k] += c * weights_(i, k);
  }
}

void GaussianProcess::PredictDerivative(double t, Eigen::Ref<Eigen::VectorXd> rate) const {
  if (rate.size() != weights_.cols()) {
    ThrowInvalidInput(kLearner, "prediction", "output needs " + std::to_string(weights_.cols()) + " elements");
  }
  rate.setZero();
  const double l2 = hyperparameters_.length_scale * hyperparameters_.length_scale;
  for (Eigen::Index i = 0; i < times_.size(); ++i) {
    const double dc = -2 * (t - times_[i]) / l2 * SquaredExponential(t, times_[i], hyperparameters_);
    for (Eigen::Index k = 0; k < weights_.cols(); ++k) rate[k] += dc * weights_(i, k);
  }
}

double GaussianProcess::PredictVariance(double t) const {
  Eigen::VectorXd c(times_.size());
  for (Eigen::Index i = 0; i < times_.size(); ++i) c[i] = SquaredExponential(t, times_[i], hyperparameters_);
  cholesky_.triangularView<Eigen::Lower>().solveInPlace(c);
  return std::max(0.0, hyperparameters_.signal_variance - c.squaredNorm());
}

GaussianProcessHyperparameters FitGaussianProcessHyperparameters(
    const Eigen::Ref<const Eigen::VectorXd>& times, const Eigen::Ref<const Eigen::MatrixXd>& outputs,
    const GaussianProcessFitOptions& options) {
  CheckData(times, outputs);
  if (times.size() < 3) {
    ThrowInvalidInput("FitGaussianProcessHyperparameters", "times",
                      std::to_string(times.size()) + " samples; need at least 3 for 3 hyperparameters");
  }
  const Eigen::VectorXd t = times;
  const Eigen::MatrixXd q = outputs;
  // Search over log(sigma_n), log(l), log(sigma_q): positive by construction, scale-free steps.
  auto objective = [&](const std::vector<double>& z) {
    GaussianProcessHyperparameters h{std::exp(z[0]), std::exp(z[1]), std::exp(z[2])};
    try {
      return -GaussianProcess(t, q, h).LogMarginalLikelihood();
    } catch (const std::invalid_argument&) {
      return std::numeric_limits<double>::max();  // an infeasible corner: steer away
    }
  };
  using Objective = decltype(objective);
  nlopt::opt optimiser(nlopt::LN_BOBYQA, 3);
  const double variance = std::max(1e-12, (q.rowwise() - q.colwise().mean()).squaredNorm() /
                                              static_cast<double>(q.size()));
  optimiser.set_lower_bounds({std::log(1e-6 * variance), std::log(options.min_length_scale),
                              std::log(options.min_noise_variance)});
  optimiser.set_upper_bounds({std::log(1e6 * variance), std::log(options.max_length_scale),
                              std::log(10.0 * variance)});
  optimiser.set_min_objective(
      [](unsigned, const double* z, double*, void* data) {
        return (*static_cast<Objective*>(data))(std::vector<double>(z, z + 3));
      },
      &objective);
  optimiser.set_xtol_rel(1e-6);
  optimiser.set_maxeval(options.max_evaluations);
  auto clamp = [](double value, double low, double high) { return std::min(std::max(value, low), high); };
  std::vector<double> z = {
      std::log(clamp(options.initial.signal_variance, 1e-6 * variance, 1e6 * variance)),
      std::log(clamp(options.initial.length_scale, options.min_length_scale, options.max_length_scale)),
      std::log(clamp(options.initial.noise_variance, options.min_noise_variance, 10.0 * variance))};
  double best = 0.0;
  try {
    optimiser.optimize(z, best);
  } catch (const nlopt::roundoff_limited&) {
    // the best point so far is in z
  } catch (const std::exception& error) {
    ThrowInvalidInput("FitGaussianProcessHyperparameters", "marginal likelihood",
                      std::string("NLopt failed: ") + error.what());
  }
  return {std::exp(z[0]), std::exp(z[1]), std::exp(z[2])};
}

}  // namespace handsim::learning
