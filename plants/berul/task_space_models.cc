#include "plants/berul/task_space_models.h"

#include <cmath>
#include <string>

namespace handsim {
namespace {

[[noreturn]] void Fail(const char* who, const std::string& what) {
  throw DiagramError(std::string(who) + ": " + what);
}

// r = |e| with e = p - c: r' = u . p' and r'' = u . p'' + (|p'|^2 - (u . p')^2) / r, u = e / r.
// The part without q'' is (dJ/dt) qd.
// Fixed-size (2 or 3) vectors: no dynamic-size bookkeeping.
template <int N>
double RadiusJacobianDotTimesRate(const Eigen::Matrix<double, N, 1>& u, double r,
                                  const Eigen::Matrix<double, N, 1>& tip_dot,
                                  const Eigen::Matrix<double, N, 1>& tip_velocity_product) {
  const double radial_speed = u.dot(tip_dot);
  return u.dot(tip_velocity_product) + (tip_dot.squaredNorm() - radial_speed * radial_speed) / r;
}

}  // namespace

FingerTaskSpaceModel::FingerTaskSpaceModel(const BerulFingerParameters& p) {
  constexpr const char* kWho = "FingerTaskSpaceModel";
  const int n = static_cast<int>(p.link_lengths.size());
  if (n < 1 || n > berul::kMaxLinks)
    Fail(kWho, "link_lengths must have 1 to " + std::to_string(berul::kMaxLinks) +
                   " entries, got " + std::to_string(n));
  if (p.coupling.rows() != n || p.coupling.cols() < 1 || p.coupling.cols() > n)
    Fail(kWho, "coupling must be n_links x n_dof with 1 <= n_dof <= n_links (" + std::to_string(n) +
                   " rows), got " + std::to_string(p.coupling.rows()) + " x " +
                   std::to_string(p.coupling.cols()));
  if (p.coupling.fullPivLu().rank() < p.coupling.cols())
    Fail(kWho, "coupling must have full column rank");
  if (p.link_angle_offset.size() != 0 && p.link_angle_offset.size() != n)
    Fail(kWho, "link_angle_offset must have one entry per link (" + std::to_string(n) + ")");
  chain_.lengths = p.link_lengths;
  chain_.masses = p.link_masses;
  chain_.gravity = berul::GravityVector(p.gravity, p.gravity_angle);
  berul::CheckChain(chain_, kWho);
  coupling_ = p.coupling;
  offset_ = p.link_angle_offset.size() == 0 ? berul::JointVector(berul::JointVector::Zero(n))
                                            : berul::JointVector(p.link_angle_offset);
  center_ = p.object_center;
  num_dofs_ = static_cast<int>(p.coupling.cols());
  if (p.actuator_inertia.size() != 0 && p.actuator_inertia.size() != num_dofs_)
    Fail(kWho, "actuator_inertia must have one entry per dof (" + std::to_string(num_dofs_) + ")");
  actuator_inertia_ = p.actuator_inertia.size() == 0
                          ? berul::JointVector(berul::JointVector::Zero(num_dofs_))
                          : berul::JointVector(p.actuator_inertia);
}

void FingerTaskSpaceModel::Compute(const DofVector& q, const DofVector& qd,
                                   TaskSpaceTerms* terms) const {
  const int d = num_dofs_;
  // Dynamics, tip and its rates from one sin/cos per link.
  const berul::CoupledChainState s = berul::EvaluateCoupledChain(
      berul::ViewOf(chain_, coupling_, offset_), chain_.gravity, q.data(), qd.data(), true);
  terms->mass = s.mass.topLeftCorner(d, d);
  terms->mass.diagonal() += actuator_inertia_;
  terms->coriolis = s.coriolis.head(d);
  terms->gravity = s.gravity.head(d);
  const Eigen::Vector2d e = s.tip - center_;
  terms->r = e.norm();
  if (!(terms->r > 0)) {  // at the axis r has no direction
    terms->jacobian = DofVector::Zero(d);
    terms->jacobian_dot_qd = 0;
    return;
  }
  const Eigen::Vector2d u = e / terms->r;
  // dr/dtheta = (d tip / dtheta)^T u.
  terms->jacobian.resize(d);
  for (int c = 0; c < d; ++c) terms->jacobian[c] = s.tip_jacobian.col(c).dot(u);
  terms->jacobian_dot_qd =
      RadiusJacobianDotTimesRate(u, terms->r, s.tip_velocity, s.tip_velocity_product);
}

ThumbTaskSpaceModel::ThumbTaskSpaceModel(const BerulThumbParameters& p) {
  constexpr const char* kWho = "ThumbTaskSpaceModel";
  const int n = static_cast<int>(p.link_lengths.size());
  if (n < 1 || n > berul::kMaxLinks)
    Fail(kWho, "link_lengths must have 1 to " + std::to_string(berul::kMaxLinks) +
                   " entries, got " + std::to_string(n));
  if (p.coupling.size() != n)
    Fail(kWho, "coupling must have one entry per link (" + std::to_string(n) + ")");
  if (p.link_angle_offset.size() != 0 && p.link_angle_offset.size() != n)
    Fail(kWho, "link_angle_offset must have one entry per link (" + std::to_string(n) + ")");
  if (!(p.abduction_inertia > 0)) Fail(kWho, "abduction_inertia must be > 0 kg*m^2");
  model_.chain.lengths = p.link_lengths;
  model_.chain.masses = p.link_masses;
  berul::CheckChain(model_.chain, kWho);
  model_.coupling = p.coupling;
  model_.offset = p.link_angle_offset.size() == 0 ? berul::JointVector(berul::JointVector::Zero(n))
                                                  : berul::JointVector(p.link_angle_offset);
  model_.gravity = p.gravity;
  model_.abduction_inertia = p.abduction_inertia;
  center_ = p.object_center;
  actuator_inertia_ = p.actuator_inertia;
}

void ThumbTaskSpaceModel::Compute(const DofVector& q, const DofVector& qd,
                                  TaskSpaceTerms* terms) const {
  const Eigen::Vector2d theta(q[0], q[1]), theta_dot(qd[0], qd[1]);
  // Dynamics and tip kinematics from one sin/cos per link (and one of psi).
  const berul::ThumbState s = berul::EvaluateThumb(berul::ViewOf(model_), theta, theta_dot, true);
  const berul::ThumbDynamics& dyn = s.dynamics;
  terms->mass = dyn.mass;
  terms->mass.diagonal() += actuator_inertia_;
  terms->coriolis = dyn.coriolis;
  terms->gravity = dyn.gravity;
  const Eigen::Vector3d e = s.tip - center_;
  terms->r = e.norm();
  if (!(terms->r > 0)) {
    terms->jacobian = DofVector::Zero(2);
    terms->jacobian_dot_qd = 0;
    return;
  }
  const Eigen::Vector3d u = e / terms->r;
  terms->jacobian = s.tip_jacobian.transpose() * u;

  // The tip is the chain-plane point (x, y) turned by psi about x: P = (x, y cos psi, y sin psi).
  // Its velocity-product acceleration (theta'' = 0), with (x'', y'')_0 = a of the planar chain,
  // a = (d^2 p / dtheta_0^2) theta_0'^2:
  //   P''_0 = (a_x, a_y c - 2 y' s psi' - y c psi'^2, a_y s + 2 y' c psi' - y s psi'^2).
  const double theta0_dot = theta_dot[0], psi_dot = theta_dot[1];
  const Eigen::Vector2d a = (theta0_dot * theta0_dot) * s.planar_tip_curvature;
  const double c = s.cos_psi, sn = s.sin_psi;
  const double y = s.planar_tip.y(), y_dot = s.planar_tip_tangent.y() * theta0_dot;
  const Eigen::Vector3d velocity_product(
      a.x(), a.y() * c - 2 * y_dot * sn * psi_dot - y * c * psi_dot * psi_dot,
      a.y() * sn + 2 * y_dot * c * psi_dot - y * sn * psi_dot * psi_dot);
  const Eigen::Vector3d tip_dot = s.tip_jacobian * theta_dot;
  terms->jacobian_dot_qd = RadiusJacobianDotTimesRate(u, terms->r, tip_dot, velocity_product);
}

// ---- Settings for the factory fingers ----
//
// ISMC (see IsmcSettings): K_s = 8, K_i = 18 (case 3 of the paper), G_f = 0.5 m/(N s^2) (a
// 0.1 N contact moves r_r by G_f f / K_i = 2.8 mm). Gamma_0 must exceed the task force the model
// does not explain (eq 26); for these fingers, with the default friction and a 30 % mass error,
// that is 0.15-0.3 N (stiction / |J| ~ 0.07-0.3 N, 30 % of G_bar ~ 0.1 N; measured eq 26
// bounds: ring 0.25 N worst case, index 0.15 N along a closing motion) plus a contact force of
// ~0.1 N, so Gamma_0 = 0.6 N. delta then follows from the 1 kHz sampling: the boundary-layer rate
// Gamma_0 / (M_bar delta) times T must stay below ~1 (2 is the stability limit), i.e.
// delta >= Gamma_0 T / M_bar_min over the working range. Measured M_bar: ring 0.038-0.1 kg on
// its closing branch (theta 0-0.3 rad), index 0.02-0.04 kg where its posture keeps it (0.007 kg
// only with the proximal joint near 0), thumb 0.07-0.15 kg.

IsmcSettings IndexFingerIsmcSettings() {
  IsmcSettings s;
  s.Gamma_0 = 0.6;
  s.delta = 0.02;  // lambda T = 1 at M_bar = 0.03 kg, 1.5 at 0.02 kg
  return s;
}

IsmcSettings RingFingerIsmcSettings() {
  IsmcSettings s;
  s.Gamma_0 = 0.6;
  s.delta = 0.015;  // lambda T <= 1.05 for M_bar >= 0.038 kg
  return s;
}

IsmcSettings ThumbIsmcSettings() {
  IsmcSettings s;
  s.Gamma_0 = 0.6;
  s.delta = 0.01;  // lambda T <= 0.85 for M_bar >= 0.07 kg
  return s;
}

// Posture: the paper's K_dp = 2 N m s/rad and K_SL = 16 1/s^2 belong to its hand (motors behind
// lead screws). On these rigid fingers (joint inertias 1e-6-1e-4 kg m^2) K_dp = 2 makes the 1 kHz
// loop diverge (K_dp T / M_null >> 2; it is unstable from about 1e-2 here), and K_SL = 16 cannot
// hold the null space against gravity (eq 29 needs K_SL above |B M^-1 G|, up to ~300 1/s^2 in the
// index finger's working range, ~260 for the thumb; with K_SL = 100-300 the index finger sags to
// U ~ 2). Chosen: K_dp = 5e-4 N m s/rad (20x below the limit), K_SL = 2000 1/s^2, and
// delta_SL = K_SL T = 2 rad/s so that the boundary-layer rate K_SL / delta_SL is 1 / T. K_v = 4
// and the index finger's cost (w = 3, 3 1/rad^2, phi = 0.45, 1.5 rad) are the paper's. (These
// hold for the fingers without actuator inertia; the paper-003 loops add a reflected 5e-4
// kg*m^2, which lowers |B M^-1 G| and the sampling limit of K_dp alike, and set their own K_dp
// and K_SL: diagrams/paper003/berul_finger_loop.cc.)

namespace {
// The chosen gains above, shared by the index finger and the thumb.
PostureSettings ChosenPostureGains() {
  PostureSettings s;
  s.K_dp = 5e-4;
  s.K_SL = 2000;
  s.K_v = 4;
  s.delta_SL = 2.0;
  return s;
}
}  // namespace

PostureSettings IndexFingerPostureSettings() {
  PostureSettings s = ChosenPostureGains();
  s.weights = Eigen::Vector2d(3, 3);
  s.nominal = Eigen::Vector2d(0.45, 1.5);
  return s;
}

// The paper's thumb weights (2, 2); its nominal (-2.5, 1.5) rad is in its own joint convention
// (Fig 3, not given), so phi is chosen for this thumb: push-rod 0.4 rad, abduction 0.6 rad, which
// turns the chain plane towards the default object centre (atan2(0.02, 0.03) = 0.59 rad). Read in
// this thumb's (push-rod, abduction) the paper's phi bends the push-rod 2.5 rad backwards; in
// case 2 it keeps U near 17 (study berul_case2_paper_gains).
PostureSettings ThumbPostureSettings() {
  PostureSettings s = ChosenPostureGains();
  s.weights = Eigen::Vector2d(2, 2);
  s.nominal = Eigen::Vector2d(0.4, 0.6);
  return s;
}

}  // namespace handsim
