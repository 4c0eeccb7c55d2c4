// HandleGrasp: the fingertips of a hand holding a door handle bar while the arm pulls the palm
// away from the door (paper 001, section IV and Fig 6: the index fingers hooked behind the bar,
// the thumb on its other side). It models the fingers at their tips, in the plane of the
// fingers, which is normal to the bar's axis: each tip is a sphere of mass m_tip on its finger's
// passive Cartesian stiffness
//
//   K_i = (J_i K_q,i^-1 J_i^T)^-1                 (paper 001, eq 5, in the finger's plane),
//
// with J_i the tip's 2 x 2 planar Jacobian at the grasp configuration (held fixed, as the paper
// assumes the joint configuration constant during the task) and K_q,i the two joint stiffnesses
// the variable-stiffness joints realise (input). The finger's rest point r_i moves with the palm;
// the tip obeys
//
//   m_tip p_i'' = K_i (r_i - p_i) + D_i (r_i' - p_i') + f_c,i,   D_i = 2 zeta sqrt(m_tip k_i,max),
//
// and the bar (a cylinder of radius r_b whose centre moves with the door's handle) pushes it by a
// frictionless compliant contact f_c,i = max(0, k_c pen + c_c pen') n_i along the normal n_i from
// the bar's axis to the tip's centre, pen = r_b + r_t - |p_i - c| (frictionless: friction would
// only help the hook hold; leaving it out makes the slip-off a matter of stiffness and geometry
// alone).
//
// The arm (the LWR in position control, far stiffer than the fingers) is modelled as a
// prescribed palm motion: the palm rests for `settle_time` (the closing phase's preload settles),
// then moves along the pull direction at `pull_speed` for `stroke` and stops. Each try lasts
// `try_duration`; at its start the tips are put back at their grasp positions.
//
// A hooked finger slips off when its tip's centre passes the bar's equator, the plane through the
// bar's axis normal to the pull (DoorTryMonitor judges it from the outputs "<finger>_position").
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "framework/leaf_system.h"
#include "plants/door/palm_stroke.h"

namespace handsim {

/// One finger of the grasp, in the plane of the fingers with coordinates (u, w): u along the
/// pull direction, w the other axis of the plane.
struct HandleGraspFinger {
  std::string name;
  /// The tip's planar Jacobian [m/rad] at the grasp: column j is d(u, w)/dq_j.
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Identity();
  /// The finger's two joints: indices into the input "joint_stiffness".
  std::array<int, 2> joints = {0, 1};
  /// The tip sphere's centre at the grasp [m], on the bar's surface (r_b + r_t from its axis).
  Eigen::Vector2d tip = Eigen::Vector2d::Zero();
  /// Behind the bar (between it and the door): it pulls and it can slip off.
  bool hooked = false;
};

struct HandleGraspOptions {
  std::vector<HandleGraspFinger> fingers;
  int num_joints = 6;  ///< size of the input "joint_stiffness" (> every finger's joint index)
  /// The bar's axis at the grasp, door shut [m] (in (u, w)).
  Eigen::Vector2d bar_centre = Eigen::Vector2d::Zero();
  /// r_b [m], > 0. Chosen: 10 mm, a 20 mm bar (door pull handles are 19-25 mm thick).
  double bar_radius = 0.01;
  /// r_t [m], > 0: the fingertip sphere (clash_like_hand.urdf: 10 mm).
  double tip_radius = 0.01;
  /// [m]: from the bar's axis to the door leaf, the gap the hooked fingers reach into; must hold
  /// the hooked tips. Chosen: 40 mm, a common stand-off of pull handles.
  double handle_depth = 0.04;
  /// [m], in [0, 0.01]: how far past the contact the closing phase commands each finger's rest
  /// point, into the bar (the grasp's preload: K_i times it). Chosen: 3 mm.
  double preload = 0.003;
  /// m_tip [kg], > 0: the finger's mass as felt at its tip. Chosen: 0.03 kg, the distal phalanx
  /// and tip of the URDF (0.025 kg) and a share of the proximal one.
  double tip_mass = 0.03;
  /// zeta, in [0, 10]: the fingers' damping ratio (tendon and joint friction). Chosen: 0.7.
  double finger_damping_ratio = 0.7;
  /// k_c [N/m], > 0: the fingertip pad. Chosen: 3e4 N/m, a soft silicone pad.
  double contact_stiffness = 3e4;
  /// The pad's damping ratio (with m_tip), in [0, 10]. Chosen: 0.5.
  double contact_damping_ratio = 0.5;
  /// [m/s], > 0: the arm's pulling speed. Chosen: 0.05 m/s, slow enough for the fingers' ~15 Hz
  /// tip modes to follow quasi-statically.
  double pull_speed = 0.05;
  /// [m], > 0: the arm's pull per try. Chosen: 0.1 m = 5 (r_b + r_t), long enough that every
  /// try ends by the door opening or a hooked finger slipping off.
  double stroke = 0.1;
  /// [s], >= 0: the palm rests this long at the start of each try. Chosen: 0.1 s.
  double settle_time = 0.1;
  /// [s], > settle_time + stroke / pull_speed: one try (the tips reset at every multiple).
  double try_duration = 2.5;
};

class HandleGrasp final : public LeafSystem {
 public:
  /// Inputs "joint_stiffness" (num_joints) [N*m/rad] (e.g. VariableStiffnessJoints' output
  /// "stiffness"), "handle" (2) [m, m/s]: the handle's travel along the pull from shut and its
  /// rate (HingedMagneticDoor's output). Outputs "handle_force" (1) [N] the fingers' force on the
  /// bar along the pull; "palm" (1) [m] the palm's travel; "finger_force" (n_fingers) [N] each
  /// tip's normal contact force; "<finger>_position" (3) [m] each tip's centre in the palm's
  /// frame, (u, 0, w). Parameters "preload" [m], "tip_mass" [kg], "finger_damping_ratio" [1],
  /// "contact_stiffness" [N/m], "contact_damping_ratio" [1], "pull_speed" [m/s], "stroke" [m],
  /// "settle_time" [s]. Throws DiagramError naming the option out of range.
  explicit HandleGrasp(const HandleGraspOptions& options);

  /// Finger i's planar Cartesian stiffness K_i [N/m] (eq 5) for the joint stiffnesses `k_q`.
  Eigen::Matrix2d FingerStiffness(int finger, const ConstVectorView& k_q) const;
  /// The palm's travel along the pull [m] at time t, and its rate [m/s] into `rate`.
  double PalmTravel(const Context& context, double t, double* rate = nullptr) const;
  int num_fingers() const { return static_cast<int>(fingers_.size()); }

 private:
  struct Forces;
  void ComputeForces(const Context& context, Forces* forces) const;
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcHandleForce(const Context& context, VectorView y) const;
  void CalcPalm(const Context& context, VectorView y) const;
  void CalcFingerForce(const Context& context, VectorView y) const;
  void CalcTipPosition(const Context& context, int finger, VectorView y) const;
  void StartTry(const Context& context, State* state) const;
  double NextKink(const Context& context, double t) const;
  PalmStroke Stroke(const Context& context) const;

  std::vector<HandleGraspFinger> fingers_;
  std::vector<Eigen::Vector2d> inward_;  ///< per finger: from the tip towards the bar's axis
  Eigen::Vector2d centre_;
  double reach_;  ///< r_b + r_t
  double try_duration_;
  ParameterIndex preload_, mass_, zeta_, k_c_, zeta_c_, speed_, stroke_, settle_;
};

}  // namespace handsim
