// Windowed impedance estimation (paper 002 eq 11-14) against synthetic truth: a known piecewise
// K(t), x_r(t) is recovered from noisy forces; when the truth violates the bounds of eq 14 the
// estimate respects them and fits at least as well as a feasible comparison point; a window in
// which x does not move keeps the previous K and recovers x_r; bad windows are refused; forces
// implying an indefinite K give the best PSD K (paper 002 requires PSD), or a flag if not required.
#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <random>

#include "learning/windowed_impedance.h"
#include "sampling.h"

using namespace handsim::learning;
using Catch::Contains;

namespace {

struct Piece {
  Eigen::Matrix3d k;
  Eigen::Vector3d x_r;
};

// Samples x = x_r + 5 mm perturbations, f = K (x_r - x) + noise (sd `force_noise` N).
void Synthesise(const std::vector<Piece>& pieces, int per_piece, double force_noise,
                Eigen::MatrixXd& x, Eigen::MatrixXd& f, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = per_piece * static_cast<int>(pieces.size());
  x.resize(n, 3);
  f.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    const Piece& p = pieces[static_cast<std::size_t>(i / per_piece)];
    const Eigen::Vector3d position = p.x_r + 0.005 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    x.row(i) = position.transpose();
    f.row(i) = (p.k * (p.x_r - position) +
                force_noise * Eigen::Vector3d(normal(rng), normal(rng), normal(rng))).transpose();
  }
}

double Objective(const Eigen::MatrixXd& x, const Eigen::MatrixXd& f, const Eigen::MatrixXd& k,
                 const Eigen::VectorXd& x_r) {  // eq 13
  return (f - ((-x).rowwise() + x_r.transpose()) * k.transpose()).squaredNorm();
}

}  // namespace

TEST_CASE("windowed estimation recovers a known piecewise K(t) and x_r(t) from noisy data") {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.5, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  const std::vector<Piece> pieces = {
      {Eigen::Vector3d(100, 200, 300).asDiagonal(), {0.10, 0.00, 0.05}},
      {r * Eigen::Vector3d(400, 150, 80).asDiagonal() * r.transpose(), {0.12, 0.02, 0.04}},
      {Eigen::Vector3d(60, 60, 500).asDiagonal(), {0.15, 0.03, 0.02}}};
  Eigen::MatrixXd x, f;
  Synthesise(pieces, 100, 0.01, x, f, 2);
  WindowedImpedanceOptions options;
  options.window_samples = 50;  // two windows per piece
  const std::vector<ImpedanceWindow> windows = EstimateWindowedImpedance(x, f, options);
  REQUIRE(windows.size() == 6);
  for (const ImpedanceWindow& w : windows) {
    const Piece& truth = pieces[static_cast<std::size_t>(w.first_sample / 100)];
    // Force noise 0.01 N on 5 mm x 50 samples: K's standard error ~ 0.01 / (0.005 sqrt 50) =
    // 0.3 N/m, x_r's ~ 0.01 / (60 sqrt 50) m = 24 um at the softest axis.
    CHECK((w.stiffness - truth.k).cwiseAbs().maxCoeff() < 2.0);
    CHECK((w.reference - truth.x_r).norm() < 1.5e-4);
    CHECK_FALSE(w.degenerate);
    CHECK_FALSE(w.constrained);
    CHECK(w.positive_semidefinite);
    CHECK(w.residual_rms == Approx(0.01 * std::sqrt(3.0)).epsilon(0.3));
  }
}

TEST_CASE("windowed estimation respects the bounds of eq 14 when the truth violates them") {
  // Truth K_11 = 300 N/m > k_lim = 200 N/m, and x_r 3 cm from the samples' centre with dx_lim 2 cm.
  const Piece truth{Eigen::Vector3d(300, 120, 150).asDiagonal(), {0.03, 0.0, 0.0}};
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 60;
  Eigen::MatrixXd x(n, 3), f(n, 3);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d position = 0.004 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    x.row(i) = position.transpose();
    f.row(i) = (truth.k * (truth.x_r - position) +
                0.01 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng))).transpose();
  }
  WindowedImpedanceOptions options;
  options.window_samples = n;
  options.stiffness_limit = 200.0;
  options.reference_distance_limit = 0.02;
  const ImpedanceWindow w = FitImpedanceWindow(x, f, options);
  CHECK(w.constrained);
  CHECK(w.stiffness.maxCoeff() <= 200.0 * (1 + 1e-9));
  CHECK(w.positive_semidefinite);
  CHECK((x.rowwise() - w.reference.transpose()).rowwise().norm().maxCoeff() <= 0.02 * (1 + 1e-6));
  // At least as good as a feasible comparison: the truth's K clipped to k_lim with x_r pulled to
  // the samples (the origin moved 5 mm towards the true x_r stays within 2 cm of them).
  const Eigen::MatrixXd k_clipped = truth.k.cwiseMin(200.0);
  const Eigen::Vector3d x_feasible(0.005, 0.0, 0.0);
  REQUIRE((x.rowwise() - x_feasible.transpose()).rowwise().norm().maxCoeff() <= 0.02);
  CHECK(Objective(x, f, w.stiffness, w.reference) <= Objective(x, f, k_clipped, x_feasible));
  // The bound on K_11 is active: the optimum sits on it.
  CHECK(w.stiffness(0, 0) == Approx(200.0).epsilon(1e-6));
}

TEST_CASE("a window without motion keeps the previous K and recovers x_r, and bad windows are refused") {
  const Piece truth{Eigen::Vector3d(100, 200, 300).asDiagonal(), {0.1, 0.0, 0.05}};
  Eigen::MatrixXd x, f;
  Synthesise({truth}, 50, 0.0, x, f, 9);
  // Then 50 samples held still at 2 mm from x_r: the forces alone cannot give K.
  Eigen::MatrixXd x_all(100, 3), f_all(100, 3);
  x_all << x, Eigen::MatrixXd::Zero(50, 3).rowwise() + (truth.x_r + Eigen::Vector3d(0.002, 0, 0)).transpose();
  f_all << f, Eigen::MatrixXd::Zero(50, 3).rowwise() + (truth.k * Eigen::Vector3d(-0.002, 0, 0)).transpose();
  WindowedImpedanceOptions options;
  options.window_samples = 50;
  options.min_excitation = 1e-6;
  const std::vector<ImpedanceWindow> windows = EstimateWindowedImpedance(x_all, f_all, options);
  REQUIRE(windows.size() == 2);
  CHECK_FALSE(windows[0].degenerate);
  CHECK(windows[1].degenerate);
  CHECK(windows[1].stiffness == windows[0].stiffness);
  CHECK((windows[1].reference - truth.x_r).norm() < 1e-9);
  // A degenerate first window without a fallback is an error saying what to give.
  CHECK_THROWS_WITH(FitImpedanceWindow(x_all.bottomRows(50), f_all.bottomRows(50), options),
                    Contains("WindowedImpedance") && Contains("degenerate") &&
                        Contains("fallback_stiffness"));
  // A window shorter than the d + 1 = 4 parameters per force component.
  options.window_samples = 3;
  CHECK_THROWS_WITH(EstimateWindowedImpedance(x_all, f_all, options),
                    Contains("WindowedImpedance") && Contains("shorter") && Contains("4"));
  CHECK_THROWS_WITH(FitImpedanceWindow(x_all.topRows(3), f_all.topRows(3), options),
                    Contains("window") && Contains("at least 4"));
}

TEST_CASE("with velocities, windowed estimation recovers K, D and x_r of eq 11 (x_r' = mean x')") {
  // f = K (x_r - x) + D (x_r' - x') + noise; x' scattered about the true x_r' = (0.02, 0, -0.01)
  // m/s, so that its window mean estimates x_r' (the assumption that resolves c = K x_r + D x_r').
  const Eigen::Matrix3d k = Eigen::Vector3d(150, 250, 400).asDiagonal();
  Eigen::Matrix3d damping;
  damping << 8, 1, 0, 1, 5, 0.5, 0, 0.5, 3;
  const Eigen::Vector3d x_r(0.1, 0.0, 0.05), v_r(0.02, 0.0, -0.01);
  std::mt19937_64 rng(10);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 400;
  Eigen::MatrixXd x(n, 3), v(n, 3), f(n, 3);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d xi = x_r + 0.005 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector3d vi = v_r + 0.05 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    x.row(i) = xi.transpose();
    v.row(i) = vi.transpose();
    f.row(i) = (k * (x_r - xi) + damping * (v_r - vi) +
                0.01 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng))).transpose();
  }
  WindowedImpedanceOptions options;
  options.window_samples = 200;
  const std::vector<ImpedanceWindow> windows = EstimateWindowedImpedance(x, v, f, options);
  REQUIRE(windows.size() == 2);
  for (const ImpedanceWindow& w : windows) {
    // Standard errors: K ~ 0.01 / (0.005 sqrt 200) = 0.14 N/m, D ~ 0.01 / (0.05 sqrt 200) =
    // 0.014 N s/m.
    CHECK((w.stiffness - k).cwiseAbs().maxCoeff() < 1.0);
    CHECK((w.damping - damping).cwiseAbs().maxCoeff() < 0.1);
    // Only c = K x_r + D x_r' is determined; with x_r' taken as the window's mean velocity m, the
    // x_r that gives the true c is x_r + K^-1 D (x_r' - m) (here ~0.2 mm from x_r, since m misses
    // x_r' by 0.05 / sqrt 200 m/s per axis); the estimate must be that, up to the force noise
    // (0.01 / sqrt 200 / 150 = 5 um).
    const Eigen::Vector3d m = v.middleRows(w.first_sample, 200).colwise().mean().transpose();
    const Eigen::Vector3d consistent = x_r + k.inverse() * damping * (v_r - m);
    CHECK((w.reference - consistent).norm() < 3e-5);
    CHECK((w.reference - x_r).norm() < 1e-3);
    CHECK((w.reference_velocity - v_r).norm() < 0.015);
  }
  // 2d + 1 = 7 unknowns per force component with damping: a window of 6 is refused.
  options.window_samples = 6;
  CHECK_THROWS_WITH(EstimateWindowedImpedance(x, v, f, options),
                    Contains("shorter") && Contains("7 parameters") && Contains("row of D"));
}

TEST_CASE("forces that imply an indefinite K give the best PSD K, or a flag if PSD is not required") {
  // f = K (x_r - x) with K = diag(100, -50): a negative stiffness along y (an unstable push).
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal(0.0, 0.01);
  Eigen::MatrixXd x(30, 2), f(30, 2);
  for (int i = 0; i < 30; ++i) {
    x.row(i) << normal(rng), normal(rng);
    f.row(i) << -100.0 * x(i, 0), 50.0 * x(i, 1);
  }
  WindowedImpedanceOptions options;
  options.window_samples = 30;
  // Paper 002: K must be positive semidefinite. The least-squares PSD K keeps 100 N/m along x
  // and can do no better than about 0 along y.
  const ImpedanceWindow psd = FitImpedanceWindow(x, f, options);
  CHECK(psd.positive_semidefinite);
  CHECK(psd.constrained);
  CHECK(psd.stiffness(0, 0) == Approx(100.0).epsilon(0.01));
  CHECK(std::abs(psd.stiffness(1, 1)) < 1.0);
  // At least as good as the feasible diag(100, 0) with x_r = 0 (the truth's PSD part).
  const Eigen::MatrixXd k_feasible = Eigen::Vector2d(100.0, 0.0).asDiagonal();
  CHECK(Objective(x, f, psd.stiffness, psd.reference) <= Objective(x, f, k_feasible, Eigen::Vector2d::Zero()));
  // Without the requirement the unconstrained K comes back, flagged.
  options.require_positive_semidefinite = false;
  const ImpedanceWindow free = FitImpedanceWindow(x, f, options);
  CHECK(free.stiffness(1, 1) == Approx(-50.0).epsilon(1e-9));
  CHECK_FALSE(free.positive_semidefinite);
}

TEST_CASE("a constant or rising force on a moving x puts x_r at dx_lim, K = sum(f u) / sum(u^2)") {
  // f does not change with x (a steady turn against a constant resistance), or rises with it:
  // the unbounded fit is K = 0 with x_r at infinity, or a negative K (not PSD). Under |x_r - x(i)|
  // <= dx_lim the residual sum f^2 - (sum f u)^2 / sum u^2 (u_i = x_r - x(i), K optimal for x_r)
  // falls as x_r moves away, so x_r sits at the nearest sample + dx_lim, and K is that closed form.
  // The linear K is ~0 or negative, near the stationary point of K = L L^T (L = 0).
  const int n = 20;
  const double dx_lim = 1.0, force = 0.005;
  Eigen::MatrixXd x(n, 1), f(n, 1);
  // Constant but for 1e-6 of ripple; or rising with x by 30 % over the window (an indefinite
  // linear K: from x_r at the mean, SLSQP was drawn down to K = 0).
  const double rise = GENERATE(0.0, 0.3);
  INFO("rise " << rise);
  for (int i = 0; i < n; ++i) {
    x(i, 0) = 2.0 + 0.015 * i;
    f(i, 0) = force * (1 + 1e-6 * ((i * 7) % 5 - 2) + rise * i / (n - 1));
  }
  WindowedImpedanceOptions options;
  options.window_samples = n;
  options.stiffness_limit = 5.0;
  options.reference_distance_limit = dx_lim;
  const ImpedanceWindow w = FitImpedanceWindow(x, f, options);
  CHECK(w.constrained);
  CHECK(w.reference[0] == Approx(x(0, 0) + dx_lim).epsilon(1e-6));
  double fu = 0, uu = 0;
  for (int i = 0; i < n; ++i) {
    const double u = x(0, 0) + dx_lim - x(i, 0);
    fu += f(i, 0) * u;
    uu += u * u;
  }
  CHECK(w.stiffness(0, 0) == Approx(fu / uu).epsilon(1e-6));
}
