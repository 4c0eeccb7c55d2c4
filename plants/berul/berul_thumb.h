// BerulThumb: the BERUL hand's thumb (paper 003 section 2) -- two actuators: a push-rod that flexes
// a chain of links in one plane (palmar abduction, link angles q = offset + c theta_0) and a
// rotation psi = theta_1 of that plane about the base x axis (radial abduction). Its task
// coordinate r is spherical: the 3D distance of the tip from the object centre.
//
// Frames: the chain lies in the base x-y plane at psi = 0, x along the first link at q = 0; a point
// (x, y) of the chain is at (x, y cos psi, y sin psi). Links are thin uniform rods (inertia
// m l^2 / 12 about any axis across the rod, none along it). Kinetic energy, with p_i the link
// centres in the chain plane and phi_i the absolute link angles:
//   T = 1/2 sum_i m_i (|dp_i/dt|^2 + psi'^2 y_i^2) + 1/2 sum_i I_i (phi_i'^2 + psi'^2 sin^2 phi_i)
// which has no theta_0' psi' cross term, so M = diag(c^T M_planar c, sum m_i y_i^2 + I_i sin^2 phi
// + I_abduction).
#pragma once

#include "framework/leaf_system.h"
#include "plants/berul/finger_model.h"

namespace handsim {
namespace berul {

struct ThumbModel {
  PlanarChain chain;                     ///< link lengths and masses (its planar gravity is unused)
  JointVector coupling;                  ///< push-rod ratios d(link angle)/d(theta_0) [1], n_links
  JointVector offset;                    ///< link angles at theta_0 = 0 [rad], n_links
  Eigen::Vector3d gravity{0, 0, -9.81};  ///< gravitational acceleration, base frame [m/s^2]
  /// Inertia about the abduction axis of what turns with psi besides the links (base, rotor)
  /// [kg*m^2]; keeps M positive definite when the chain lies along the axis (thin rods).
  double abduction_inertia = 0;
};

struct ThumbDynamics {
  Eigen::Matrix2d mass;      ///< M(theta)
  Eigen::Vector2d coriolis;  ///< V(theta, theta') theta', from Christoffel symbols of M
  Eigen::Vector2d gravity;   ///< G(theta) = dU/dtheta
};

ThumbDynamics ComputeThumbDynamics(const ThumbModel& model, const Eigen::Vector2d& theta,
                                   const Eigen::Vector2d& theta_dot);
/// dM/dtheta_0 (M does not depend on psi).
Eigen::Matrix2d ThumbMassMatrixDerivative(const ThumbModel& model, const Eigen::Vector2d& theta);
double ThumbPotentialEnergy(const ThumbModel& model, const Eigen::Vector2d& theta);
double ThumbKineticEnergy(const ThumbModel& model, const Eigen::Vector2d& theta,
                          const Eigen::Vector2d& theta_dot);
/// Centre of link i in 3D.
Eigen::Vector3d ThumbLinkCenter(const ThumbModel& model, const Eigen::Vector2d& theta, int i);
Eigen::Vector3d ThumbTipPosition(const ThumbModel& model, const Eigen::Vector2d& theta);
SpatialJacobian ThumbTipJacobian(const ThumbModel& model, const Eigen::Vector2d& theta);
/// Both at once, from one sin/cos per link.
struct ThumbTip {
  Eigen::Vector3d position;
  SpatialJacobian jacobian;
  PlanarFingertip planar;  ///< the tip in the chain plane, before the turn by psi
};
ThumbTip ThumbTipKinematics(const ThumbModel& model, const Eigen::Vector2d& theta);

/// The thumb read in place (no parameter copies): its chain with num_dofs = 1 (the push-rod).
struct ThumbView {
  CoupledChainView chain;
  Eigen::Vector3d gravity{0, 0, -9.81};  ///< [m/s^2], base frame
  double abduction_inertia = 0;          ///< [kg*m^2]
};
/// The view of a model (pointers into it: it must outlive the view).
ThumbView ViewOf(const ThumbModel& model);

/// The thumb at one state, from one sin/cos per link and one of psi: the tip kinematics and
/// (optionally) the dynamics of ComputeThumbDynamics.
struct ThumbState {
  double cos_psi = 1, sin_psi = 0;
  /// The tip in the chain plane (before the turn by psi) [m], its d/dtheta_0 and d^2/dtheta_0^2.
  Eigen::Vector2d planar_tip = Eigen::Vector2d::Zero();
  Eigen::Vector2d planar_tip_tangent = Eigen::Vector2d::Zero();
  Eigen::Vector2d planar_tip_curvature = Eigen::Vector2d::Zero();
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  ///< in the base frame [m]
  Eigen::Matrix<double, 3, 2> tip_jacobian = Eigen::Matrix<double, 3, 2>::Zero();  ///< d tip/dtheta
  /// With dynamics only: M, V theta', G and d(M_00, M_11)/dtheta_0.
  ThumbDynamics dynamics{Eigen::Matrix2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  Eigen::Vector2d mass_derivative = Eigen::Vector2d::Zero();
};
ThumbState EvaluateThumb(const ThumbView& thumb, const Eigen::Vector2d& theta,
                         const Eigen::Vector2d& theta_dot, bool with_dynamics);
/// The same into `out` (without dynamics those fields are left as they were).
void EvaluateThumb(const ThumbView& thumb, const Eigen::Vector2d& theta,
                   const Eigen::Vector2d& theta_dot, bool with_dynamics, ThumbState* out);

}  // namespace berul

struct BerulThumbParameters {
  Vector link_lengths;                              ///< [m], one per link, > 0
  Vector link_masses;                               ///< [kg], one per link, > 0
  Vector coupling;                                  ///< push-rod ratios [1], one per link
  Vector link_angle_offset;                         ///< [rad], one per link (empty: zero)
  Eigen::Vector3d gravity{0, 0, -9.81};             ///< [m/s^2] in the thumb base frame
  Eigen::Vector3d object_center{0.04, 0.03, 0.02};  ///< centre of the spherical frame [m]
  Eigen::Vector2d viscous{0, 0};                    ///< b [N*m*s/rad] for (theta_0, psi)
  Eigen::Vector2d coulomb{0, 0};                    ///< Fc [N*m]
  Eigen::Vector2d stiction{0, 0};                   ///< Fs [N*m], >= Fc
  double stribeck_velocity = 0.1;                   ///< vs [rad/s], > 0
  double smoothing_velocity = 0.01;                 ///< eps [rad/s], > 0
  double abduction_inertia = 2e-6;  ///< base + rotor inertia about the abduction axis [kg*m^2]
  /// Reflected actuator inertia on (theta_0, psi) [kg*m^2], >= 0, added to M's diagonal.
  Eigen::Vector2d actuator_inertia{0, 0};
  Eigen::Vector2d theta0{0, 0};      ///< initial (theta_0, psi) [rad]
  Eigen::Vector2d theta_dot0{0, 0};  ///< initial rates [rad/s]
  /// Declare the input "contact_force": a force on the tip along +r (out of the object).
  bool contact_force_input = false;
};

class BerulThumb final : public LeafSystem {
 public:
  /// Input "torque" (2) [N*m] on (push-rod, abduction) and, with contact_force_input,
  /// "contact_force" (1) [N] along +r (adds J^T f, J = dr/dtheta). Outputs (state only) "q" (2)
  /// [rad], "qd" (2) [rad/s], "link_angles" (n_links) [rad], "fingertip" (3) [m],
  /// "task_coordinate" (4): r [m], then J = dr/dtheta (2) [m/rad], then r_dot = J theta' [m/s]
  /// (computed once per state and shared by the contact force's r, r_dot and the plant's J^T f),
  /// "r" (1) [m] and "r_dot" (1) [m/s] (slices of task_coordinate), and the abstract
  /// "rigid_body_terms" (berul::ThumbState): M, V theta', G and the tip kinematics from one
  /// sin/cos per link once per state, shared by the derivatives, task_coordinate and fingertip.
  /// Parameters: link_lengths [m], link_masses [kg], coupling [1], link_angle_offset [rad],
  /// gravity (3) [m/s^2], object_center (3) [m], viscous_friction [N*m*s/rad],
  /// coulomb_friction [N*m], stiction_friction [N*m], stribeck_velocity [rad/s],
  /// smoothing_velocity [rad/s], abduction_inertia [kg*m^2], actuator_inertia (2) [kg*m^2].
  explicit BerulThumb(const BerulThumbParameters& p);

  int num_links() const { return num_links_; }
  const InputPort& get_torque_input_port() const { return get_input_port("torque"); }
  const OutputPort& get_q_output_port() const { return get_output_port("q"); }
  const OutputPort& get_qd_output_port() const { return get_output_port("qd"); }
  const OutputPort& get_r_output_port() const { return get_output_port("r"); }
  const OutputPort& get_r_dot_output_port() const { return get_output_port("r_dot"); }
  /// The model as set in `context`.
  berul::ThumbModel GetModel(const Context& context) const;
  /// The same read in place from the context's parameters (valid while `context` lives).
  berul::ThumbView GetModelView(const Context& context) const;
  berul::FrictionParameters GetFriction(const Context& context, int dof) const;

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcQ(const Context& context, VectorView y) const;
  void CalcQd(const Context& context, VectorView y) const;
  void CalcLinkAngles(const Context& context, VectorView y) const;
  void CalcFingertip(const Context& context, VectorView y) const;
  berul::TaskRadius TaskCoordinate(const Context& context) const;
  void CalcTaskCoordinate(const Context& context, VectorView y) const;
  void CalcRigidBodyTerms(const Context& context, berul::ThumbState* terms) const;
  const berul::ThumbState& RigidBodyTerms(const Context& context) const;

  int num_links_;
  OutputPortIndex task_coordinate_port_, rigid_body_terms_port_;
  bool contact_force_input_;
  ParameterIndex lengths_, masses_, coupling_, offset_, gravity_, center_;
  ParameterIndex viscous_, coulomb_, stiction_, stribeck_, smoothing_, abduction_inertia_,
      actuator_inertia_;
};

/// Thumb: three links (45, 35, 28 mm; 30, 20, 12 g -- chosen, the paper gives no values) flexed by
/// one push-rod with ratios (1, 0.9, 0.7) (chosen), plus radial abduction.
BerulThumbParameters ThumbParameters();

}  // namespace handsim
