// Windowed impedance estimation (paper 002 eq 11-14): over windows of N_t consecutive samples,
// fit the stiffness K and the reference x_r of
//   f(i) = K (x_r - x(i)),  i = 1 ... N_t                                    (eq 11 without D)
// by least squares (eq 13) under the bounds of eq 14: K_jk <= k_lim and |x_r - x(i)| <= dx_lim,
// and (by default) K positive semidefinite, which the paper's text requires next to eq 14.
// Optionally (given the velocities x'(i)) with the damping of eq 11-12,
//   f(i) = K (x_r - x(i)) + D (x_r' - x'(i)).
// The data determine only c = K x_r + D x_r', not x_r and x_r' separately (one d-vector equation
// for 2d unknowns). handsim resolves this with the paper's own assumption that the desired
// velocity equals the measured one, applied in the mean: x_r' = the window's mean velocity. The
// velocity bound of eq 14, |x_r' - x'(i)| <= dxdot_lim, is then a property of the data: a window
// whose velocities spread further is refused.
//
// Method. With c = K x_r (+ D x_r') the model is linear, f(i) = c - K x(i) (- D x'(i)): K (and D)
// come from the regression of the forces on the centred positions (and velocities), and
// x_r = mean(x) + K^-1 mean(f) (with x_r' = mean(x')). If that solution meets the bounds it is the
// constrained optimum too. Otherwise eq 13 (eq 12) is minimised over (K, D, x_r) under the bounds
// with NLopt (SLSQP, analytic gradients), started from the clipped linear solution.
//
// Degenerate windows. If x barely moves in some direction (the spread of x along it, as an rms
// distance, is below min_excitation), the data do not separate K from x_r along it: any K gives
// the same forces. Such a window keeps the previous window's K (the first window uses
// fallback_stiffness, which must then be given) and solves only x_r = mean(x) + K^-1 mean(f), the
// least-squares reference for that K; it is flagged `degenerate`. With damping, x' must be
// excited too (spread above min_velocity_excitation), and a degenerate window keeps K and D.
//
// Units: x [m] (or rad), x' [m/s], f [N] (or N*m), K [N/m] (N*m/rad), D [N*s/m], k_lim [N/m],
// dx_lim [m], dxdot_lim [m/s], min_excitation [m], min_velocity_excitation [m/s].
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace handsim::learning {

struct WindowedImpedanceOptions {
  int window_samples = 50;  ///< N_t, >= d + 1 (d + 1 unknowns per force component)
  int hop_samples = 0;      ///< samples between window starts, >= 1; 0: = window_samples
  double stiffness_limit = std::numeric_limits<double>::infinity();  ///< k_lim [N/m], > 0
  double reference_distance_limit = std::numeric_limits<double>::infinity();  ///< dx_lim [m], > 0
  /// dxdot_lim [m/s], > 0 (only with velocities)
  double reference_velocity_limit = std::numeric_limits<double>::infinity();
  /// Paper 002 (text before eq 14): "the stiffness matrix should be positive semi-definite".
  /// true: a linear solution with an indefinite symmetric part is rejected, and the bounded fit
  /// uses K = L L^T (symmetric PSD by construction) with K_ij <= k_lim as constraints. false:
  /// K is a free d x d matrix bounded only by eq 14 -- whose optimum can be physically
  /// meaningless (large negative off-diagonal entries: only an upper bound applies).
  bool require_positive_semidefinite = true;
  double min_excitation = 1e-9;           ///< [m], >= 0
  double min_velocity_excitation = 1e-9;  ///< [m/s], >= 0 (only with velocities)
  Eigen::MatrixXd fallback_stiffness;     ///< d x d SPD [N/m], for a degenerate first window
  Eigen::MatrixXd fallback_damping;       ///< d x d [N*s/m], likewise, with velocities
};

struct ImpedanceWindow {
  int first_sample = 0;
  int samples = 0;
  Eigen::MatrixXd stiffness;  ///< K [N/m]
  Eigen::VectorXd reference;  ///< x_r [m]
  Eigen::MatrixXd damping;    ///< D [N*s/m] (empty without velocities)
  Eigen::VectorXd reference_velocity;  ///< x_r' [m/s] (empty without velocities)
  bool degenerate = false;    ///< K carried over (see above)
  bool constrained = false;   ///< the bounds of eq 14 were active: solved by NLopt
  /// Whether K's symmetric part is positive semidefinite (to -1e-9 |K|), as paper 002 requires of
  /// a stable stiffness (always true with require_positive_semidefinite, except for a degenerate
  /// window's fallback).
  bool positive_semidefinite = false;
  double residual_rms = 0.0;  ///< sqrt(mean |f - K (x_r - x)|^2) [N]
};

/// One window: positions and forces N_t x d (one sample per row). `previous` (may be null) gives
/// the K kept by a degenerate window.
ImpedanceWindow FitImpedanceWindow(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                   const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                   const WindowedImpedanceOptions& options,
                                   const ImpedanceWindow* previous = nullptr);
/// With damping: velocities N_t x d as well (eq 11-12).
ImpedanceWindow FitImpedanceWindow(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                   const Eigen::Ref<const Eigen::MatrixXd>& velocities,
                                   const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                   const WindowedImpedanceOptions& options,
                                   const ImpedanceWindow* previous = nullptr);

/// All windows of a recording (N x d positions and forces, N >= window_samples); windows start
/// every hop_samples; a trailing part shorter than a window is not fitted.
std::vector<ImpedanceWindow> EstimateWindowedImpedance(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                                       const WindowedImpedanceOptions& options);
/// With damping (eq 11-12).
std::vector<ImpedanceWindow> EstimateWindowedImpedance(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& velocities,
                                                       const Eigen::Ref<const Eigen::MatrixXd>& forces,
                                                       const WindowedImpedanceOptions& options);

}  // namespace handsim::learning
