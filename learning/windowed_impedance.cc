#include "learning/windowed_impedance.h"

#include <Eigen/Dense>
#include <cmath>
#include <nlopt.hpp>
#include <string>

#include "learning/gradient_testing.h"
#include "learning/validation.h"

namespace handsim::learning {

namespace {

constexpr const char* kLearner = "WindowedImpedance";

// Forces the model predicts: K (x_r - x(i)) + D (x_r' - x'(i)), one row per sample.
Eigen::MatrixXd Predicted(const Eigen::MatrixXd& x, const Eigen::MatrixXd* v, const Eigen::MatrixXd& k,
                          const Eigen::VectorXd& x_r, const Eigen::MatrixXd& damping,
                          const Eigen::VectorXd& v_r) {
  Eigen::MatrixXd predicted = ((-x).rowwise() + x_r.transpose()) * k.transpose();
  if (v != nullptr) predicted += ((-*v).rowwise() + v_r.transpose()) * damping.transpose();
  return predicted;
}

bool PositiveSemidefinite(const Eigen::MatrixXd& k) {
  const Eigen::MatrixXd symmetric = 0.5 * (k + k.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric).eigenvalues().minCoeff() >=
         -1e-9 * k.norm();
}

double ResidualRms(const Eigen::MatrixXd& x, const Eigen::MatrixXd* v, const Eigen::MatrixXd& f,
                   const ImpedanceWindow& w) {
  return std::sqrt((f - Predicted(x, v, w.stiffness, w.reference, w.damping, w.reference_velocity))
                       .squaredNorm() /
                   static_cast<double>(x.rows()));
}

bool MeetsBounds(const Eigen::MatrixXd& x, const Eigen::MatrixXd& k, const Eigen::VectorXd& x_r,
                 const WindowedImpedanceOptions& options) {
  if (k.maxCoeff() > options.stiffness_limit) return false;  // eq 14, K_jk <= k_lim
  const double farthest = (x.rowwise() - x_r.transpose()).rowwise().norm().maxCoeff();
  return farthest <= options.reference_distance_limit;  // eq 14, |x_r - x(i)| <= dx_lim
}

// The bounded problem in scaled variables z = [K / k_scale (d^2), D / d_scale (d^2, with
// damping), (x_r - centre) / x_scale (d)], column-major blocks.
struct BoundedProblem {
  const Eigen::MatrixXd* x = nullptr;
  const Eigen::MatrixXd* v = nullptr;  // null without damping
  const Eigen::MatrixXd* f = nullptr;
  int d = 0;
  // K = k_scale L L^T with L the lower triangle of the first d^2 variables (symmetric positive
  // semidefinite by construction) instead of K = k_scale * those variables.
  bool positive_semidefinite = false;
  double k_scale = 1.0;
  double d_scale = 1.0;
  double x_scale = 1.0;
  Eigen::VectorXd centre;
  Eigen::VectorXd v_r;  // fixed reference velocity (the window's mean)
  double objective_scale = 1.0;
  int reference_offset() const { return (v != nullptr ? 2 : 1) * d * d; }
};

void Unpack(const BoundedProblem& p, const double* z, Eigen::MatrixXd& k, Eigen::MatrixXd& damping,
            Eigen::VectorXd& x_r) {
  if (p.positive_semidefinite) {
    const Eigen::MatrixXd lower = Eigen::Map<const Eigen::MatrixXd>(z, p.d, p.d).triangularView<Eigen::Lower>();
    k = p.k_scale * lower * lower.transpose();
  } else {
    k = p.k_scale * Eigen::Map<const Eigen::MatrixXd>(z, p.d, p.d);
  }
  damping = p.v != nullptr ? Eigen::MatrixXd(p.d_scale * Eigen::Map<const Eigen::MatrixXd>(z + p.d * p.d, p.d, p.d))
                           : Eigen::MatrixXd();
  x_r = p.centre + p.x_scale * Eigen::Map<const Eigen::VectorXd>(z + p.reference_offset(), p.d);
}

// Eq 13 (eq 12 with damping), sum_i |f(i) - K (x_r - x(i)) - D (x_r' - x'(i))|^2, scaled, with
// its gradient: dJ/dK = -2 sum r_i (x_r - x_i)^T, dJ/dD = -2 sum r_i (x_r' - x'_i)^T,
// dJ/dx_r = -2 K^T sum r_i.
double Objective(unsigned, const double* z, double* gradient, void* data) {
  const auto& p = *static_cast<const BoundedProblem*>(data);
  Eigen::MatrixXd k, damping;
  Eigen::VectorXd x_r;
  Unpack(p, z, k, damping, x_r);
  const Eigen::MatrixXd offsets = (-*p.x).rowwise() + x_r.transpose();
  const Eigen::MatrixXd residuals = *p.f - Predicted(*p.x, p.v, k, x_r, damping, p.v_r);
  if (gradient) {
    const Eigen::MatrixXd d_k = -2.0 * residuals.transpose() * offsets;
    if (p.positive_semidefinite) {  // K = k_scale L L^T: dJ/dL = k_scale (G + G^T) L, lower part
      const Eigen::MatrixXd lower = Eigen::Map<const Eigen::MatrixXd>(z, p.d, p.d).triangularView<Eigen::Lower>();
      const Eigen::MatrixXd d_lower = (d_k + d_k.transpose()) * lower * p.k_scale * p.objective_scale;
      Eigen::Map<Eigen::MatrixXd>(gradient, p.d, p.d) = d_lower.triangularView<Eigen::Lower>();
    } else {
      Eigen::Map<Eigen::MatrixXd>(gradient, p.d, p.d) = d_k * p.k_scale * p.objective_scale;
    }
    if (p.v != nullptr) {
      const Eigen::MatrixXd velocity_offsets = (-*p.v).rowwise() + p.v_r.transpose();
      const Eigen::MatrixXd d_d = -2.0 * residuals.transpose() * velocity_offsets;
      Eigen::Map<Eigen::MatrixXd>(gradient + p.d * p.d, p.d, p.d) = d_d * p.d_scale * p.objective_scale;
    }
    const Eigen::VectorXd d_x = -2.0 * k.transpose() * residuals.colwise().sum().transpose();
    Eigen::Map<Eigen::VectorXd>(gradient + p.reference_offset(), p.d) = d_x * p.x_scale * p.objective_scale;
  }
  return residuals.squaredNorm() * p.objective_scale;
}

struct DistanceConstraint {
  const BoundedProblem* problem;
  Eigen::Index sample;
  double limit;
};

// |x_r - x(i)|^2 - dx_lim^2 <= 0, scaled by 1 / x_scale^2.
double Distance(unsigned n, const double* z, double* gradient, void* data) {
  const auto& c = *static_cast<const DistanceConstraint*>(data);
  const BoundedProblem& p = *c.problem;
  const int offset_index = p.reference_offset();
  const Eigen::VectorXd x_r = p.centre + p.x_scale * Eigen::Map<const Eigen::VectorXd>(z + offset_index, p.d);
  const Eigen::VectorXd offset = x_r - p.x->row(c.sample).transpose();
  if (gradient) {
    for (unsigned i = 0; i < n; ++i) gradient[i] = 0.0;
    Eigen::Map<Eigen::VectorXd>(gradient + offset_index, p.d) = 2.0 * offset / p.x_scale;
  }
  return (offset.squaredNorm() - c.limit * c.limit) / (p.x_scale * p.x_scale);
}

struct EntryConstraint {
  const BoundedProblem* problem;
  int row, col;  // row >= col
  double limit;  // k_lim / k_scale
};

// (L L^T)_rc - k_lim / k_scale <= 0 (eq 14, K_rc <= k_lim, under K = k_scale L L^T).
double Entry(unsigned n, const double* z, double* gradient, void* data) {
  const auto& c = *static_cast<const EntryConstraint*>(data);
  const int d = c.problem->d;
  const Eigen::MatrixXd lower = Eigen::Map<const Eigen::MatrixXd>(z, d, d).triangularView<Eigen::Lower>();
  if (gradient) {
    for (unsigned i = 0; i < n; ++i) gradient[i] = 0.0;
    Eigen::Map<Eigen::MatrixXd> g(gradient, d, d);
    // d (L_r . L_c) / dL_r = L_c, / dL_c = L_r (rows of L), lower entries only.
    for (int j = 0; j <= c.row; ++j) g(c.row, j) += lower(c.col, j);
    for (int j = 0; j <= c.col; ++j) g(c.col, j) += lower(c.row, j);
  }
  return lower.row(c.row).dot(lower.row(c.col)) - c.limit;
}

ImpedanceWindow FitWindowUnflagged(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                          const Eigen::MatrixXd* velocity_input,
                          const Eigen::Ref<const Eigen::MatrixXd>& forces,
                          const WindowedImpedanceOptions& options, const ImpedanceWindow* previous) {
  const int d = static_cast<int>(positions.cols());
  const bool with_damping = velocity_input != nullptr;
  if (d < 1 || forces.cols() != d || forces.rows() != positions.rows() ||
      (with_damping && (velocity_input->rows() != positions.rows() || velocity_input->cols() != d))) {
    ThrowInvalidInput(kLearner, "positions/velocities/forces",
                      "need N x d matrices of the same size (got positions " +
                          std::to_string(positions.rows()) + " x " + std::to_string(d) + ", forces " +
                          std::to_string(forces.rows()) + " x " + std::to_string(forces.cols()) + ")");
  }
  const int parameters = (with_damping ? 2 * d : d) + 1;  // a row of K (and D), and c_j
  if (positions.rows() < parameters) {
    ThrowInvalidInput(kLearner, "window",
                      std::to_string(positions.rows()) + " samples cannot fit " +
                          (with_damping ? "K, D and x_r" : "K and x_r") + ": each of the " +
                          std::to_string(d) + " force components has " + std::to_string(parameters) +
                          " unknowns (a row of K" + (with_damping ? ", a row of D" : "") +
                          " and c); use a window of at least " + std::to_string(parameters) +
                          " samples");
  }
  RequireFinite(positions, kLearner, "positions");
  RequireFinite(forces, kLearner, "forces");
  if (with_damping) RequireFinite(*velocity_input, kLearner, "velocities");
  const double kInf = std::numeric_limits<double>::infinity();
  RequireInRange(options.stiffness_limit, std::numeric_limits<double>::min(), kInf, kLearner,
                 "stiffness_limit k_lim", "N/m");
  RequireInRange(options.reference_distance_limit, std::numeric_limits<double>::min(), kInf,
                 kLearner, "reference_distance_limit dx_lim", "m");
  RequireInRange(options.reference_velocity_limit, std::numeric_limits<double>::min(), kInf,
                 kLearner, "reference_velocity_limit dxdot_lim", "m/s");

  const Eigen::MatrixXd x = positions;
  const Eigen::MatrixXd f = forces;
  const Eigen::Index n = x.rows();
  const Eigen::VectorXd x_mean = x.colwise().mean().transpose();
  const Eigen::VectorXd f_mean = f.colwise().mean().transpose();
  const Eigen::MatrixXd dx = x.rowwise() - x_mean.transpose();
  const Eigen::MatrixXd df = f.rowwise() - f_mean.transpose();

  ImpedanceWindow window;
  window.samples = static_cast<int>(n);
  Eigen::MatrixXd v;
  Eigen::MatrixXd regressors = dx;
  if (with_damping) {
    v = *velocity_input;
    // x_r' = the window's mean velocity (the paper's "desired velocity = measured", in the mean).
    window.reference_velocity = v.colwise().mean().transpose();
    const double spread = (v.rowwise() - window.reference_velocity.transpose()).rowwise().norm().maxCoeff();
    if (spread > options.reference_velocity_limit) {
      ThrowInvalidInput(kLearner, "velocities",
                        "vary by " + std::to_string(spread) +
                            " m/s about their mean, more than dxdot_lim (eq 14): no constant x_r' "
                            "fits; shorten the window or raise reference_velocity_limit");
    }
    regressors.resize(n, 2 * d);
    regressors << dx, v.rowwise() - window.reference_velocity.transpose();
  }
  const Eigen::MatrixXd* vp = with_damping ? &v : nullptr;

  const Eigen::JacobiSVD<Eigen::MatrixXd> position_svd(dx);
  const double position_spread = position_svd.singularValues().minCoeff() / std::sqrt(static_cast<double>(n));
  double velocity_spread = kInf;
  if (with_damping) {
    // The velocities' excitation beyond what the positions explain (else D and K mix).
    const Eigen::JacobiSVD<Eigen::MatrixXd> joint(regressors);
    velocity_spread = joint.singularValues().minCoeff() / std::sqrt(static_cast<double>(n));
  }
  if (!(position_spread > options.min_excitation) ||
      (with_damping && !(velocity_spread > options.min_velocity_excitation))) {
    // x (or x') does not move along some direction: K cannot be separated from x_r there.
    window.degenerate = true;
    const bool have_fallback = options.fallback_stiffness.rows() == d && options.fallback_stiffness.cols() == d &&
                               (!with_damping || (options.fallback_damping.rows() == d &&
                                                  options.fallback_damping.cols() == d));
    if (previous != nullptr) {
      window.stiffness = previous->stiffness;
      window.damping = previous->damping;
    } else if (have_fallback) {
      window.stiffness = options.fallback_stiffness;
      if (with_damping) window.damping = options.fallback_damping;
    } else {
      ThrowInvalidInput(kLearner, "positions",
                        "the window is degenerate (x moves by " + std::to_string(position_spread) +
                            " m rms in its least-excited direction, below min_excitation" +
                            (with_damping ? ", or x' is not excited independently of x" : "") +
                            "): K and x_r cannot be separated; give options.fallback_stiffness (d x d)" +
                            (with_damping ? " and fallback_damping" : "") +
                            " for a degenerate first window");
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(window.stiffness);
    if (!lu.isInvertible()) {
      ThrowInvalidInput(kLearner, "fallback/previous stiffness", "is singular; x_r is undetermined");
    }
    // Least-squares x_r for the kept K (and D, with x_r' = mean x', whose term then averages 0).
    window.reference = x_mean + lu.solve(f_mean);
    window.residual_rms = ResidualRms(x, vp, f, window);
    return window;
  }

  // Linear least squares: f(i) - mean f = -K (x(i) - mean x) - D (x'(i) - mean x').
  const Eigen::MatrixXd coefficients =
      -regressors.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(df);  // [K^T; D^T]
  const Eigen::MatrixXd k = coefficients.topRows(d).transpose();
  if (with_damping) window.damping = coefficients.bottomRows(d).transpose();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(k);
  // c = K x_r + D x_r' = mean f + K mean x + D mean x', and x_r' = mean x': x_r = mean x + K^-1 mean f.
  const Eigen::VectorXd x_r = lu.isInvertible() ? Eigen::VectorXd(x_mean + lu.solve(f_mean)) : x_mean;
  if (lu.isInvertible() && MeetsBounds(x, k, x_r, options) &&
      (!options.require_positive_semidefinite || PositiveSemidefinite(k))) {
    window.stiffness = k;
    window.reference = x_r;
    window.residual_rms = ResidualRms(x, vp, f, window);
    return window;
  }

  // Bounds active: eq 13 (12) under eq 14 by SLSQP, in scaled variables.
  window.constrained = true;
  const double farthest_from_mean = dx.rowwise().norm().maxCoeff();
  if (farthest_from_mean > options.reference_distance_limit) {
    ThrowInvalidInput(kLearner, "positions",
                      "the window spans more than dx_lim around its mean (" +
                          std::to_string(farthest_from_mean) +
                          " m): no x_r may lie within dx_lim of every sample; raise dx_lim or "
                          "shorten the window");
  }
  BoundedProblem problem;
  problem.x = &x;
  problem.v = vp;
  problem.f = &f;
  problem.d = d;
  problem.positive_semidefinite = options.require_positive_semidefinite;
  problem.centre = x_mean;
  problem.v_r = window.reference_velocity;
  problem.k_scale = std::max(1e-12, std::isfinite(options.stiffness_limit) ? options.stiffness_limit
                                                                            : k.cwiseAbs().maxCoeff());
  problem.d_scale = with_damping ? std::max(1e-12, window.damping.cwiseAbs().maxCoeff()) : 1.0;
  problem.x_scale = std::max(1e-12, std::sqrt(dx.squaredNorm() / static_cast<double>(n)));
  problem.objective_scale = 1.0 / std::max(1e-300, f.squaredNorm());
  const int variables = problem.reference_offset() + d;
  nlopt::opt optimiser(nlopt::LD_SLSQP, static_cast<unsigned>(variables));
  std::vector<double> upper(static_cast<std::size_t>(variables), HUGE_VAL);
  std::vector<EntryConstraint> entries;
  if (problem.positive_semidefinite) {
    if (std::isfinite(options.stiffness_limit)) {
      entries.reserve(static_cast<std::size_t>(d * (d + 1) / 2));
      for (int col = 0; col < d; ++col)
        for (int row = col; row < d; ++row)
          entries.push_back({&problem, row, col, options.stiffness_limit / problem.k_scale});
    }
  } else {
    for (int i = 0; i < d * d; ++i) upper[static_cast<std::size_t>(i)] = options.stiffness_limit / problem.k_scale;
  }
  optimiser.set_upper_bounds(upper);
  optimiser.set_min_objective(Objective, &problem);
  for (EntryConstraint& c : entries) optimiser.add_inequality_constraint(Entry, &c, 1e-12);
  std::vector<DistanceConstraint> constraints;
  if (std::isfinite(options.reference_distance_limit)) {
    constraints.reserve(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) constraints.push_back({&problem, i, options.reference_distance_limit});
    for (DistanceConstraint& c : constraints) optimiser.add_inequality_constraint(Distance, &c, 1e-10);
  }
  optimiser.set_xtol_rel(1e-10);
  optimiser.set_ftol_rel(1e-14);
  optimiser.set_maxeval(2000);
  // Start: the linear K clipped to k_lim (and its D), x_r at the window's mean (feasible).
  std::vector<double> z(static_cast<std::size_t>(variables), 0.0);
  if (problem.positive_semidefinite) {
    // The nearest SPD matrix to the symmetrised linear K (eigenvalues clipped to >= 1e-3 of the
    // largest), scaled to meet k_lim: its Cholesky factor.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (k + k.transpose()));
    // A start near K = 0 sits on the stationary point of K = L L^T (dJ/dL = 0 at L = 0), where
    // SLSQP stops: when the linear K is (nearly) zero or indefinite -- forces that do not change
    // with the position -- start no lower than the stiffness that gives the mean force with x_r
    // at the distance bound, |mean f| / dx_lim.
    const double top = std::max(eigen.eigenvalues().cwiseAbs().maxCoeff(), 1e-12);
    double floor = 1e-3 * top;
    if (std::isfinite(options.reference_distance_limit))
      floor = std::max(floor, f_mean.norm() / options.reference_distance_limit);
    Eigen::MatrixXd start = eigen.eigenvectors() *
                            eigen.eigenvalues().cwiseMax(floor).asDiagonal() *
                            eigen.eigenvectors().transpose();
    if (std::isfinite(options.stiffness_limit) && start.maxCoeff() > options.stiffness_limit) {
      start *= options.stiffness_limit / start.maxCoeff();
    }
    Eigen::Map<Eigen::MatrixXd>(z.data(), d, d) = Eigen::MatrixXd((start / problem.k_scale).llt().matrixL());
    // x_r towards where the start's K puts it, mean x + K^-1 mean f, as far as the distance bound
    // allows (s in [0, 1] by bisection; s = 0, the mean, is feasible): from the mean, forces that
    // rise with x (an indefinite linear K) would draw SLSQP down to K = 0 instead of forward.
    if (std::isfinite(options.reference_distance_limit)) {
      const Eigen::VectorXd towards = start.llt().solve(f_mean);
      const auto feasible = [&](double s) {
        const Eigen::VectorXd x_r = x_mean + s * towards;
        return (x.rowwise() - x_r.transpose()).rowwise().norm().maxCoeff() <=
               options.reference_distance_limit;
      };
      double lo = 0.0, hi = 1.0;
      if (feasible(hi)) {
        lo = hi;
      } else {
        for (int i = 0; i < 60; ++i) {
          const double mid = 0.5 * (lo + hi);
          (feasible(mid) ? lo : hi) = mid;
        }
      }
      Eigen::Map<Eigen::VectorXd>(z.data() + problem.reference_offset(), d) =
          lo * towards / problem.x_scale;
    }
  } else {
    Eigen::Map<Eigen::MatrixXd>(z.data(), d, d) = k.cwiseMin(options.stiffness_limit) / problem.k_scale;
  }
  if (with_damping) Eigen::Map<Eigen::MatrixXd>(z.data() + d * d, d, d) = window.damping / problem.d_scale;
  double best = 0.0;
  try {
    optimiser.optimize(z, best);
  } catch (const nlopt::roundoff_limited&) {
    // z holds the best point found
  } catch (const std::exception& error) {
    ThrowInvalidInput(kLearner, "bounded fit", std::string("NLopt failed: ") + error.what());
  }
  Unpack(problem, z.data(), window.stiffness, window.damping, window.reference);
  window.residual_rms = ResidualRms(x, vp, f, window);
  return window;
}

ImpedanceWindow FitWindow(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                          const Eigen::MatrixXd* velocity_input,
                          const Eigen::Ref<const Eigen::MatrixXd>& forces,
                          const WindowedImpedanceOptions& options, const ImpedanceWindow* previous) {
  ImpedanceWindow window = FitWindowUnflagged(positions, velocity_input, forces, options, previous);
  window.positive_semidefinite = PositiveSemidefinite(window.stiffness);
  return window;
}

std::vector<ImpedanceWindow> Estimate(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                      const Eigen::MatrixXd* velocities,
                                      const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                      const WindowedImpedanceOptions& options) {
  const int hop = options.hop_samples == 0 ? options.window_samples : options.hop_samples;
  const Eigen::Index parameters = (velocities != nullptr ? 2 : 1) * positions.cols() + 1;
  if (options.window_samples < parameters) {
    ThrowInvalidInput(kLearner, "window_samples",
                      std::to_string(options.window_samples) + " is shorter than the " +
                          std::to_string(parameters) + " parameters per force component it fits (a row of K" +
                          (velocities != nullptr ? ", a row of D" : "") + " and c = K x_r" +
                          (velocities != nullptr ? " + D x_r'" : "") + ")");
  }
  if (hop < 1) ThrowInvalidInput(kLearner, "hop_samples", "must be >= 1 (or 0 for the window length)");
  if (positions.rows() < options.window_samples) {
    ThrowInvalidInput(kLearner, "positions",
                      std::to_string(positions.rows()) + " samples, fewer than one window of " +
                          std::to_string(options.window_samples));
  }
  std::vector<ImpedanceWindow> windows;
  for (Eigen::Index start = 0; start + options.window_samples <= positions.rows(); start += hop) {
    const ImpedanceWindow* previous = windows.empty() ? nullptr : &windows.back();
    ImpedanceWindow window;
    if (velocities != nullptr) {
      const Eigen::MatrixXd v = velocities->middleRows(start, options.window_samples);
      window = FitWindow(positions.middleRows(start, options.window_samples), &v,
                         forces.middleRows(start, options.window_samples), options, previous);
    } else {
      window = FitWindow(positions.middleRows(start, options.window_samples), nullptr,
                         forces.middleRows(start, options.window_samples), options, previous);
    }
    window.first_sample = static_cast<int>(start);
    windows.push_back(std::move(window));
  }
  return windows;
}

}  // namespace

ImpedanceWindow FitImpedanceWindow(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                   const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                   const WindowedImpedanceOptions& options,
                                   const ImpedanceWindow* previous) {
  return FitWindow(positions, nullptr, forces, options, previous);
}

ImpedanceWindow FitImpedanceWindow(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                   const Eigen::Ref<const Eigen::MatrixXd>& velocities,
                                   const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                   const WindowedImpedanceOptions& options,
                                   const ImpedanceWindow* previous) {
  const Eigen::MatrixXd v = velocities;
  return FitWindow(positions, &v, forces, options, previous);
}

std::vector<ImpedanceWindow> EstimateWindowedImpedance(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                                       const WindowedImpedanceOptions& options) {
  return Estimate(positions, nullptr, forces, options);
}

std::vector<ImpedanceWindow> EstimateWindowedImpedance(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& velocities,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                                       const WindowedImpedanceOptions& options) {
  const Eigen::MatrixXd v = velocities;
  return Estimate(positions, &v, forces, options);
}

namespace {

// A BoundedProblem over the testing problem's matrices (which must outlive it).
BoundedProblem TestingProblem(const testing::ImpedanceProblem& t, Eigen::Index z_size) {
  BoundedProblem p;
  p.x = &t.positions;
  p.v = t.velocities.size() > 0 ? &t.velocities : nullptr;
  p.f = &t.forces;
  p.d = static_cast<int>(t.positions.cols());
  p.positive_semidefinite = t.positive_semidefinite;
  p.k_scale = t.k_scale;
  p.d_scale = t.d_scale;
  p.x_scale = t.x_scale;
  p.centre = t.centre;
  p.v_r = t.reference_velocity;
  p.objective_scale = t.objective_scale;
  if (z_size != p.reference_offset() + p.d) {
    ThrowInvalidInput(kLearner, "testing problem",
                      "needs " + std::to_string(p.reference_offset() + p.d) + " variables");
  }
  return p;
}

}  // namespace

double testing::ImpedanceObjective(const ImpedanceProblem& problem,
                                   const Eigen::Ref<const Eigen::VectorXd>& z,
                                   Eigen::Ref<Eigen::VectorXd> gradient) {
  BoundedProblem p = TestingProblem(problem, z.size());
  const Eigen::VectorXd variables = z;
  Eigen::VectorXd g(z.size());
  const double value = Objective(static_cast<unsigned>(z.size()), variables.data(), g.data(), &p);
  gradient = g;
  return value;
}

double testing::ImpedanceDistanceConstraint(const ImpedanceProblem& problem, int sample,
                                            double limit,
                                            const Eigen::Ref<const Eigen::VectorXd>& z,
                                            Eigen::Ref<Eigen::VectorXd> gradient) {
  BoundedProblem p = TestingProblem(problem, z.size());
  DistanceConstraint c{&p, sample, limit};
  const Eigen::VectorXd variables = z;
  Eigen::VectorXd g(z.size());
  const double value = Distance(static_cast<unsigned>(z.size()), variables.data(), g.data(), &c);
  gradient = g;
  return value;
}

double testing::ImpedanceEntryConstraint(const ImpedanceProblem& problem, int row, int col,
                                         double limit, const Eigen::Ref<const Eigen::VectorXd>& z,
                                         Eigen::Ref<Eigen::VectorXd> gradient) {
  BoundedProblem p = TestingProblem(problem, z.size());
  EntryConstraint c{&p, row, col, limit};
  const Eigen::VectorXd variables = z;
  Eigen::VectorXd g(z.size());
  const double value = Entry(static_cast<unsigned>(z.size()), variables.data(), g.data(), &c);
  gradient = g;
  return value;
}

}  // namespace handsim::learning
