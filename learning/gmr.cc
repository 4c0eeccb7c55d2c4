#include "learning/gmr.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "learning/validation.h"

namespace handsim::learning {

namespace {

constexpr const char* kLearner = "GaussianMixtureRegression";
using ComponentBuffer =
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, GaussianMixtureRegression::kMaxComponents, 1>;

std::vector<int> Range(int begin, int end) {
  std::vector<int> indices;
  for (int i = begin; i < end; ++i) indices.push_back(i);
  return indices;
}

}  // namespace

GaussianMixtureRegression::GaussianMixtureRegression(const GaussianMixture& model, int input_size)
    : GaussianMixtureRegression(model, Range(0, input_size), Range(input_size, model.dimension())) {
}

GaussianMixtureRegression::GaussianMixtureRegression(const GaussianMixture& model,
                                                     std::vector<int> input_indices,
                                                     std::vector<int> output_indices)
    : input_size_(static_cast<int>(input_indices.size())),
      output_size_(static_cast<int>(output_indices.size())),
      input_indices_(std::move(input_indices)),
      output_indices_(std::move(output_indices)) {
  if (input_size_ < 1 || output_size_ < 1 || input_size_ > kMaxDimension ||
      output_size_ > kMaxDimension) {
    ThrowInvalidInput(kLearner, "input/output indices",
                      "need 1 to " + std::to_string(kMaxDimension) + " inputs and outputs (got " +
                          std::to_string(input_size_) + " and " + std::to_string(output_size_) +
                          ")");
  }
  if (model.num_components() > kMaxComponents) {
    ThrowInvalidInput(kLearner, "model",
                      std::to_string(model.num_components()) + " components; at most " +
                          std::to_string(kMaxComponents));
  }
  std::vector<bool> used(static_cast<std::size_t>(model.dimension()), false);
  for (const std::vector<int>* indices : {&input_indices_, &output_indices_}) {
    for (int index : *indices) {
      if (index < 0 || index >= model.dimension() || used[static_cast<std::size_t>(index)]) {
        ThrowInvalidInput(kLearner, "input/output indices",
                          "index " + std::to_string(index) + " is out of [0, " +
                              std::to_string(model.dimension()) + ") or used twice");
      }
      used[static_cast<std::size_t>(index)] = true;
    }
  }
  for (int k = 0; k < model.num_components(); ++k) {
    const Eigen::VectorXd& m = model.mean(k);
    const Eigen::MatrixXd& c = model.covariance(k);
    Eigen::VectorXd m_in(input_size_), m_out(output_size_);
    Eigen::MatrixXd c_in(input_size_, input_size_), c_out(output_size_, output_size_),
        c_out_in(output_size_, input_size_);
    for (int i = 0; i < input_size_; ++i) {
      m_in[i] = m[input_indices_[static_cast<std::size_t>(i)]];
      for (int j = 0; j < input_size_; ++j) {
        c_in(i, j) = c(input_indices_[static_cast<std::size_t>(i)],
                       input_indices_[static_cast<std::size_t>(j)]);
      }
    }
    for (int i = 0; i < output_size_; ++i) {
      m_out[i] = m[output_indices_[static_cast<std::size_t>(i)]];
      for (int j = 0; j < output_size_; ++j) {
        c_out(i, j) = c(output_indices_[static_cast<std::size_t>(i)],
                        output_indices_[static_cast<std::size_t>(j)]);
      }
      for (int j = 0; j < input_size_; ++j) {
        c_out_in(i, j) = c(output_indices_[static_cast<std::size_t>(i)],
                           input_indices_[static_cast<std::size_t>(j)]);
      }
    }
    // C_I^k = L L^T (positive definite as a principal block of C^k).
    Eigen::LLT<Eigen::MatrixXd> llt(c_in);
    if (llt.info() != Eigen::Success) {
      ThrowInvalidInput(kLearner, "component " + std::to_string(k) + " input covariance",
                        "is not positive definite");
    }
    Eigen::MatrixXd inverse_lower = Eigen::MatrixXd::Identity(input_size_, input_size_);
    llt.matrixL().solveInPlace(inverse_lower);
    // paper 004, eq 20a: A_k = C_OI (C_I)^-1, solved rather than inverted.
    const Eigen::MatrixXd regression = llt.solve(c_out_in.transpose()).transpose();
    priors_.push_back(model.weight(k));
    input_means_.push_back(m_in);
    input_inverse_cholesky_.push_back(inverse_lower.triangularView<Eigen::Lower>());
    Eigen::MatrixXd lower = llt.matrixL();
    input_log_normalisers_.push_back(std::log(model.weight(k)) -
                                     0.5 * input_size_ * std::log(2.0 * std::numbers::pi) -
                                     lower.diagonal().array().log().sum());
    regression_matrices_.push_back(regression);
    regression_offsets_.push_back(m_out - regression * m_in);
    // paper 004, eq 20b: C_O|I = C_O - C_OI (C_I)^-1 C_IO.
    conditional_covariances_.push_back(c_out - regression * c_out_in.transpose());
  }
}

template <typename Buffer>
double GaussianMixtureRegression::InputLogTerms(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                Buffer& log_terms) const {
  double smallest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < num_components(); ++k) {
    const auto c = static_cast<std::size_t>(k);
    const Eigen::MatrixXd& w = input_inverse_cholesky_[c];
    const Eigen::VectorXd& m = input_means_[c];
    double squared = 0.0;
    for (int i = 0; i < input_size_; ++i) {
      double z = 0.0;
      for (int j = 0; j <= i; ++j) z += w(i, j) * (x[j] - m[j]);
      squared += z * z;
    }
    log_terms[k] = input_log_normalisers_[c] - 0.5 * squared;  // log pi_k N(x; m_I^k, C_I^k)
    smallest = std::min(smallest, squared);
  }
  return smallest;
}

void GaussianMixtureRegression::CheckQuery(const Eigen::Ref<const Eigen::VectorXd>& x,
                                           Eigen::Index y_size) const {
  if (x.size() != input_size_ || y_size != output_size_) {
    ThrowInvalidInput(kLearner, "query",
                      "input has " + std::to_string(x.size()) + " elements (need " +
                          std::to_string(input_size_) + "), output " + std::to_string(y_size) +
                          " (need " + std::to_string(output_size_) + ")");
  }
}

void GaussianMixtureRegression::ComponentWeights(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                 Eigen::Ref<Eigen::VectorXd> weights) const {
  CheckQuery(x, output_size_);
  ComponentBuffer log_terms(num_components());
  InputLogTerms(x, log_terms);
  // paper 004, eq 21, normalised after subtracting the largest term (no underflow far away).
  const double largest = log_terms.maxCoeff();
  double total = 0.0;
  for (int k = 0; k < num_components(); ++k) {
    weights[k] = std::exp(log_terms[k] - largest);
    total += weights[k];
  }
  weights /= total;
}

void GaussianMixtureRegression::ConditionalMean(int k, const Eigen::Ref<const Eigen::VectorXd>& x,
                                                Eigen::Ref<Eigen::VectorXd> y) const {
  const auto c = static_cast<std::size_t>(k);
  const Eigen::MatrixXd& a = regression_matrices_[c];
  const Eigen::VectorXd& b = regression_offsets_[c];
  for (int i = 0; i < output_size_; ++i) {  // paper 004, eq 20a: b_k + A_k x
    double value = b[i];
    for (int j = 0; j < input_size_; ++j) value += a(i, j) * x[j];
    y[i] = value;
  }
}

void GaussianMixtureRegression::AddWeightedConditionalMeans(
    const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& weights,
    Eigen::Ref<Eigen::VectorXd> y) const {
  for (int k = 0; k < num_components(); ++k) {
    const Eigen::MatrixXd& a = regression_matrices_[static_cast<std::size_t>(k)];
    const Eigen::VectorXd& b = regression_offsets_[static_cast<std::size_t>(k)];
    for (int i = 0; i < output_size_; ++i) {
      double value = b[i];
      for (int j = 0; j < input_size_; ++j) value += a(i, j) * x[j];
      y[i] += weights[k] * value;
    }
  }
}

void GaussianMixtureRegression::Predict(const Eigen::Ref<const Eigen::VectorXd>& x,
                                        Eigen::Ref<Eigen::VectorXd> y) const {
  CheckQuery(x, y.size());
  ComponentBuffer weights(num_components());
  ComponentWeights(x, weights);
  y.setZero();
  AddWeightedConditionalMeans(x, weights, y);  // paper 004, eq 22
}

void GaussianMixtureRegression::PredictWithCovariance(
    const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y,
    Eigen::Ref<Eigen::MatrixXd> covariance) const {
  CheckQuery(x, y.size());
  using OutputBuffer = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDimension, 1>;
  ComponentBuffer weights(num_components());
  ComponentWeights(x, weights);
  OutputBuffer component_mean(output_size_);
  y.setZero();
  covariance.setZero();
  for (int k = 0; k < num_components(); ++k) {
    ConditionalMean(k, x, component_mean);
    y += weights[k] * component_mean;
    // Second moment of the mixture of eq 19: C_O|I^k + m m^T, weighted.
    const Eigen::MatrixXd& conditional = conditional_covariances_[static_cast<std::size_t>(k)];
    for (int j = 0; j < output_size_; ++j) {
      for (int i = 0; i < output_size_; ++i) {
        covariance(i, j) +=
            weights[k] * (conditional(i, j) + component_mean[i] * component_mean[j]);
      }
    }
  }
  for (int j = 0; j < output_size_; ++j) {
    for (int i = 0; i < output_size_; ++i) covariance(i, j) -= y[i] * y[j];
  }
}

void GaussianMixtureRegression::LimitedComponentWeights(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                        double c,
                                                        Eigen::Ref<Eigen::VectorXd> weights) const {
  CheckQuery(x, output_size_);
  if (!(c > 0.0)) ThrowInvalidInput(kLearner, "c", "the generalisation parameter must be > 0");
  ComponentBuffer log_terms(num_components());
  const double smallest_squared_distance = InputLogTerms(x, log_terms);
  // paper 004, eq 24b: g = max_k exp(-1/2 d_k^2 / c), d_k^2 with metric (C_I^k)^-1; the covariance
  // scaled by c divides the squared distance by c. 1 - g by expm1: exact near the means.
  const double one_minus_g = -std::expm1(-0.5 * smallest_squared_distance / c);
  // paper 004, eq 24a: p'_k = a_k / (sum_i a_i + (1 - g)), a_k = pi_k N(x; m_I^k, C_I^k), all
  // divided by exp(largest log a_k) so that neither sum under- nor overflows.
  const double largest = log_terms.maxCoeff();
  double total = 0.0;
  for (int k = 0; k < num_components(); ++k) {
    weights[k] = std::exp(log_terms[k] - largest);
    total += weights[k];
  }
  const double basic = one_minus_g > 0.0 ? std::exp(std::log(one_minus_g) - largest) : 0.0;
  weights /= (total + basic);
}

void GaussianMixtureRegression::PredictLimited(
    const Eigen::Ref<const Eigen::VectorXd>& x, double c,
    const Eigen::Ref<const Eigen::VectorXd>& default_output, Eigen::Ref<Eigen::VectorXd> y) const {
  CheckQuery(x, y.size());
  if (default_output.size() != output_size_) {
    ThrowInvalidInput(
        kLearner, "default_output (m_b)",
        std::to_string(default_output.size()) + " elements; need " + std::to_string(output_size_));
  }
  ComponentBuffer weights(num_components());
  LimitedComponentWeights(x, c, weights);
  // paper 004, eq 26
  const double basic_weight = std::max(0.0, 1.0 - weights.sum());
  y = basic_weight * default_output;
  AddWeightedConditionalMeans(x, weights, y);
}

double GaussianMixtureRegression::GeneralisationFromZ(double z) {
  if (!(z >= 0.0 && z < 1.0)) ThrowInvalidInput(kLearner, "z", "must be in [0, 1)");
  return std::expm1(z / (1.0 - z));  // paper 004, eq 25
}

}  // namespace handsim::learning
