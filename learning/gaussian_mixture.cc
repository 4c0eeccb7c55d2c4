#include "learning/gaussian_mixture.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "learning/kmeans_init.h"
#include "learning/validation.h"

namespace handsim::learning {

namespace {

constexpr const char* kModel = "GaussianMixture";
constexpr const char* kFit = "FitGaussianMixture";
using StackVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, GaussianMixture::kMaxDimension, 1>;

// Lower Cholesky factor of `covariance`, or a clear error if it is not (numerically) positive
// definite. A pivot below 1e-13 of the largest counts as singular: its inverse would amplify
// rounding by more than 1e6 in the Mahalanobis distance.
Eigen::MatrixXd CholeskyOrThrow(const Eigen::MatrixXd& covariance, std::string_view learner,
                                const std::string& data, std::string_view fix) {
  Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  const bool failed = llt.info() != Eigen::Success;
  Eigen::MatrixXd lower = llt.matrixL();
  const double largest = failed ? 0.0 : lower.diagonal().cwiseAbs().maxCoeff();
  const double smallest = failed ? 0.0 : lower.diagonal().cwiseAbs().minCoeff();
  if (failed || !(smallest > 1e-13 * largest)) {
    std::ostringstream problem;
    problem << "covariance is singular or not positive definite (Cholesky pivot ratio "
            << (largest > 0 ? smallest / largest : 0.0) << "); " << fix;
    ThrowInvalidInput(learner, data, problem.str());
  }
  return lower;
}

// log(sum_k exp(a_k)) without overflow or underflow.
template <typename Values>
double LogSumExp(const Values& a) {
  const double largest = a.maxCoeff();
  if (!std::isfinite(largest)) return largest;
  return largest + std::log((a.array() - largest).exp().sum());
}

}  // namespace

GaussianMixture::GaussianMixture(std::vector<double> weights, std::vector<Eigen::VectorXd> means,
                                 std::vector<Eigen::MatrixXd> covariances)
    : dimension_(0),
      weights_(std::move(weights)),
      means_(std::move(means)),
      covariances_(std::move(covariances)) {
  const std::size_t k = weights_.size();
  if (k == 0 || means_.size() != k || covariances_.size() != k) {
    ThrowInvalidInput(kModel, "components",
                      "need one weight, mean and covariance per component (got " +
                          std::to_string(weights_.size()) + ", " + std::to_string(means_.size()) +
                          ", " + std::to_string(covariances_.size()) + ")");
  }
  dimension_ = static_cast<int>(means_[0].size());
  if (dimension_ < 1 || dimension_ > kMaxDimension) {
    ThrowInvalidInput(kModel, "means",
                      "dimension " + std::to_string(dimension_) + " is outside [1, " +
                          std::to_string(kMaxDimension) + "]");
  }
  double total = 0.0;
  for (std::size_t c = 0; c < k; ++c) {
    const std::string which = "component " + std::to_string(c);
    if (!(weights_[c] > 0.0) || !std::isfinite(weights_[c])) {
      ThrowInvalidInput(kModel, which + " weight", "must be finite and > 0");
    }
    total += weights_[c];
    if (means_[c].size() != dimension_ || covariances_[c].rows() != dimension_ ||
        covariances_[c].cols() != dimension_) {
      ThrowInvalidInput(kModel, which, "mean and covariance must have dimension " +
                                           std::to_string(dimension_));
    }
    RequireFinite(means_[c], kModel, which + " mean");
    RequireFinite(covariances_[c], kModel, which + " covariance");
    if (!covariances_[c].isApprox(covariances_[c].transpose(), 1e-10)) {
      ThrowInvalidInput(kModel, which + " covariance", "is not symmetric");
    }
  }
  if (std::abs(total - 1.0) > 1e-9) {
    ThrowInvalidInput(kModel, "weights", "sum to " + std::to_string(total) + ", not 1");
  }
  for (std::size_t c = 0; c < k; ++c) {
    weights_[c] /= total;
    const Eigen::MatrixXd lower =
        CholeskyOrThrow(covariances_[c], kModel, "component " + std::to_string(c) + " covariance",
                        "give a positive definite covariance");
    Eigen::MatrixXd inverse = Eigen::MatrixXd::Identity(dimension_, dimension_);
    lower.triangularView<Eigen::Lower>().solveInPlace(inverse);
    inverse_cholesky_.push_back(inverse.triangularView<Eigen::Lower>());
    // log N normaliser: -d/2 log(2 pi) - 1/2 log det C, log det C = 2 sum log L_ii.
    log_normalisers_.push_back(std::log(weights_[c]) -
                               0.5 * dimension_ * std::log(2.0 * std::numbers::pi) -
                               lower.diagonal().array().log().sum());
  }
}

double GaussianMixture::ComponentLogDensity(int k, const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const auto c = static_cast<std::size_t>(k);
  const Eigen::MatrixXd& w = inverse_cholesky_[c];
  const Eigen::VectorXd& m = means_[c];
  // Mahalanobis distance |W (x - m)|^2, W lower triangular, written out: no temporaries.
  double squared = 0.0;
  for (int i = 0; i < dimension_; ++i) {
    double z = 0.0;
    for (int j = 0; j <= i; ++j) z += w(i, j) * (x[j] - m[j]);
    squared += z * z;
  }
  return log_normalisers_[c] - std::log(weights_[c]) - 0.5 * squared;
}

double GaussianMixture::LogDensity(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (num_components() > 256) {  // beyond the stack buffer: still correct, just allocates
    Eigen::VectorXd heap_terms(num_components());
    for (int k = 0; k < num_components(); ++k) {
      heap_terms[k] = std::log(weight(k)) + ComponentLogDensity(k, x);
    }
    return LogSumExp(heap_terms);
  }
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 256, 1> terms(num_components());
  for (int k = 0; k < num_components(); ++k) {
    terms[k] = std::log(weight(k)) + ComponentLogDensity(k, x);  // paper 002 eq 10, in logs
  }
  return LogSumExp(terms);
}

double GaussianMixture::Density(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return std::exp(LogDensity(x));
}

Eigen::VectorXd GaussianMixture::LogDensities(const Eigen::Ref<const Eigen::MatrixXd>& samples) const {
  if (samples.cols() != dimension_) {
    ThrowInvalidInput(kModel, "samples",
                      std::to_string(samples.cols()) + " columns; the mixture has dimension " +
                          std::to_string(dimension_));
  }
  Eigen::VectorXd result(samples.rows());
  Eigen::VectorXd row(dimension_);
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    row = samples.row(i).transpose();
    result[i] = LogDensity(row);
  }
  return result;
}

double GaussianMixture::LogLikelihood(const Eigen::Ref<const Eigen::MatrixXd>& samples) const {
  return LogDensities(samples).sum();
}

int GaussianMixture::NumFreeParameters() const {
  const int k = num_components();
  const int d = dimension_;
  return (k - 1) + k * d + k * d * (d + 1) / 2;
}

double GaussianMixture::Bic(const Eigen::Ref<const Eigen::MatrixXd>& samples) const {
  return -2.0 * LogLikelihood(samples) +
         NumFreeParameters() * std::log(static_cast<double>(samples.rows()));
}

namespace {

// One E-step: log(pi_k N(x_i; m_k, C_k)) for every component k (row) and sample i (column),
// from the current parameters; returns the total log-likelihood and fills the responsibilities.
double ExpectationStep(const Eigen::MatrixXd& points, const std::vector<double>& weights,
                       const std::vector<Eigen::VectorXd>& means,
                       const std::vector<Eigen::MatrixXd>& lowers, Eigen::MatrixXd& log_terms,
                       Eigen::MatrixXd& responsibilities, Eigen::MatrixXd& scratch) {
  const int k_count = static_cast<int>(weights.size());
  const Eigen::Index d = points.rows();
  for (int k = 0; k < k_count; ++k) {
    const auto c = static_cast<std::size_t>(k);
    scratch = points.colwise() - means[c];
    lowers[c].triangularView<Eigen::Lower>().solveInPlace(scratch);  // L^-1 (x - m)
    const double log_normaliser = std::log(weights[c]) - 0.5 * d * std::log(2.0 * std::numbers::pi) -
                                  lowers[c].diagonal().array().log().sum();
    log_terms.row(k) = (log_normaliser - 0.5 * scratch.colwise().squaredNorm().array()).matrix();
  }
  double total = 0.0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const double log_p = LogSumExp(log_terms.col(i));  // log-sum-exp: no underflow far out
    total += log_p;
    responsibilities.col(i) = (log_terms.col(i).array() - log_p).exp().matrix();
  }
  return total;
}

}  // namespace

EmResult FitGaussianMixture(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                            const EmOptions& options) {
  const Eigen::Index n = samples.rows();
  const Eigen::Index d = samples.cols();
  if (d < 1 || d > GaussianMixture::kMaxDimension) {
    ThrowInvalidInput(kFit, "samples",
                      "dimension " + std::to_string(d) + " is outside [1, " +
                          std::to_string(GaussianMixture::kMaxDimension) + "]");
  }
  if (options.components < 1) {
    ThrowInvalidInput(kFit, "options.components",
                      std::to_string(options.components) + "; need at least 1 component");
  }
  RequireSampleCount(samples, d + 1, kFit, "samples",
                     "one more than the dimension, for a nonsingular covariance");
  RequireSampleCount(samples, options.components, kFit, "samples", "one per component");
  RequireFinite(samples, kFit, "samples");
  RequireInRange(options.covariance_floor, 0.0, std::numeric_limits<double>::max(), kFit,
                 "options.covariance_floor", "data units^2");
  RequireInRange(options.relative_tolerance, 0.0, 1.0, kFit, "options.relative_tolerance", "1");
  if (options.max_iterations < 1) {
    ThrowInvalidInput(kFit, "options.max_iterations", "must be >= 1");
  }
  const int k_count = options.components;
  const Eigen::MatrixXd points = samples.transpose();  // d x n, one sample per column

  // Start: k-means++ clusters give the responsibilities (hard) of a first M-step.
  const KMeansResult start = KMeansPlusPlus(samples, k_count, options.seed, options.kmeans_iterations);
  Eigen::MatrixXd responsibilities = Eigen::MatrixXd::Zero(k_count, n);
  for (Eigen::Index i = 0; i < n; ++i) responsibilities(start.labels[static_cast<std::size_t>(i)], i) = 1.0;

  std::vector<double> weights(static_cast<std::size_t>(k_count));
  std::vector<Eigen::VectorXd> means(static_cast<std::size_t>(k_count));
  std::vector<Eigen::MatrixXd> covariances(static_cast<std::size_t>(k_count));
  std::vector<Eigen::MatrixXd> lowers(static_cast<std::size_t>(k_count));
  Eigen::MatrixXd scratch(d, n);
  Eigen::MatrixXd log_terms(k_count, n);
  Eigen::MatrixXd global_covariance;

  auto maximisation_step = [&](bool first) {
    for (int k = 0; k < k_count; ++k) {
      const auto c = static_cast<std::size_t>(k);
      const double mass = responsibilities.row(k).sum();
      if (first && mass < static_cast<double>(d + 1)) {
        // A k-means cluster too small for a covariance: start it at its center with the data's
        // overall covariance.
        if (global_covariance.size() == 0) {
          const Eigen::VectorXd overall_mean = points.rowwise().mean();
          scratch = points.colwise() - overall_mean;
          global_covariance = scratch * scratch.transpose() / static_cast<double>(n);
        }
        weights[c] = std::max(mass, 1.0) / static_cast<double>(n);
        means[c] = start.centers.col(k);
        covariances[c] = global_covariance;
      } else {
        if (!(mass > 0.0)) {
          ThrowInvalidInput(kFit, "component " + std::to_string(k),
                            "has no samples left (a component collapsed); use fewer components "
                            "or another seed");
        }
        weights[c] = mass / static_cast<double>(n);
        means[c] = points * responsibilities.row(k).transpose() / mass;
        scratch = (points.colwise() - means[c]).array().rowwise() *
                  responsibilities.row(k).array().sqrt();
        covariances[c] = Eigen::MatrixXd::Zero(d, d);
        covariances[c].selfadjointView<Eigen::Lower>().rankUpdate(scratch, 1.0 / mass);
        covariances[c] = covariances[c].selfadjointView<Eigen::Lower>();
      }
      covariances[c].diagonal().array() += options.covariance_floor;
      lowers[c] = CholeskyOrThrow(covariances[c], kFit,
                                  "component " + std::to_string(k) + " covariance",
                                  "the samples may lie in a lower-dimensional subspace (a constant "
                                  "or duplicated column): raise options.covariance_floor or "
                                  "remove that dimension");
    }
    double total = 0.0;
    for (double w : weights) total += w;
    for (double& w : weights) w /= total;
  };

  maximisation_step(true);
  EmResult result{GaussianMixture({1.0}, {Eigen::VectorXd::Zero(1)}, {Eigen::MatrixXd::Identity(1, 1)}),
                  {}, 0, false};
  double previous = -std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const double log_likelihood =
        ExpectationStep(points, weights, means, lowers, log_terms, responsibilities, scratch);
    result.log_likelihood_history.push_back(log_likelihood);
    result.iterations = iteration + 1;
    if (std::isfinite(previous) &&
        std::abs(log_likelihood - previous) <= options.relative_tolerance * std::abs(previous)) {
      result.converged = true;
      break;
    }
    previous = log_likelihood;
    if (iteration + 1 == options.max_iterations) break;  // keep the parameters just evaluated
    maximisation_step(false);
  }
  result.model = GaussianMixture(weights, means, covariances);
  return result;
}

BicSelection SelectComponentsByBic(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                   int min_components, int max_components, EmOptions options) {
  if (min_components < 1 || max_components < min_components) {
    ThrowInvalidInput("SelectComponentsByBic", "components",
                      "need 1 <= min_components <= max_components");
  }
  BicSelection selection{FitGaussianMixture(samples, [&] {
                           EmOptions first = options;
                           first.components = min_components;
                           return first;
                         }()),
                         {}, {}};
  double best_bic = selection.best.model.Bic(samples);
  selection.components.push_back(min_components);
  selection.bic.push_back(best_bic);
  for (int k = min_components + 1; k <= max_components; ++k) {
    options.components = k;
    EmResult fit = FitGaussianMixture(samples, options);
    const double bic = fit.model.Bic(samples);
    selection.components.push_back(k);
    selection.bic.push_back(bic);
    if (bic < best_bic) {
      best_bic = bic;
      selection.best = std::move(fit);
    }
  }
  return selection;
}

double CoverageLogDensityThreshold(const GaussianMixture& model,
                                   const Eigen::Ref<const Eigen::MatrixXd>& training_samples,
                                   double coverage) {
  constexpr const char* kLearner = "CoverageDensityThreshold";  // both entries share it
  if (!(coverage > 0.0 && coverage <= 1.0)) {
    ThrowInvalidInput(kLearner, "coverage", std::to_string(coverage) + " is outside (0, 1]");
  }
  RequireSampleCount(training_samples, 1, kLearner, "training_samples", "at least one");
  RequireFinite(training_samples, kLearner, "training_samples");
  Eigen::VectorXd log_p = model.LogDensities(training_samples);
  std::vector<double> sorted(log_p.data(), log_p.data() + log_p.size());
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  // The ceil(coverage n)-th largest density: that many samples have p >= it.
  const auto count = static_cast<std::size_t>(
      std::ceil(coverage * static_cast<double>(sorted.size()) - 1e-9));
  return sorted[std::max<std::size_t>(count, 1) - 1];
}

double CoverageDensityThreshold(const GaussianMixture& model,
                                const Eigen::Ref<const Eigen::MatrixXd>& training_samples,
                                double coverage) {
  return std::exp(CoverageLogDensityThreshold(model, training_samples, coverage));
}

}  // namespace handsim::learning
