// BulbTurnSupervisor: paper 002's Algorithm 1 (section V.C) for turning a bulb by re-grasping.
// It sequences the hand through turns, each of three phases:
//   reach  (InitialGrasp) the fingers go to the grasp pose under joint position control;
//   turn   (SetGrasp, VF, ObjImp) object impedance: at the phase's start it takes the virtual
//          frame R_0 of the contact points (eq 7-8) and L_i = ratio |dp_i| (Algorithm 1: 0.5),
//          then turns the reference about R_0's y axis, x_r(t) = Rot(r_y, s(t) angle) R_0 with
//          s rising linearly from 0 to 1 over the phase (the paper's 1000 slerp steps, here
//          continuous), k_ry and K_gi its only gains;
//   open   the fingers straighten from where the turn left them by the open pose's offset from
//          the grasp pose, leaving the bulb;
//   return they go to the open pose, clear of the bulb, so that reach closes on it from there
//          instead of dragging it back on the way.
// Stage one repeats the turn with k_ry = k_1 and K_gi = K_g1 until a fingertip slips during a
// turn (the paper's DetectSlip, sampled as the SlipDetector's any_slip crossing 1/2); stage two
// then makes `extra_turns` more with k_ry = k_1 + i dk and K_gi = K_g1 + i dK_g, i = 1..4 (the
// errata's (1 + 0.75 i) 1e-3 N*m/deg and 12 + 2.5 i N/m). The supervisor sees only the
// fingertips (tactile feedback), not the bulb, as in the paper. Phase ends and slips are
// witnesses, so a continuous plant is not restarted between them.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

struct BulbTurnSupervisorOptions {
  Vector grasp_pose;  ///< the fingers' joint positions for reach [rad] (n)
  /// [rad] (n): open_pose - grasp_pose is how the fingers straighten to leave the bulb; the
  /// first reach starts from open_pose.
  Vector open_pose;
  // The defaults below are Algorithm 1's, in SI; the phases' durations are chosen.
  double turn_stiffness = 1e-3 * 180 / 3.14159265358979323846;  ///< k_1 [N*m/rad]: 1e-3 N*m/deg
  double turn_stiffness_step = 0.75e-3 * 180 / 3.14159265358979323846;  ///< dk [N*m/rad]
  double turn_damping = 3e-3;                      ///< d_ry [N*m*s/rad] (chosen; see the diagram)
  double grasp_stiffness = 12;                     ///< K_g1 [N/m]
  double grasp_stiffness_step = 2.5;               ///< dK_g [N/m]
  double grasp_distance_ratio = 0.5;               ///< L_i / |dp_i| at the turn's start [1]
  double turn_angle = 3.14159265358979323846 / 3;  ///< x_r [rad]: 60 deg
  double turn_duration = 3;      ///< [s]: 1000 slerp steps at the Allegro's 333 Hz (chosen)
  double open_duration = 0.4;    ///< [s] (chosen)
  double return_duration = 0.4;  ///< [s] (chosen)
  double reach_duration = 0.6;   ///< [s] (chosen)
  int extra_turns = 4;           ///< stage two's turns
  int max_turns = 20;            ///< stage one ends without a slip after this many turns
};

class BulbTurnSupervisor final : public LeafSystem {
 public:
  /// Inputs: "point_1", "point_2", "point_3" (3) [m], the contact points in Algorithm 1's order;
  /// "any_slip" (1), 1 while a fingertip slips; "impedance_torque" (n) and "position_torque" (n)
  /// [N*m], the object-impedance and joint-position controllers' torques; "q" (n) [rad], the
  /// fingers' joints.
  /// Outputs: "torque" (n) [N*m], the one of the current phase; "joint_reference" (n) [rad],
  /// the grasp pose or the opening; for ObjectImpedanceController (in the VF's axes) "x_r" (12),
  /// "xd_r" (6), "stiffness" (6), "damping" (6), "grasp_stiffness" (3), "grasp_distance" (3);
  /// and "progress" (5) = [phase (0 reach, 1 turn, 2 open, 3 done, 4 return), turns made, stage-two
  /// index i, turns made before the first slip (-1: none yet), 1 once the current turn has
  /// slipped]; "finished" (1), 1 after the last turn. Parameters: the options' gains, ratio, angle
  /// and durations by their names.
  explicit BulbTurnSupervisor(const BulbTurnSupervisorOptions& options);

  enum Phase { kReach = 0, kTurn = 1, kOpen = 2, kDone = 3, kReturn = 4 };

 private:
  double PhaseEndGuard(const Context& context) const;
  double SlipGuard(const Context& context) const;
  void OnPhaseEnd(const Context& context, State* state) const;
  void OnSlip(const Context& context, State* state) const;
  double PhaseDuration(const Context& context, int phase) const;
  double TurnFraction(const Context& context) const;
  void CalcTorque(const Context& context, VectorView y) const;
  void CalcJointReference(const Context& context, VectorView y) const;
  void CalcReference(const Context& context, VectorView y) const;
  void CalcReferenceRate(const Context& context, VectorView y) const;
  void CalcStiffness(const Context& context, VectorView y) const;
  void CalcDamping(const Context& context, VectorView y) const;
  void CalcGraspStiffness(const Context& context, VectorView y) const;
  void CalcGraspDistance(const Context& context, VectorView y) const;
  void CalcProgress(const Context& context, VectorView y) const;

  int n_, extra_turns_, max_turns_;
  Vector grasp_pose_, open_pose_;
  ParameterIndex k1_, dk_, d_, kg1_, dkg_, ratio_, angle_, turn_time_, open_time_, return_time_,
      reach_time_;
};

}  // namespace handsim
