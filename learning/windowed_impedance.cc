#include "learning/windowed_impedance.h"

#include <Eigen/Dense>
#include <cmath>
#include <nlopt.hpp>
#include <string>

#include "learning/validation.h"

namespace handsim::learning {

namespace {

constexpr const char* kLearner = "WindowedImpedance";

double ResidualRms(const Eigen::MatrixXd& x, const Eigen::MatrixXd& f, const Eigen::MatrixXd& k,
                   const Eigen::VectorXd& x_r) {
  const Eigen::MatrixXd predicted = ((-x).rowwise() + x_r.transpose()) * k.transpose();
  return std::sqrt((f - predicted).squaredNorm() / static_cast<double>(x.rows()));
}

bool MeetsBounds(const Eigen::MatrixXd& x, const Eigen::MatrixXd& k, const Eigen::VectorXd& x_r,
                 const WindowedImpedanceOptions& options) {
  if (k.maxCoeff() > options.stiffness_limit) return false;  // eq 14, K_jk <= k_lim
  const double farthest = (x.rowwise() - x_r.transpose()).rowwise().norm().maxCoeff();
  return farthest <= options.reference_distance_limit;  // eq 14, |x_r - x(i)| <= dx_lim
}

struct BoundedProblem {
  const Eigen::MatrixXd* x;
  const Eigen::MatrixXd* f;
  int d;
  double k_scale;  // K = k_scale * (first d^2 variables)
  double x_scale;  // x_r = centre + x_scale * (last d variables)
  Eigen::VectorXd centre;
  double objective_scale;
  std::size_t constraint = 0;  // which sample a constraint callback refers to
};

void Unpack(const BoundedProblem& p, const double* z, Eigen::MatrixXd& k, Eigen::VectorXd& x_r) {
  k = p.k_scale * Eigen::Map<const Eigen::MatrixXd>(z, p.d, p.d);
  x_r = p.centre + p.x_scale * Eigen::Map<const Eigen::VectorXd>(z + p.d * p.d, p.d);
}

// Eq 13, sum_i |f(i) - K (x_r - x(i))|^2, scaled, with its gradient in the scaled variables.
double Objective(unsigned, const double* z, double* gradient, void* data) {
  const auto& p = *static_cast<const BoundedProblem*>(data);
  Eigen::MatrixXd k;
  Eigen::VectorXd x_r;
  Unpack(p, z, k, x_r);
  const Eigen::MatrixXd offsets = (-*p.x).rowwise() + x_r.transpose();  // x_r - x(i), rows
  const Eigen::MatrixXd residuals = *p.f - offsets * k.transpose();
  if (gradient) {
    const Eigen::MatrixXd d_k = -2.0 * residuals.transpose() * offsets;  // dJ/dK
    const Eigen::VectorXd d_x = -2.0 * k.transpose() * residuals.colwise().sum().transpose();
    Eigen::Map<Eigen::MatrixXd>(gradient, p.d, p.d) = d_k * p.k_scale * p.objective_scale;
    Eigen::Map<Eigen::VectorXd>(gradient + p.d * p.d, p.d) = d_x * p.x_scale * p.objective_scale;
  }
  return residuals.squaredNorm() * p.objective_scale;
}

struct DistanceConstraint {
  const BoundedProblem* problem;
  Eigen::Index sample;
  double limit;
};

// |x_r - x(i)|^2 - dx_lim^2 <= 0, scaled by 1 / x_scale^2.
double Distance(unsigned, const double* z, double* gradient, void* data) {
  const auto& c = *static_cast<const DistanceConstraint*>(data);
  const BoundedProblem& p = *c.problem;
  const Eigen::VectorXd x_r = p.centre + p.x_scale * Eigen::Map<const Eigen::VectorXd>(z + p.d * p.d, p.d);
  const Eigen::VectorXd offset = x_r - p.x->row(c.sample).transpose();
  if (gradient) {
    for (int i = 0; i < p.d * p.d; ++i) gradient[i] = 0.0;
    Eigen::Map<Eigen::VectorXd>(gradient + p.d * p.d, p.d) = 2.0 * offset / p.x_scale;
  }
  return (offset.squaredNorm() - c.limit * c.limit) / (p.x_scale * p.x_scale);
}

}  // namespace

ImpedanceWindow FitImpedanceWindow(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                   const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                   const WindowedImpedanceOptions& options,
                                   const ImpedanceWindow* previous) {
  const int d = static_cast<int>(positions.cols());
  if (d < 1 || forces.cols() != d || forces.rows() != positions.rows()) {
    ThrowInvalidInput(kLearner, "positions/forces",
                      "need two N x d matrices of the same size (got " +
                          std::to_string(positions.rows()) + " x " + std::to_string(d) + " and " +
                          std::to_string(forces.rows()) + " x " + std::to_string(forces.cols()) + ")");
  }
  if (positions.rows() < d + 1) {
    ThrowInvalidInput(kLearner, "window",
                      std::to_string(positions.rows()) + " samples cannot fit K and x_r: each of the " +
                          std::to_string(d) + " force components has " + std::to_string(d + 1) +
                          " unknowns (a row of K and c = K x_r); use a window of at least " +
                          std::to_string(d + 1) + " samples");
  }
  RequireFinite(positions, kLearner, "positions");
  RequireFinite(forces, kLearner, "forces");
  RequireInRange(options.stiffness_limit, std::numeric_limits<double>::min(),
                 std::numeric_limits<double>::infinity(), kLearner, "stiffness_limit k_lim", "N/m");
  RequireInRange(options.reference_distance_limit, std::numeric_limits<double>::min(),
                 std::numeric_limits<double>::infinity(), kLearner, "reference_distance_limit dx_lim", "m");

  const Eigen::MatrixXd x = positions;
  const Eigen::MatrixXd f = forces;
  const Eigen::Index n = x.rows();
  const Eigen::VectorXd x_mean = x.colwise().mean().transpose();
  const Eigen::VectorXd f_mean = f.colwise().mean().transpose();
  const Eigen::MatrixXd dx = x.rowwise() - x_mean.transpose();
  const Eigen::MatrixXd df = f.rowwise() - f_mean.transpose();

  ImpedanceWindow window;
  window.samples = static_cast<int>(n);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(dx, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const double spread = svd.singularValues().minCoeff() / std::sqrt(static_cast<double>(n));
  if (!(spread > options.min_excitation)) {
    // x does not move along some direction: K cannot be separated from x_r there.
    window.degenerate = true;
    if (previous != nullptr) {
      window.stiffness = previous->stiffness;
    } else if (options.fallback_stiffness.rows() == d && options.fallback_stiffness.cols() == d) {
      window.stiffness = options.fallback_stiffness;
    } else {
      ThrowInvalidInput(kLearner, "positions",
                        "the window is degenerate (x moves by " + std::to_string(spread) +
                            " m rms in its least-excited direction, below min_excitation): K and x_r "
                            "cannot be separated; give options.fallback_stiffness (d x d) for a "
                            "degenerate first window");
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(window.stiffness);
    if (!lu.isInvertible()) {
      ThrowInvalidInput(kLearner, "fallback/previous stiffness", "is singular; x_r is undetermined");
    }
    window.reference = x_mean + lu.solve(f_mean);  // least-squares x_r for the kept K
    window.residual_rms = ResidualRms(x, f, window.stiffness, window.reference);
    return window;
  }

  // Linear least squares in (K, c): f(i) - mean f = -K (x(i) - mean x).
  const Eigen::MatrixXd k_transpose = -svd.solve(df);  // (d x d) = K^T
  Eigen::MatrixXd k = k_transpose.transpose();
  Eigen::VectorXd x_r;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(k);
  x_r = lu.isInvertible() ? Eigen::VectorXd(x_mean + lu.solve(f_mean)) : x_mean;
  if (lu.isInvertible() && MeetsBounds(x, k, x_r, options)) {
    window.stiffness = k;
    window.reference = x_r;
    window.residual_rms = ResidualRms(x, f, k, x_r);
    return window;
  }

  // Bounds active: eq 13 under eq 14 by SLSQP, in scaled variables.
  window.constrained = true;
  const double farthest_from_mean = dx.rowwise().norm().maxCoeff();
  if (farthest_from_mean > options.reference_distance_limit) {
    ThrowInvalidInput(kLearner, "positions",
                      "the window spans more than dx_lim around its mean (" +
                          std::to_string(farthest_from_mean) +
                          " m): no x_r may lie within dx_lim of every sample; raise dx_lim or "
                          "shorten the window");
  }
  BoundedProblem problem{&x, &f, d, 1.0, 1.0, x_mean, 1.0};
  problem.k_scale = std::max(1e-12, std::isfinite(options.stiffness_limit)
                                        ? options.stiffness_limit
                                        : k.cwiseAbs().maxCoeff());
  problem.x_scale = std::max(1e-12, std::sqrt(dx.squaredNorm() / static_cast<double>(n)));
  problem.objective_scale = 1.0 / std::max(1e-300, f.squaredNorm());
  const int variables = d * d + d;
  nlopt::opt optimiser(nlopt::LD_SLSQP, static_cast<unsigned>(variables));
  std::vector<double> upper(static_cast<std::size_t>(variables), HUGE_VAL);
  for (int i = 0; i < d * d; ++i) upper[static_cast<std::size_t>(i)] = options.stiffness_limit / problem.k_scale;
  optimiser.set_upper_bounds(upper);
  optimiser.set_min_objective(Objective, &problem);
  std::vector<DistanceConstraint> constraints;
  if (std::isfinite(options.reference_distance_limit)) {
    constraints.reserve(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      constraints.push_back({&problem, i, options.reference_distance_limit});
    }
    for (DistanceConstraint& c : constraints) optimiser.add_inequality_constraint(Distance, &c, 1e-10);
  }
  optimiser.set_xtol_rel(1e-10);
  optimiser.set_ftol_rel(1e-14);
  optimiser.set_maxeval(2000);
  // Start: the linear K clipped to k_lim, x_r at the window's mean (feasible, checked above).
  std::vector<double> z(static_cast<std::size_t>(variables), 0.0);
  const Eigen::MatrixXd k_start = k.cwiseMin(options.stiffness_limit);
  Eigen::Map<Eigen::MatrixXd>(z.data(), d, d) = k_start / problem.k_scale;
  double best = 0.0;
  try {
    optimiser.optimize(z, best);
  } catch (const nlopt::roundoff_limited&) {
    // z holds the best point found
  } catch (const std::exception& error) {
    ThrowInvalidInput(kLearner, "bounded fit", std::string("NLopt failed: ") + error.what());
  }
  Unpack(problem, z.data(), window.stiffness, window.reference);
  window.residual_rms = ResidualRms(x, f, window.stiffness, window.reference);
  return window;
}

std::vector<ImpedanceWindow> EstimateWindowedImpedance(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                                       const WindowedImpedanceOptions& options) {
  const int hop = options.hop_samples == 0 ? options.window_samples : options.hop_samples;
  if (options.window_samples < positions.cols() + 1) {
    ThrowInvalidInput(kLearner, "window_samples",
                      std::to_string(options.window_samples) + " is shorter than the " +
                          std::to_string(positions.cols() + 1) +
                          " parameters per force component it fits (a row of K and c = K x_r)");
  }
  if (hop < 1) ThrowInvalidInput(kLearner, "hop_samples", "must be >= 1 (or 0 for the window length)");
  if (positions.rows() < options.window_samples) {
    ThrowInvalidInput(kLearner, "positions",
                      std::to_string(positions.rows()) + " samples, fewer than one window of " +
                          std::to_string(options.window_samples));
  }
  std::vector<ImpedanceWindow> windows;
  for (Eigen::Index start = 0; start + options.window_samples <= positions.rows(); start += hop) {
    ImpedanceWindow window =
        FitImpedanceWindow(positions.middleRows(start, options.window_samples),
                           forces.middleRows(start, options.window_samples), options,
                           windows.empty() ? nullptr : &windows.back());
    window.first_sample = static_cast<int>(start);
    windows.push_back(std::move(window));
  }
  return windows;
}

}  // namespace handsim::learning
