#include "plants/berul/task_space_models.h"

#include <cmath>
#include <string>

namespace handsim {
namespace {

[[noreturn]] void Fail(const char* who, const std::string& what) {
  throw DiagramError(std::string(who) + ": " + what);
}

// The velocity-product part of a planar chain's tip acceleration, p'' = J_p q'' + a:
// p = sum_j l_j u(phi_j) gives a = -sum_j l_j u(phi_j) phi_j'^2 (phi_j the absolute link angles).
Eigen::Vector2d TipVelocityProductAcceleration(const berul::PlanarChain& chain,
                                               const berul::JointVector& links,
                                               const berul::JointVector& links_dot) {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  double phi = 0, phi_dot = 0;
  for (int j = 0; j < chain.num_links(); ++j) {
    phi += links[j];
    phi_dot += links_dot[j];
    a -= chain.lengths[j] * phi_dot * phi_dot * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  }
  return a;
}

// r = |e| with e = p - c: r' = u . p' and r'' = u . p'' + (|p'|^2 - (u . p')^2) / r, u = e / r.
// The part without q'' is (dJ/dt) qd.
double RadiusJacobianDotTimesRate(const Eigen::Ref<const Eigen::VectorXd>& u, double r,
                                  const Eigen::Ref<const Eigen::VectorXd>& tip_dot,
                                  const Eigen::Ref<const Eigen::VectorXd>& tip_velocity_product) {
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
  const berul::ReducedDynamics dyn = berul::ReduceDynamics(chain_, coupling_, offset_, q, qd);
  terms->mass = dyn.mass;
  terms->mass.diagonal() += actuator_inertia_;
  terms->coriolis = dyn.coriolis;
  terms->gravity = dyn.gravity;
  const berul::JointVector links = offset_ + coupling_ * q;
  const berul::JointVector links_dot = coupling_ * qd;
  const berul::PlanarFingertip fingertip = berul::Fingertip(chain_, links);
  const Eigen::Vector2d& tip = fingertip.position;
  const berul::PlanarJacobian& tip_jacobian = fingertip.jacobian;
  const Eigen::Vector2d e = tip - center_;
  terms->r = e.norm();
  if (!(terms->r > 0)) {  // at the axis r has no direction
    terms->jacobian = DofVector::Zero(num_dofs_);
    terms->jacobian_dot_qd = 0;
    return;
  }
  const Eigen::Vector2d u = e / terms->r;
  // dr/dtheta = C^T dr/dq.
  terms->jacobian = coupling_.transpose() * (tip_jacobian.transpose() * u);
  const Eigen::Vector2d tip_dot = tip_jacobian * links_dot;
  terms->jacobian_dot_qd = RadiusJacobianDotTimesRate(
      u, terms->r, tip_dot, TipVelocityProductAcceleration(chain_, links, links_dot));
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
  const berul::ThumbDynamics dyn = berul::ComputeThumbDynamics(model_, theta, theta_dot);
  terms->mass = dyn.mass;
  terms->mass.diagonal() += actuator_inertia_;
  terms->coriolis = dyn.coriolis;
  terms->gravity = dyn.gravity;
  const berul::ThumbTip thumb_tip = berul::ThumbTipKinematics(model_, theta);
  const Eigen::Vector3d& tip = thumb_tip.position;
  const berul::SpatialJacobian& tip_jacobian = thumb_tip.jacobian;
  const Eigen::Vector3d e = tip - center_;
  terms->r = e.norm();
  if (!(terms->r > 0)) {
    terms->jacobian = DofVector::Zero(2);
    terms->jacobian_dot_qd = 0;
    return;
  }
  const Eigen::Vector3d u = e / terms->r;
  terms->jacobian = tip_jacobian.transpose() * u;

  // The tip is the chain-plane point (x, y) turned by psi about x: P = (x, y cos psi, y sin psi).
  // Its velocity-product acceleration (theta'' = 0), with (x'', y'')_0 = a of the planar chain:
  //   P''_0 = (a_x, a_y c - 2 y' s psi' - y c psi'^2, a_y s + 2 y' c psi' - y s psi'^2).
  const berul::JointVector links = model_.offset + model_.coupling * theta[0];
  const berul::JointVector links_dot = model_.coupling * theta_dot[0];
  const berul::PlanarFingertip& planar = thumb_tip.planar;
  const Eigen::Vector2d& planar_tip = planar.position;
  const Eigen::Vector2d planar_tip_dot = planar.jacobian * links_dot;
  const Eigen::Vector2d a = TipVelocityProductAcceleration(model_.chain, links, links_dot);
  const double c = std::cos(theta[1]), s = std::sin(theta[1]), psi_dot = theta_dot[1];
  const double y = planar_tip.y(), y_dot = planar_tip_dot.y();
  const Eigen::Vector3d velocity_product(
      a.x(), a.y() * c - 2 * y_dot * s * psi_dot - y * c * psi_dot * psi_dot,
      a.y() * s + 2 * y_dot * c * psi_dot - y * s * psi_dot * psi_dot);
  const Eigen::Vector3d tip_dot = tip_jacobian * theta_dot;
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
// and the index finger's cost (w = 3, 3 1/rad^2, phi = 0.45, 1.5 rad) are the paper's.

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
// turns the chain plane towards the default object centre (atan2(0.02, 0.03) = 0.59 rad).
PostureSettings ThumbPostureSettings() {
  PostureSettings s = ChosenPostureGains();
  s.weights = Eigen::Vector2d(2, 2);
  s.nominal = Eigen::Vector2d(0.4, 0.6);
  return s;
}

}  // namespace handsim
