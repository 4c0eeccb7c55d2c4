// BerulFinger: one planar finger of the BERUL hand (paper 003 eq 1) as a block -- a serial chain of
// uniform-rod links moved by its actuators, with gravity in the finger plane and smooth
// friction/stiction on each actuated coordinate. Outputs the radial task coordinate r (eq 2) about
// an object centre, which the ISMC task controller regulates.
//
// Generalised coordinates theta (n_dof) set the link angles through the push-rod coupling
// q = link_angle_offset + coupling * theta: the index finger has two independent joints
// (coupling = I), the ring finger one motor driving three links (coupling = c, 3 x 1). Dynamics:
//   C^T M(q) C theta'' + C^T V(q, qd) qd + C^T G(q) + D_f(theta') = tau,  qd = C theta'.
#pragma once

#include "framework/leaf_system.h"
#include "plants/berul/finger_model.h"

namespace handsim {

struct BerulFingerParameters {
  Vector link_lengths;       ///< [m], one per link, > 0
  Vector link_masses;        ///< [kg], one per link, > 0 (uniform rods)
  Matrix coupling;           ///< d(link angle)/d(theta) [1], n_links x n_dof
  Vector link_angle_offset;  ///< link angles at theta = 0 [rad], n_links (empty: zero)
  double gravity = 9.81;     ///< in-plane gravity magnitude [m/s^2], [0, 100]
  double gravity_angle = -1.5707963267948966;  ///< its direction from the base x axis [rad]
  Eigen::Vector2d object_center{0.035, 0.03};  ///< centre of the cylindrical frame [m]
  Vector viscous;                              ///< b [N*m*s/rad] per dof (empty: zero)
  Vector coulomb;                              ///< Fc [N*m] per dof (empty: zero)
  Vector stiction;                             ///< Fs [N*m] per dof, >= Fc (empty: equal to Fc)
  /// Reflected inertia of each actuator (motor rotor and lead screw seen through the push-rod)
  /// [kg*m^2 per rad^2 of theta], per dof, >= 0 (empty: zero). Added to C^T M C.
  Vector actuator_inertia;
  double stribeck_velocity = 0.1;    ///< vs [rad/s], > 0
  double smoothing_velocity = 0.01;  ///< eps [rad/s], > 0
  Vector theta0;                     ///< initial generalised coordinates [rad] (empty: zero)
  Vector theta_dot0;                 ///< initial rates [rad/s] (empty: zero)
  /// Declare the input "contact_force": a force on the fingertip along +r (out of the object).
  bool contact_force_input = false;
};

class BerulFinger final : public LeafSystem {
 public:
  /// Input "torque" (n_dof) [N*m] and, with contact_force_input, "contact_force" (1) [N]: the
  /// force of an object on the fingertip along +r, which adds J^T f to the torques (J = dr/dtheta).
  /// Outputs (state only) "q" (n_dof) [rad], "qd" (n_dof) [rad/s], "link_angles" (n_links) [rad],
  /// "fingertip" (2) [m] in the finger-base frame, "task_coordinate" (2 + n_dof): r [m], then
  /// J = dr/dtheta [m/rad], then r_dot = J qd [m/s] (computed once per state and shared by the
  /// contact force's r, r_dot and the plant's J^T f), "r" (1) [m] and "r_dot" (1) [m/s] (slices
  /// of task_coordinate), and the abstract "rigid_body_terms"
  /// (berul::CoupledChainState): C^T M C, C^T V qd, C^T G and the fingertip kinematics, from one
  /// sin/cos per link once per state, shared by the derivatives, task_coordinate and fingertip.
  /// Parameters: link_lengths [m], link_masses [kg], coupling [1], link_angle_offset [rad],
  /// gravity [m/s^2], gravity_angle [rad], object_center [m], viscous_friction [N*m*s/rad],
  /// coulomb_friction [N*m], stiction_friction [N*m], stribeck_velocity [rad/s],
  /// smoothing_velocity [rad/s], actuator_inertia [kg*m^2]. Throws DiagramError for inconsistent
  /// sizes or values.
  explicit BerulFinger(const BerulFingerParameters& p);

  int num_links() const { return num_links_; }
  int num_dofs() const { return num_dofs_; }
  const InputPort& get_torque_input_port() const { return get_input_port("torque"); }
  const OutputPort& get_q_output_port() const { return get_output_port("q"); }
  const OutputPort& get_qd_output_port() const { return get_output_port("qd"); }
  const OutputPort& get_r_output_port() const { return get_output_port("r"); }
  const OutputPort& get_r_dot_output_port() const { return get_output_port("r_dot"); }

  /// The model as set in `context` (parameters may differ from the constructor's).
  berul::PlanarChain GetChain(const Context& context) const;
  /// The chain without gravity (no trigonometry): for kinematics.
  berul::PlanarChain GetKinematicChain(const Context& context) const;
  berul::CouplingMatrix GetCoupling(const Context& context) const;
  berul::JointVector GetLinkAngleOffset(const Context& context) const;
  berul::FrictionParameters GetFriction(const Context& context, int dof) const;
  berul::JointVector GetLinkAngles(const Context& context) const;
  /// Lengths, masses, coupling and offset read in place from the context's parameters (no
  /// copies; valid while `context` lives).
  berul::CoupledChainView GetChainView(const Context& context) const;

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcQ(const Context& context, VectorView y) const;
  void CalcQd(const Context& context, VectorView y) const;
  void CalcLinkAngles(const Context& context, VectorView y) const;
  void CalcFingertip(const Context& context, VectorView y) const;
  /// r and J = dr/dtheta (through the coupling) at the context's state.
  berul::TaskRadius TaskCoordinate(const Context& context) const;
  void CalcTaskCoordinate(const Context& context, VectorView y) const;
  void CalcRigidBodyTerms(const Context& context, berul::CoupledChainState* terms) const;
  const berul::CoupledChainState& RigidBodyTerms(const Context& context) const;
  /// The in-plane gravity vector for the context's gravity and gravity_angle (without
  /// trigonometry when they are the constructor's, the common case).
  Eigen::Vector2d Gravity(const Context& context) const;

  int num_links_, num_dofs_;
  OutputPortIndex task_coordinate_port_, rigid_body_terms_port_;
  double default_gravity_, default_gravity_angle_;
  Eigen::Vector2d default_gravity_vector_;
  bool contact_force_input_;
  ParameterIndex lengths_, masses_, coupling_, offset_, gravity_, gravity_angle_, center_;
  ParameterIndex viscous_, coulomb_, stiction_, stribeck_, smoothing_, actuator_inertia_;
};

/// Index finger: two links (proximal 0.045 m, 25 g; middle+distal 0.025 m, 20 g) on two
/// independently actuated flexion joints, cylindrical r. Masses and friction are chosen (the
/// paper does not give them): see the .cc.
BerulFingerParameters IndexFingerParameters();
/// Ring finger: one motor (theta = proximal joint angle) driving three links through the push-rod,
/// link angles q = (1, 1.1, 0.8) theta (coupling ratios chosen; the paper says only "linear").
BerulFingerParameters RingFingerParameters();

}  // namespace handsim
