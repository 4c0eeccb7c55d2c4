#include "learning/stable_ds.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <string>
#include <vector>

#include "learning/gradient_testing.h"
#include "learning/validation.h"

namespace handsim::learning {

namespace {

constexpr const char* kLearner = "StableDynamicalSystem";

// Responsibilities h_k(x) of the gating mixture (softmax of the log terms), into `h`.
template <typename Buffer>
void Gate(const GaussianMixture& gating, const Eigen::Ref<const Eigen::VectorXd>& x, Buffer& h) {
  double largest = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < gating.num_components(); ++k) {
    h[k] = std::log(gating.weight(k)) + gating.ComponentLogDensity(k, x);
    largest = std::max(largest, h[k]);
  }
  double total = 0.0;
  for (int k = 0; k < gating.num_components(); ++k) {
    h[k] = std::exp(h[k] - largest);
    total += h[k];
  }
  for (int k = 0; k < gating.num_components(); ++k) h[k] /= total;
}

// Number of parameters per matrix: d (d + 1) / 2 for L, d (d - 1) / 2 for U: d^2.
Eigen::MatrixXd MatrixFromParameters(const double* z, int d, double epsilon) {
  Eigen::MatrixXd lower = Eigen::MatrixXd::Zero(d, d);
  Eigen::MatrixXd upper = Eigen::MatrixXd::Zero(d, d);
  int p = 0;
  for (int j = 0; j < d; ++j)
    for (int i = j; i < d; ++i) lower(i, j) = z[p++];
  for (int j = 0; j < d; ++j)
    for (int i = 0; i < j; ++i) upper(i, j) = z[p++];
  // A + A^T = -2 (L L^T + epsilon I): negative definite by construction (SEDS constraint).
  return -(lower * lower.transpose()) - epsilon * Eigen::MatrixXd::Identity(d, d) +
         (upper - upper.transpose());
}

// Parameters of the constrained matrix nearest to A: symmetric part's eigenvalues clipped to
// <= -epsilon - tiny, then L from its Cholesky factor; U from the skew part.
void ParametersFromMatrix(const Eigen::MatrixXd& a, double epsilon, double* z) {
  const int d = static_cast<int>(a.rows());
  const Eigen::MatrixXd symmetric = 0.5 * (a + a.transpose());
  const Eigen::MatrixXd skew = 0.5 * (a - a.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(symmetric);
  const Eigen::VectorXd clipped = eigen.eigenvalues().cwiseMin(-2.0 * epsilon);
  // -(L L^T + epsilon I) = V diag(clipped) V^T  =>  L L^T = V diag(-clipped - epsilon) V^T.
  const Eigen::MatrixXd gram = eigen.eigenvectors() * (-clipped.array() - epsilon).matrix().asDiagonal() *
                               eigen.eigenvectors().transpose();
  const Eigen::MatrixXd lower = gram.llt().matrixL();
  int p = 0;
  for (int j = 0; j < d; ++j)
    for (int i = j; i < d; ++i) z[p++] = lower(i, j);
  for (int j = 0; j < d; ++j)
    for (int i = 0; i < j; ++i) z[p++] = skew(i, j);  // U - U^T = skew with U = upper part of skew
}

struct Problem {
  Eigen::MatrixXd positions;   // x_i, d x N
  Eigen::MatrixXd offsets;     // x_i - x*, d x N
  Eigen::MatrixXd velocities;  // d x N
  std::vector<Eigen::MatrixXd> inverse_covariances;  // S_k^-1 of the gating (kept fixed)
  std::vector<double> log_determinants;              // log det S_k
  int d;
  int components;
  double epsilon;
  double scale;  // 1 / sum |x'_i|^2
};

// Layout of the parameter vector: K blocks of d^2 matrix parameters, then K means (d each), then
// K log-priors.
int MeanOffset(const Problem& p) { return p.components * p.d * p.d; }
int PriorOffset(const Problem& p) { return MeanOffset(p) + p.components * p.d; }

// h_k(x_i) for the gating means and log-priors in z (K x N), softmax over k.
Eigen::MatrixXd Gates(const Problem& p, const double* z) {
  Eigen::MatrixXd log_terms(p.components, p.positions.cols());
  for (int k = 0; k < p.components; ++k) {
    const Eigen::Map<const Eigen::VectorXd> mean(z + MeanOffset(p) + k * p.d, p.d);
    const Eigen::MatrixXd difference = p.positions.colwise() - mean;
    log_terms.row(k) = (z[PriorOffset(p) + k] - 0.5 * p.log_determinants[static_cast<std::size_t>(k)] -
                        0.5 * (difference.array() * (p.inverse_covariances[static_cast<std::size_t>(k)] * difference).array())
                                  .colwise().sum())
                           .matrix();
  }
  const Eigen::RowVectorXd largest = log_terms.colwise().maxCoeff();
  Eigen::MatrixXd h = (log_terms.rowwise() - largest).array().exp().matrix();
  const Eigen::RowVectorXd total = h.colwise().sum();
  return h.array().rowwise() / total.array();
}

// Mean squared velocity error and its gradient in the parameters (chain rule through the
// parametrisation): dJ/dA_k = 2 scale sum_i h_ik r_i (x_i - x*)^T, r_i = f(x_i) - x'_i.
double Objective(unsigned, const double* z, double* gradient, void* data) {
  const auto& p = *static_cast<const Problem*>(data);
  const int k_count = p.components;
  const Eigen::MatrixXd gates = Gates(p, z);
  const int per = p.d * p.d;
  std::vector<Eigen::MatrixXd> a;
  for (int k = 0; k < k_count; ++k) a.push_back(MatrixFromParameters(z + k * per, p.d, p.epsilon));
  Eigen::MatrixXd predicted = Eigen::MatrixXd::Zero(p.d, p.offsets.cols());
  for (int k = 0; k < k_count; ++k) {
    predicted += ((a[static_cast<std::size_t>(k)] * p.offsets).array().rowwise() * gates.row(k).array()).matrix();
  }
  const Eigen::MatrixXd residual = predicted - p.velocities;
  if (gradient) {
    for (int k = 0; k < k_count; ++k) {
      const Eigen::MatrixXd g = 2.0 * p.scale *
                                (residual.array().rowwise() * gates.row(k).array()).matrix() *
                                p.offsets.transpose();
      // A = -(L L^T) - eps I + (U - U^T): dJ/dL = -(G + G^T) L (lower part), dJ/dU_ij = G_ij - G_ji.
      Eigen::MatrixXd lower = Eigen::MatrixXd::Zero(p.d, p.d);
      int q = 0;
      for (int j = 0; j < p.d; ++j)
        for (int i = j; i < p.d; ++i) lower(i, j) = z[k * per + q++];
      const Eigen::MatrixXd d_lower = -(g + g.transpose()) * lower;
      double* out = gradient + k * per;
      q = 0;
      for (int j = 0; j < p.d; ++j)
        for (int i = j; i < p.d; ++i) out[q++] = d_lower(i, j);
      for (int j = 0; j < p.d; ++j)
        for (int i = 0; i < j; ++i) out[q++] = g(i, j) - g(j, i);
      // Gating: d f_i / d mu_k = h_ik (A_k x~_i - f_i) (S_k^-1 (x_i - mu_k))^T and
      // d f_i / d log pi_k = h_ik (A_k x~_i - f_i), so with e_ik = 2 scale h_ik r_i^T (A_k x~_i - f_i):
      // dJ/dmu_k = sum_i e_ik S_k^-1 (x_i - mu_k), dJ/dlog pi_k = sum_i e_ik.
      const Eigen::Map<const Eigen::VectorXd> mean(z + MeanOffset(p) + k * p.d, p.d);
      const Eigen::MatrixXd local = a[static_cast<std::size_t>(k)] * p.offsets - predicted;
      const Eigen::RowVectorXd e =
          2.0 * p.scale * gates.row(k).array() * (residual.array() * local.array()).colwise().sum();
      const Eigen::VectorXd d_mean = p.inverse_covariances[static_cast<std::size_t>(k)] *
                                     ((p.positions.colwise() - mean).array().rowwise() * e.array()).matrix().rowwise().sum();
      for (int i = 0; i < p.d; ++i) gradient[MeanOffset(p) + k * p.d + i] = d_mean[i];
      gradient[PriorOffset(p) + k] = e.sum();
    }
  }
  return residual.squaredNorm() * p.scale;
}

// The training problem for fixed gating covariances S_k (their inverses and log-determinants).
Problem MakeProblem(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                    const Eigen::Ref<const Eigen::MatrixXd>& velocities,
                    const Eigen::Ref<const Eigen::VectorXd>& target,
                    const std::vector<Eigen::MatrixXd>& covariances, double epsilon) {
  const auto d = static_cast<int>(positions.cols());
  Problem problem;
  problem.d = d;
  problem.components = static_cast<int>(covariances.size());
  problem.epsilon = epsilon;
  problem.positions = positions.transpose();
  problem.offsets = (positions.rowwise() - target.transpose()).transpose();
  problem.velocities = velocities.transpose();
  for (const Eigen::MatrixXd& covariance : covariances) {
    const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
    problem.inverse_covariances.push_back(llt.solve(Eigen::MatrixXd::Identity(d, d)));
    problem.log_determinants.push_back(
        2.0 * Eigen::MatrixXd(llt.matrixL()).diagonal().array().log().sum());
  }
  problem.scale = 1.0 / std::max(1e-300, velocities.squaredNorm());
  return problem;
}

}  // namespace

StableDynamicalSystem::StableDynamicalSystem(GaussianMixture gating,
                                             std::vector<Eigen::MatrixXd> matrices,
                                             Eigen::VectorXd target)
    : gating_(std::move(gating)), matrices_(std::move(matrices)), target_(std::move(target)) {
  const int d = gating_.dimension();
  if (d > kMaxDimension || gating_.num_components() > kMaxComponents) {
    ThrowInvalidInput(kLearner, "gating", "at most " + std::to_string(kMaxDimension) +
                                              " dimensions and " + std::to_string(kMaxComponents) +
                                              " components");
  }
  if (static_cast<int>(matrices_.size()) != gating_.num_components() || target_.size() != d) {
    ThrowInvalidInput(kLearner, "matrices/target", "need one d x d matrix per component and a d-vector target");
  }
  for (std::size_t k = 0; k < matrices_.size(); ++k) {
    if (matrices_[k].rows() != d || matrices_[k].cols() != d) {
      ThrowInvalidInput(kLearner, "A_" + std::to_string(k), "must be d x d");
    }
    const Eigen::MatrixXd symmetric = matrices_[k] + matrices_[k].transpose();
    if (!(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric).eigenvalues().maxCoeff() < 0.0)) {
      ThrowInvalidInput(kLearner, "A_" + std::to_string(k),
                        "A + A^T is not negative definite: the system would not be globally stable");
    }
  }
}

void StableDynamicalSystem::Velocity(const Eigen::Ref<const Eigen::VectorXd>& x,
                                     Eigen::Ref<Eigen::VectorXd> velocity) const {
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxComponents, 1> h(gating_.num_components());
  Gate(gating_, x, h);
  const int d = dimension();
  velocity.setZero();
  for (int k = 0; k < gating_.num_components(); ++k) {
    const Eigen::MatrixXd& a = matrices_[static_cast<std::size_t>(k)];
    for (int i = 0; i < d; ++i) {
      double value = 0.0;
      for (int j = 0; j < d; ++j) value += a(i, j) * (x[j] - target_[j]);  // A_k (x - x*)
      velocity[i] += h[k] * value;
    }
  }
}

StableDynamicalSystem FitStableDynamicalSystem(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                               const Eigen::Ref<const Eigen::MatrixXd>& velocities,
                                               const Eigen::Ref<const Eigen::VectorXd>& target,
                                               const StableDsOptions& options) {
  const auto d = static_cast<int>(positions.cols());
  if (d < 1 || d > StableDynamicalSystem::kMaxDimension || velocities.rows() != positions.rows() ||
      velocities.cols() != d || target.size() != d) {
    ThrowInvalidInput(kLearner, "positions/velocities/target",
                      "need N x d positions and velocities (d <= 8) and a d-vector target");
  }
  RequireFinite(positions, kLearner, "positions");
  RequireFinite(velocities, kLearner, "velocities");
  RequireFinite(target, kLearner, "target");
  RequireInRange(options.min_contraction, 1e-12, 1e12, kLearner, "min_contraction epsilon", "1/s");
  // The joint mixture over (x, x') gives the gating and the starting A_k (GMR's regression).
  Eigen::MatrixXd joint(positions.rows(), 2 * d);
  joint << positions, velocities;
  EmOptions em;
  em.components = options.components;
  em.seed = options.seed;
  const GaussianMixture mixture = FitGaussianMixture(joint, em).model;
  std::vector<double> weights;
  std::vector<Eigen::VectorXd> means;
  std::vector<Eigen::MatrixXd> covariances;
  const int per = d * d;
  std::vector<double> z(static_cast<std::size_t>(per * options.components));
  for (int k = 0; k < options.components; ++k) {
    weights.push_back(mixture.weight(k));
    means.push_back(mixture.mean(k).head(d));
    covariances.push_back(mixture.covariance(k).topLeftCorner(d, d));
    // GMR's local linear model, A_k = C_x'x C_x^-1, projected onto A + A^T <= -2 epsilon I; by
    // a solve, A_k^T = C_x^-1 C_xx' (C symmetric positive definite).
    const Eigen::MatrixXd& c = mixture.covariance(k);
    const Eigen::MatrixXd a_start =
        c.topLeftCorner(d, d).llt().solve(c.topRightCorner(d, d)).transpose();
    ParametersFromMatrix(a_start, options.min_contraction, z.data() + k * per);
  }
  Problem problem =
      MakeProblem(positions, velocities, target, covariances, options.min_contraction);
  for (int k = 0; k < options.components; ++k) {
    for (int i = 0; i < d; ++i) z.push_back(means[static_cast<std::size_t>(k)][i]);
  }
  for (int k = 0; k < options.components; ++k)
    z.push_back(std::log(weights[static_cast<std::size_t>(k)]));
  nlopt::opt optimiser(nlopt::LD_LBFGS, static_cast<unsigned>(z.size()));
  optimiser.set_min_objective(Objective, &problem);
  optimiser.set_ftol_rel(1e-12);
  optimiser.set_xtol_rel(1e-10);
  optimiser.set_maxeval(options.max_evaluations);
  double best = 0.0;
  try {
    optimiser.optimize(z, best);
  } catch (const nlopt::roundoff_limited&) {
    // z holds the best point found
  } catch (const std::exception& error) {
    ThrowInvalidInput(kLearner, "training", std::string("NLopt failed: ") + error.what());
  }
  std::vector<Eigen::MatrixXd> matrices;
  double prior_total = 0.0;
  for (int k = 0; k < options.components; ++k) {
    matrices.push_back(MatrixFromParameters(z.data() + k * per, d, options.min_contraction));
    means[static_cast<std::size_t>(k)] = Eigen::Map<const Eigen::VectorXd>(z.data() + MeanOffset(problem) + k * d, d);
    weights[static_cast<std::size_t>(k)] = std::exp(z[static_cast<std::size_t>(PriorOffset(problem) + k)]);
    prior_total += weights[static_cast<std::size_t>(k)];
  }
  for (double& w : weights) w /= prior_total;
  return StableDynamicalSystem(GaussianMixture(weights, means, covariances), std::move(matrices),
                               target);
}

double testing::StableDsObjective(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                  const Eigen::Ref<const Eigen::MatrixXd>& velocities,
                                  const Eigen::Ref<const Eigen::VectorXd>& target,
                                  const std::vector<Eigen::MatrixXd>& gating_covariances,
                                  double min_contraction,
                                  const Eigen::Ref<const Eigen::VectorXd>& parameters,
                                  Eigen::Ref<Eigen::VectorXd> gradient) {
  Problem problem = MakeProblem(positions, velocities, target, gating_covariances, min_contraction);
  const Eigen::Index size = PriorOffset(problem) + problem.components;
  if (parameters.size() != size || gradient.size() != size) {
    ThrowInvalidInput(kLearner, "testing::StableDsObjective",
                      "needs " + std::to_string(size) + " parameters");
  }
  const Eigen::VectorXd z = parameters;
  Eigen::VectorXd g(size);
  const double value = Objective(static_cast<unsigned>(size), z.data(), g.data(), &problem);
  gradient = g;
  return value;
}

}  // namespace handsim::learning
