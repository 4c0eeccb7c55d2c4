// A stable dynamical system for motion (paper 004 section 5.1.1, after SEDS, Khansari-Zadeh and
// Billard 2011): the velocity as a function of the position relative to the target x*,
//   x' = f(x) = sum_k h_k(x) A_k (x - x*),   h_k(x) = pi_k N(x; mu_k, S_k) / sum_i pi_i N(x; mu_i, S_i),
// i.e. GMR on a mixture over (x, x') whose components have x'-means A_k mu_k + b_k with
// b_k = -A_k x* (the SEDS equality constraint) and A_k + A_k^T negative definite (the SEDS
// inequality constraint). Then V = |x - x*|^2 has V' = 2 (x - x*)^T sum_k h_k A_k (x - x*) < 0 for
// every x != x*: every start converges to the target.
//
// Training (SEDS's MSE criterion, not all of SEDS): EM on the demonstrations (x, x') gives the
// start -- the gating mixture is its x-marginal, each A_k its local GMR regression matrix
// projected onto the constraint set. NLopt (L-BFGS, analytic gradient) then minimises the mean
// squared velocity error over the demonstrations in the A_k, the gating means mu_k and the
// priors pi_k; the gating covariances S_k stay at their EM values (SEDS proper optimises them
// too). The constraint is built into the parametrisation A_k = -(L_k L_k^T + epsilon I) +
// (U_k - U_k^T), L_k lower triangular, U_k strictly upper: the symmetric part is
// -(L_k L_k^T + epsilon I), negative definite for any parameters, so the optimiser needs no
// constraint and every iterate is stable.
//
// Units: x, x* [m]; x' [m/s]; A_k [1/s]; epsilon [1/s].
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "learning/gaussian_mixture.h"

namespace handsim::learning {

struct StableDsOptions {
  int components = 2;               ///< K >= 1
  double min_contraction = 1e-3;    ///< epsilon [1/s], > 0: A_k + A_k^T <= -2 epsilon I
  std::uint64_t seed = 1;           ///< EM start
  int max_evaluations = 3000;       ///< NLopt
};

class StableDynamicalSystem {
 public:
  static constexpr int kMaxDimension = 8;
  static constexpr int kMaxComponents = 32;

  /// gating: a mixture over x (dimension d); matrices: K matrices d x d with A_k + A_k^T negative
  /// definite (checked); target x*.
  StableDynamicalSystem(GaussianMixture gating, std::vector<Eigen::MatrixXd> matrices,
                        Eigen::VectorXd target);

  int dimension() const { return gating_.dimension(); }
  const GaussianMixture& gating() const { return gating_; }
  const std::vector<Eigen::MatrixXd>& matrices() const { return matrices_; }
  const Eigen::VectorXd& target() const { return target_; }

  /// x' = f(x). No allocation.
  void Velocity(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> velocity) const;

 private:
  GaussianMixture gating_;
  std::vector<Eigen::MatrixXd> matrices_;
  Eigen::VectorXd target_;
};

/// Trains from demonstrations: positions and velocities (N x d each, one sample per row, every
/// trajectory ending at the target), target x*.
StableDynamicalSystem FitStableDynamicalSystem(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                               const Eigen::Ref<const Eigen::MatrixXd>& velocities,
                                               const Eigen::Ref<const Eigen::VectorXd>& target,
                                               const StableDsOptions& options = {});

}  // namespace handsim::learning
