// Rigid-body model of a planar serial-chain finger (the BERUL hand's index and ring fingers, paper
// 003 eq 1-2): mass matrix, Coriolis/centrifugal matrix, gravity, fingertip kinematics, the radial
// task coordinate r and a smooth friction/stiction law. Plain functions, used by the BerulFinger
// block and by controllers that need model estimates.
//
// Conventions: joint i (0-based) turns link i relative to link i-1; the absolute angle of link i is
// phi_i = q_0 + ... + q_i, measured counter-clockwise from the base x axis. Each link is a uniform
// rod of length l_i and mass m_i (centre of mass at mid-length, inertia m_i l_i^2 / 12 about it).
// All fixed-size-capacity Eigen types, so nothing here allocates heap memory.
#pragma once

#include <Eigen/Dense>
#include <array>

namespace handsim::berul {

/// The most links a chain may have (the BERUL thumb has four).
inline constexpr int kMaxLinks = 4;

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxLinks, 1>;
using JointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxLinks, kMaxLinks>;
/// d(point in the plane)/dq: 2 x n.
using PlanarJacobian = Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxLinks>;
/// d(point in space)/dq: 3 x n.
using SpatialJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxLinks>;
/// Link angles from generalised coordinates, q = offset + C theta: n_links x n_dof.
using CouplingMatrix = JointMatrix;

struct PlanarChain {
  JointVector lengths;                  ///< l_i [m], > 0
  JointVector masses;                   ///< m_i [kg], > 0
  Eigen::Vector2d gravity{0.0, -9.81};  ///< gravitational acceleration in the base frame [m/s^2]

  int num_links() const { return static_cast<int>(lengths.size()); }
};

/// The gravitational acceleration of magnitude `g` [m/s^2] pointing at `angle` [rad] from the
/// base x axis (the in-plane component of gravity: the hand may be tilted).
Eigen::Vector2d GravityVector(double g, double angle);

/// Throws DiagramError (naming `who`) unless 1 <= n <= kMaxLinks, sizes agree and l, m > 0.
void CheckChain(const PlanarChain& chain, const char* who);

/// Centre of mass of link `i` and its Jacobian d(p_ci)/dq (2 x n).
Eigen::Vector2d LinkCenter(const PlanarChain& chain, const JointVector& q, int i);
PlanarJacobian LinkCenterJacobian(const PlanarChain& chain, const JointVector& q, int i);

/// M(q) = sum_i m_i Jv_i^T Jv_i + I_i Jw_i^T Jw_i.
JointMatrix MassMatrix(const PlanarChain& chain, const JointVector& q);
/// dM/dq_s, analytic (from the derivative of each link Jacobian).
JointMatrix MassMatrixDerivative(const PlanarChain& chain, const JointVector& q, int s);
/// V(q, qd) with V_kj = sum_s Gamma_kjs qd_s, Gamma the Christoffel symbols of the first kind of
/// M; V(q, qd) qd is the Coriolis/centrifugal torque of eq 1 and M_dot - 2 V is skew.
JointMatrix CoriolisMatrix(const PlanarChain& chain, const JointVector& q, const JointVector& qd);
/// G(q) = dU/dq, U = -sum_i m_i g . p_ci.
JointVector GravityTorque(const PlanarChain& chain, const JointVector& q);
double PotentialEnergy(const PlanarChain& chain, const JointVector& q);
double KineticEnergy(const PlanarChain& chain, const JointVector& q, const JointVector& qd);

/// The end of the last link, and its Jacobian (2 x n).
Eigen::Vector2d FingertipPosition(const PlanarChain& chain, const JointVector& q);
PlanarJacobian FingertipJacobian(const PlanarChain& chain, const JointVector& q);
/// Both at once, from one sin/cos per link (what a task coordinate needs).
struct PlanarFingertip {
  Eigen::Vector2d position;
  PlanarJacobian jacobian;
};
PlanarFingertip Fingertip(const PlanarChain& chain, const JointVector& q);

/// The radial task coordinate of eq 2 and its row Jacobian J = dr/dq (stored as a column).
struct TaskRadius {
  double r = 0;
  JointVector jacobian;
};
/// Cylindrical frame (index, middle, ring, small finger): the cylinder axis passes through the
/// object centre `center` perpendicular to the finger plane, so r is the planar distance
/// |p - center|. At r = 0 the direction is undefined; J is then set to zero.
TaskRadius CylindricalRadius(const Eigen::Vector2d& tip, const PlanarJacobian& tip_jacobian,
                             const Eigen::Vector2d& center);
/// Spherical frame (thumb): r = |p - center| in 3D.
TaskRadius SphericalRadius(const Eigen::Vector3d& tip, const SpatialJacobian& tip_jacobian,
                           const Eigen::Vector3d& center);

/// Viscous + Coulomb + stiction (Stribeck) friction, smoothed so that it is a smooth odd function
/// of the speed and the ODE stays well posed at zero speed:
///   D(v) = b v + (Fc + (Fs - Fc) exp(-(v / vs)^2)) tanh(v / eps).
/// For |v| >> eps it tends to b v + sign(v) Fc; its peak, about Fs, lies near a few eps.
struct FrictionParameters {
  double viscous = 0;                ///< b [N*m*s/rad], >= 0
  double coulomb = 0;                ///< Fc [N*m], >= 0
  double stiction = 0;               ///< Fs [N*m], >= Fc
  double stribeck_velocity = 0.1;    ///< vs [rad/s], > 0
  double smoothing_velocity = 0.01;  ///< eps [rad/s], > 0; << vs for a pronounced peak
};
double FrictionTorque(const FrictionParameters& p, double velocity);

/// Dynamics of a finger whose n_dof generalised coordinates theta set the link angles through a
/// linear coupling q = offset + C theta (the push-rod: a one-motor finger has C = c, n_links x 1;
/// independent joints have C = I). Reduced by virtual work: M_red = C^T M C,
/// bias_red = C^T (V(q, qd) qd + G(q)) with qd = C theta_dot.
struct ReducedDynamics {
  JointMatrix mass;      ///< M_red [kg*m^2 per (rad/theta)^2]
  JointVector coriolis;  ///< C^T V(q, qd) qd
  JointVector gravity;   ///< C^T G(q)
};
ReducedDynamics ReduceDynamics(const PlanarChain& chain, const CouplingMatrix& coupling,
                               const JointVector& offset, const JointVector& theta,
                               const JointVector& theta_dot);

/// A chain whose link angles follow num_dofs coordinates theta linearly, q = offset + C theta, read
/// in place from wherever its numbers live (a Context's parameters, a model's members): the
/// per-state evaluation below then copies no parameter vector. The pointers must outlive the view.
struct CoupledChainView {
  int num_links = 0;
  int num_dofs = 0;
  const double* lengths = nullptr;   ///< l_i [m], num_links
  const double* masses = nullptr;    ///< m_i [kg], num_links (only read for the dynamics)
  const double* coupling = nullptr;  ///< C [1], num_links x num_dofs, column-major
  const double* offset = nullptr;    ///< link angles at theta = 0 [rad], num_links; null: zero
};
/// The view of a PlanarChain with a coupling and offset (C column-major, num_links rows).
CoupledChainView ViewOf(const PlanarChain& chain, const CouplingMatrix& coupling,
                        const JointVector& offset);

/// One coupled chain at one state, from one sin/cos per link: the tip kinematics and (optionally)
/// the reduced dynamics of ReduceDynamics. Fixed-size storage; only the leading num_dofs entries
/// (columns, rows) are meaningful.
struct CoupledChainState {
  int num_dofs = 0;
  Eigen::Vector2d tip = Eigen::Vector2d::Zero();  ///< fingertip [m]
  /// d tip / d theta, 2 x num_dofs.
  Eigen::Matrix<double, 2, kMaxLinks> tip_jacobian = Eigen::Matrix<double, 2, kMaxLinks>::Zero();
  Eigen::Vector2d tip_velocity = Eigen::Vector2d::Zero();  ///< d tip / dt (0 without theta_dot)
  /// The velocity-product part of the tip acceleration (tip'' at theta'' = 0):
  /// -sum_j l_j phi_j'^2 u_j (0 without theta_dot).
  Eigen::Vector2d tip_velocity_product = Eigen::Vector2d::Zero();
  /// C^T M C (with dynamics).
  Eigen::Matrix<double, kMaxLinks, kMaxLinks> mass =
      Eigen::Matrix<double, kMaxLinks, kMaxLinks>::Zero();
  /// C^T V(q, qd) qd (with dynamics).
  Eigen::Matrix<double, kMaxLinks, 1> coriolis = Eigen::Matrix<double, kMaxLinks, 1>::Zero();
  /// C^T G(q) (with dynamics).
  Eigen::Matrix<double, kMaxLinks, 1> gravity = Eigen::Matrix<double, kMaxLinks, 1>::Zero();
};
/// `theta` has num_dofs entries; `theta_dot` too, or is null (rates taken as zero). The dynamics
/// (mass, coriolis, gravity; they need the masses) are computed only if `with_dynamics`.
/// Built link by link on the centres' Jacobians along theta, T_ic = d p_ci / d theta_c:
/// M_cd = sum_i m_i T_ic . T_id + I_i Phi_ic Phi_id (Phi_ic = d phi_i / d theta_c), bias and
/// gravity as in ReduceDynamics; O(n_links n_dof^2).
CoupledChainState EvaluateCoupledChain(const CoupledChainView& chain,
                                       const Eigen::Vector2d& gravity, const double* theta,
                                       const double* theta_dot, bool with_dynamics);
/// The same into `out` (for a cache that holds one; without dynamics those fields are left as
/// they were).
void EvaluateCoupledChain(const CoupledChainView& chain, const Eigen::Vector2d& gravity,
                          const double* theta, const double* theta_dot, bool with_dynamics,
                          CoupledChainState* out);
/// The cylindrical r = |tip - center| of an evaluated chain and dr/dtheta (num_dofs); J = 0 at
/// r = 0 (as CylindricalRadius).
TaskRadius CylindricalRadius(const CoupledChainState& state, const Eigen::Vector2d& center);

/// The centre of one link while the chain moves along a coupled path q(s) = q + coupling s (one
/// push-rod coordinate s, at s = 0): what a single-actuator chain's dynamics need, from one
/// sin/cos per link.
struct CoupledLinkMotion {
  Eigen::Vector2d position;   ///< p_i [m]
  Eigen::Vector2d tangent;    ///< dp_i/ds [m per unit of s]
  Eigen::Vector2d curvature;  ///< d^2 p_i/ds^2
  Eigen::Vector2d direction;  ///< (cos phi_i, sin phi_i)
  double angle = 0;           ///< absolute link angle phi_i [rad]
  double angle_rate = 0;      ///< dphi_i/ds
};
/// Every link of `chain` (entries past num_links() are zero).
std::array<CoupledLinkMotion, kMaxLinks> CoupledChainMotion(const PlanarChain& chain,
                                                            const JointVector& q,
                                                            const JointVector& coupling);

}  // namespace handsim::berul
