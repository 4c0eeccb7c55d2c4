// Gaussian mixture regression (paper 004 appendix, eq 18-22): the conditional mean E{y | x} and
// covariance of the outputs y given the inputs x under a fitted joint mixture p(x, y); and the
// paper's regression with parametrised generalisation (eq 23-26), which returns to a default
// output m_b far from every component instead of extrapolating a component's local linear trend.
//
// Units. Plain GMR is invariant to the units of x and y. The limited-generalisation weights of
// eq 24a are NOT: they add the density sum_i pi_i N(x; m_I^i, C_I^i) [1 / (product of the input
// units)] to the dimensionless 1 - g(x), so changing the input unit (m to mm) changes the result.
// handsim fixes the inputs to SI units (positions in m, angles in rad, times in s): a model and
// its queries must both use them, and c was chosen in them. The outputs may be in any unit.
//
// The queries allocate nothing (stack buffers up to kMaxDimension inputs / outputs and
// kMaxComponents components) and are const, so one regression can serve many threads.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "learning/gaussian_mixture.h"

namespace handsim::learning {

class GaussianMixtureRegression {
 public:
  static constexpr int kMaxDimension = 16;
  static constexpr int kMaxComponents = 64;

  /// `input_indices` and `output_indices` pick x and y out of the mixture's variable (disjoint,
  /// each in [0, model.dimension())). Precomputes, per component k, the inverse Cholesky factor of
  /// C_I^k, the regression matrix C_OI^k (C_I^k)^-1 and offset, and the conditional covariance.
  GaussianMixtureRegression(const GaussianMixture& model, std::vector<int> input_indices,
                            std::vector<int> output_indices);
  /// The common case: x is the first `input_size` variables, y the rest.
  GaussianMixtureRegression(const GaussianMixture& model, int input_size);

  int input_size() const { return input_size_; }
  int output_size() const { return output_size_; }
  int num_components() const { return static_cast<int>(priors_.size()); }
  const std::vector<int>& input_indices() const { return input_indices_; }
  const std::vector<int>& output_indices() const { return output_indices_; }

  /// p(k | x) of eq 21 for every component (weights.size() == num_components()).
  void ComponentWeights(const Eigen::Ref<const Eigen::VectorXd>& x,
                        Eigen::Ref<Eigen::VectorXd> weights) const;
  /// E{y | x}, eq 22.
  void Predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const;
  /// E{y | x} and Cov{y | x} of the mixture of eq 19:
  /// sum_k p(k|x) (C_O|I^k + m_O|I^k m_O|I^k^T) - E E^T.
  void PredictWithCovariance(const Eigen::Ref<const Eigen::VectorXd>& x,
                             Eigen::Ref<Eigen::VectorXd> y,
                             Eigen::Ref<Eigen::MatrixXd> covariance) const;

  /// p'(k | x) of eq 24 with generalisation parameter c > 0 [1] (they sum to less than 1).
  void LimitedComponentWeights(const Eigen::Ref<const Eigen::VectorXd>& x, double c,
                               Eigen::Ref<Eigen::VectorXd> weights) const;
  /// Eq 26: sum_k p'(k|x) m_O|I^k + (1 - sum_k p'(k|x)) m_b, `default_output` = m_b.
  void PredictLimited(const Eigen::Ref<const Eigen::VectorXd>& x, double c,
                      const Eigen::Ref<const Eigen::VectorXd>& default_output,
                      Eigen::Ref<Eigen::VectorXd> y) const;

  /// Eq 25: c(z) = exp(z / (1 - z)) - 1, z in [0, 1) from minimal to full generalisation.
  static double GeneralisationFromZ(double z);

  /// The component's conditional mean m_O|I^k(x) of eq 20a.
  void ConditionalMean(int k, const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> y) const;
  /// C_O|I^k of eq 20b.
  const Eigen::MatrixXd& ConditionalCovariance(int k) const {
    return conditional_covariances_[static_cast<std::size_t>(k)];
  }

 private:
  // log(pi_k N(x; m_I^k, C_I^k)) of every component and the smallest Mahalanobis distance
  // squared (x - m_I^k)^T (C_I^k)^-1 (x - m_I^k) over k, into the caller's stack buffer.
  template <typename Buffer>
  double InputLogTerms(const Eigen::Ref<const Eigen::VectorXd>& x, Buffer& log_terms) const;
  void CheckQuery(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index y_size) const;
  // y += sum_k weights_k (b_k + A_k x): the weighted conditional means of eq 22 and eq 26.
  void AddWeightedConditionalMeans(const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& weights,
                                   Eigen::Ref<Eigen::VectorXd> y) const;

  int input_size_;
  int output_size_;
  std::vector<int> input_indices_;
  std::vector<int> output_indices_;
  std::vector<double> priors_;
  std::vector<Eigen::VectorXd> input_means_;             // m_I^k
  std::vector<Eigen::MatrixXd> input_inverse_cholesky_;  // W_k, (C_I^k)^-1 = W_k^T W_k, lower
  std::vector<double> input_log_normalisers_;         // log pi_k - n/2 log 2pi - 1/2 log det C_I^k
  std::vector<Eigen::MatrixXd> regression_matrices_;  // A_k = C_OI^k (C_I^k)^-1
  std::vector<Eigen::VectorXd> regression_offsets_;   // b_k = m_O^k - A_k m_I^k
  std::vector<Eigen::MatrixXd> conditional_covariances_;
};

}  // namespace handsim::learning
