#include "learning/teaching_stiffness.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "learning/validation.h"

namespace handsim::learning {

namespace {

void Check(const PerturbationStiffnessMap& map) {
  constexpr const char* kLearner = "PerturbationStiffnessMap (paper 004 eq 8)";
  RequireInRange(map.k_min, 0.0, map.k_max, kLearner, "k_min (must not exceed k_max)", "N/m");
  RequireInRange(map.k_max, 0.0, std::numeric_limits<double>::max(), kLearner, "k_max", "N/m");
  RequireInRange(map.lambda_low, 0.0, std::numeric_limits<double>::max(), kLearner, "lambda_low",
                 "u^2");
  if (!(map.lambda_high > map.lambda_low)) {
    ThrowInvalidInput(kLearner, "lambda_high", "must exceed lambda_low");
  }
}

void Check(const PressureStiffnessMap& map) {
  constexpr const char* kLearner = "PressureStiffnessMap (paper 004 eq 12)";
  RequireInRange(map.k_min, 0.0, map.k_default, kLearner, "k_min (must not exceed k_default)", "N/m");
  RequireInRange(map.k_default, map.k_min, map.k_max, kLearner, "k_default (within [k_min, k_max])",
                 "N/m");
  if (!(map.psi_high > map.psi_low) || !(map.psi_low >= 0.0)) {
    ThrowInvalidInput(kLearner, "psi_low, psi_high", "need 0 <= psi_low < psi_high");
  }
  if (!(map.lambda_high > map.lambda_low) || !(map.lambda_low >= 0.0)) {
    ThrowInvalidInput(kLearner, "lambda_low, lambda_high", "need 0 <= lambda_low < lambda_high");
  }
}

Eigen::MatrixXd RequireCovariance(const Eigen::Ref<const Eigen::MatrixXd>& covariance,
                                  const char* learner) {
  if (covariance.rows() != covariance.cols() || covariance.rows() < 1) {
    ThrowInvalidInput(learner, "covariance", "must be square");
  }
  RequireFinite(covariance, learner, "covariance");
  return 0.5 * (covariance + covariance.transpose());
}

}  // namespace

double PerturbationStiffness(double sigma, const PerturbationStiffnessMap& map) {
  Check(map);
  // paper 004, eq 8 as corrected in the errata (bars restored).
  if (sigma <= map.lambda_low) return map.k_max;
  if (sigma >= map.lambda_high) return map.k_min;
  return map.k_max - (map.k_max - map.k_min) / (map.lambda_high - map.lambda_low) * (sigma - map.lambda_low);
}

Eigen::VectorXd JointStiffnessFromCovariance(const Eigen::Ref<const Eigen::MatrixXd>& covariance,
                                             const PerturbationStiffnessMap& map) {
  const Eigen::MatrixXd sigma = RequireCovariance(covariance, "JointStiffnessFromCovariance");
  Eigen::VectorXd k(sigma.rows());
  for (Eigen::Index i = 0; i < sigma.rows(); ++i) k[i] = PerturbationStiffness(sigma(i, i), map);
  return k;
}

Eigen::MatrixXd CartesianStiffnessFromCovariance(const Eigen::Ref<const Eigen::MatrixXd>& covariance,
                                                 const PerturbationStiffnessMap& map) {
  const Eigen::MatrixXd sigma = RequireCovariance(covariance, "CartesianStiffnessFromCovariance");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(sigma);  // eq 9
  Eigen::VectorXd gamma(sigma.rows());
  for (Eigen::Index i = 0; i < sigma.rows(); ++i) {
    gamma[i] = PerturbationStiffness(eigen.eigenvalues()[i], map);
  }
  return eigen.eigenvectors() * gamma.asDiagonal() * eigen.eigenvectors().transpose();  // eq 10
}

double GraspPressure(const Eigen::Ref<const Eigen::VectorXd>& agonist,
                     const Eigen::Ref<const Eigen::VectorXd>& antagonist, double epsilon) {
  constexpr const char* kLearner = "GraspPressure (paper 004 eq 11)";
  if (agonist.size() < 1 || antagonist.size() < 1) {
    ThrowInvalidInput(kLearner, "pressures", "need at least one agonist and one antagonist taxel");
  }
  RequireFinite(agonist, kLearner, "agonist pressures");
  RequireFinite(antagonist, kLearner, "antagonist pressures");
  RequireInRange(epsilon, 0.0, std::numeric_limits<double>::max(), kLearner, "epsilon", "p");
  const double a = agonist.maxCoeff();
  const double b = antagonist.maxCoeff();
  const double h = std::abs(a - b) < epsilon ? 1.0 : 0.0;  // eq 11b: only a two-sided grasp counts
  return h * 0.5 * (a + b);                                // eq 11a
}

double PressureAndPerturbationStiffness(double psi, double lambda, const PressureStiffnessMap& map) {
  Check(map);
  // paper 004, eq 12, then clipped to [k_min, k_max] (errata).
  const double k = map.k_default +
                   (map.k_max - map.k_default) / (map.psi_high - map.psi_low) * std::max(psi - map.psi_low, 0.0) -
                   (map.k_default - map.k_min) / (map.lambda_high - map.lambda_low) *
                       std::max(lambda - map.lambda_low, 0.0);
  return std::clamp(k, map.k_min, map.k_max);
}

Eigen::MatrixXd CartesianStiffnessFromPressure(const Eigen::Ref<const Eigen::MatrixXd>& covariance,
                                               double psi, const PressureStiffnessMap& map) {
  const Eigen::MatrixXd sigma = RequireCovariance(covariance, "CartesianStiffnessFromPressure");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(sigma);
  Eigen::VectorXd gamma(sigma.rows());
  for (Eigen::Index i = 0; i < sigma.rows(); ++i) {
    gamma[i] = PressureAndPerturbationStiffness(psi, eigen.eigenvalues()[i], map);
  }
  return eigen.eigenvectors() * gamma.asDiagonal() * eigen.eigenvectors().transpose();  // eq 10
}

WindowedCovariance::WindowedCovariance(int dimension, int window_samples)
    : dimension_(dimension), window_(window_samples) {
  if (dimension < 1) ThrowInvalidInput("WindowedCovariance", "dimension", "must be >= 1");
  if (window_samples < 2) {
    ThrowInvalidInput("WindowedCovariance", "window_samples",
                      std::to_string(window_samples) + "; a covariance needs a window of >= 2 samples");
  }
  samples_ = Eigen::MatrixXd::Zero(dimension, window_samples);
}

void WindowedCovariance::Push(const Eigen::Ref<const Eigen::VectorXd>& xi) {
  if (xi.size() != dimension_) {
    ThrowInvalidInput("WindowedCovariance", "sample", "needs " + std::to_string(dimension_) + " elements");
  }
  samples_.col(next_) = xi;
  next_ = (next_ + 1) % window_;
  ++count_;
  if (count_ > 2 * window_) count_ = window_ + (count_ % window_);  // no overflow on long runs
}

Eigen::VectorXd WindowedCovariance::Mean() const {
  const int m = size();
  if (m == 0) return Eigen::VectorXd::Zero(dimension_);
  return samples_.leftCols(full() ? window_ : m).rowwise().mean();  // eq 7b
}

Eigen::MatrixXd WindowedCovariance::Covariance() const {
  const int m = size();
  if (m < 2) return Eigen::MatrixXd::Zero(dimension_, dimension_);
  // Before the window is full the samples are columns 0 .. m-1; after, all columns.
  Eigen::MatrixXd covariance(dimension_, dimension_);
  SampleCovariance(samples_.leftCols(m), covariance);
  return covariance;
}

void SampleCovariance(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                      Eigen::Ref<Eigen::MatrixXd> covariance) {
  const Eigen::Index n = samples.rows();
  const Eigen::Index m = samples.cols();
  if (covariance.rows() != n || covariance.cols() != n) {
    ThrowInvalidInput("SampleCovariance", "covariance", "must be " + std::to_string(n) + " x " +
                                                            std::to_string(n));
  }
  if (m < 2) {
    covariance.setZero();
    return;
  }
  for (Eigen::Index a = 0; a < n; ++a) {
    const double mean_a = samples.row(a).mean();  // eq 7b
    for (Eigen::Index b = 0; b <= a; ++b) {
      const double mean_b = samples.row(b).mean();
      // eq 7a, 1/M: a lazy expression, so nothing is allocated.
      covariance(a, b) = covariance(b, a) =
          ((samples.row(a).array() - mean_a) * (samples.row(b).array() - mean_b)).sum() /
          static_cast<double>(m);
    }
  }
}

}  // namespace handsim::learning
