// RigidBodyTreePlant: a robot read from URDF (RobotModel) as a continuous-time plant with a fixed
// base -- an arm, a hand, or a hand mounted on an arm (one tree) -- or with its root floating
// free (RigidBodyTreeOptions::floating_base; the equations below then gain the root's six
// coordinates, see RobotEvaluation::floating_mass). Equations:
//
//   M(q) qdd + C(q, qd) qd + g(q) = sat(tau) - D qd + tau_limit(q, qd) + sum_f J_f(q)^T w_f
//
// sat clamps each commanded torque to the joint's effort limit; D is viscous joint damping;
// tau_limit is a stiff one-sided spring and damper that acts only beyond a joint's position
// limits; w_f is an external wrench [force; torque] (base axes) at the origin of frame f.
//
// Every quantity of one state (frame poses, velocities and Jacobians, M and its Cholesky factor,
// C qd, g) is computed once, by the abstract output "rigid_body_terms", and read by the
// derivatives and every kinematic output: the scratch space lives in that per-Context output, so
// one built diagram can be simulated in many threads and nothing is allocated while it runs.
#pragma once

#include <Eigen/Cholesky>
#include <memory>
#include <string>
#include <vector>

#include "framework/leaf_system.h"
#include "plants/robots/robot_model.h"

namespace handsim {

struct RigidBodyTreeOptions {
  /// Links whose pose, spatial velocity and Jacobian are outputs (see the class comment).
  std::vector<std::string> frames;
  /// Links that get an input "wrench_<link>" (6) [N, N*m]: a wrench at the link's origin in base
  /// axes (a push of a human, a contact). Need not be in `frames`.
  std::vector<std::string> wrench_frames;
  Vector q0;                             ///< initial joint positions [rad or m] (empty: zero)
  Vector qd0;                            ///< initial joint rates [rad/s or m/s] (empty: zero)
  Eigen::Vector3d gravity{0, 0, -9.81};  ///< [m/s^2] in the base frame
  Vector damping;                        ///< [N*m*s/rad] per joint (empty: the URDF's)
  /// Joint limits as one-sided springs: stiffness [N*m/rad] and damping [N*m*s/rad] beyond a limit.
  double limit_stiffness = 1000;
  double limit_damping = 10;
  /// Clamp commanded torques to the URDF's effort limits (saturating actuators).
  bool saturate_effort = true;
  /// The root link floats free (6 dof: a hand on its own, a free-flying robot) instead of being
  /// fixed to the world. Frames, wrenches and gravity are then in world axes.
  bool floating_base = false;
  /// With floating_base: the root's start pose in the world, [p (3) [m]; unit quaternion w, x, y,
  /// z (4)] (empty: at the origin, unrotated), and its start twist [v_b; w_b] (6) [m/s, rad/s]
  /// in its own axes (empty: at rest).
  Vector base_pose0, base_twist0;
  /// [s], >= 0: every reset_period the whole state returns to its start above (repeated tries
  /// of one task, as paper 001's door: each try starts from the grasp); 0 never.
  double reset_period = 0;
};

/// What "rigid_body_terms" holds: the model's evaluation at the state and M's Cholesky factor
/// (of the floating-base M, 6 + n, with a floating base; then also the root's pose).
struct RigidBodyTreeTerms {
  RobotEvaluation evaluation;
  Eigen::LLT<Matrix> mass_factor;
  Eigen::Matrix3d base_rotation = Eigen::Matrix3d::Identity();  ///< root -> world
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();      ///< [m], world
  /// Floating base: the derivatives' workspace for M u' = F (6 + n), scratch of this Context's
  /// evaluation like the rest, so that solving allocates nothing.
  mutable Vector generalized_force;
};

class RigidBodyTreePlant final : public LeafSystem {
 public:
  /// Ports. Inputs: "torque" (n) [N*m or N], then "wrench_<link>" (6) for each wrench frame.
  /// Outputs (all depend on the state only): "state" (2n) = [q; qd], with slices "q" and "qd";
  /// "gravity_torque" (n) [N*m]: g(q), what holds the robot still; for each frame link L,
  /// "L" (18 + 6n) = [position (3) [m]; rotation (9, column-major); velocity (6) = [v; w]
  /// [m/s, rad/s]; Jacobian (6 x n, column-major) [m, 1]] in base axes, with slices
  /// "L_position", "L_rotation", "L_velocity", "L_jacobian"; the abstract "rigid_body_terms"
  /// (RigidBodyTreeTerms).
  /// With a floating base the continuous state is [q; qd; p_b (3); quaternion (4); v_b (3);
  /// w_b (3)] (2n + 13; the root's pose in the world and its twist in its own axes, as in
  /// RobotEvaluation), frames are in world axes (their Jacobians the joint columns only, the
  /// root held), "gravity_torque" is the torque that would hold the joints were the root held,
  /// and there are two more outputs: "base_pose" (7) = [p [m]; w, x, y, z] (the quaternion
  /// normalised) and "base_velocity" (6) = [v; w] of the root's origin, world axes.
  /// Parameters: gravity [m/s^2], damping [N*m*s/rad], lower_limits and upper_limits [rad],
  /// limit_stiffness [N*m/rad], limit_damping [N*m*s/rad], effort_limits [N*m].
  /// Throws ModelError for an unknown frame, DiagramError for sizes that do not match.
  RigidBodyTreePlant(std::shared_ptr<const RobotModel> model, RigidBodyTreeOptions options = {});

  const RobotModel& model() const { return *model_; }
  int num_joints() const { return n_; }
  /// The terms at the context's state (computed once per state).
  const RigidBodyTreeTerms& Terms(const Context& context) const;
  /// Index of a frame link in RigidBodyTreeTerms::evaluation.frames.
  int EvaluationFrame(const std::string& link) const;
  /// The joint torque of the limit springs at state (q, qd) for the context's parameters.
  void LimitTorque(const Context& context, const double* q, const double* qd, double* tau) const;

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  // Each joint's force from the joint limits, the (saturated) commanded torque t, the bias term
  // `bias(t, i)` returns with t included, and the viscous damping, into force[0..n).
  template <class Bias>
  void JointForces(const Context& context, const double* q, const double* qd, Bias bias,
                   double* force) const;
  void CalcTerms(const Context& context, RigidBodyTreeTerms* terms) const;
  void CalcState(const Context& context, VectorView y) const;
  void CalcGravityTorque(const Context& context, VectorView y) const;
  void CalcFrame(const Context& context, int k, VectorView y) const;
  void CalcBasePose(const Context& context, VectorView y) const;
  void CalcBaseVelocity(const Context& context, VectorView y) const;
  void FloatingDerivatives(const Context& context, VectorView derivatives) const;
  void ResetToStart(const Context& context, State* state) const;

  std::shared_ptr<const RobotModel> model_;
  int n_;
  Vector x0_;                                  ///< the start state (for reset_period)
  std::vector<std::string> evaluation_links_;  ///< frames, then wrench-only frames
  std::vector<int> wrench_frame_;              ///< per wrench input: its evaluation frame
  bool saturate_effort_;
  bool floating_;
  OutputPortIndex terms_port_;
  ParameterIndex gravity_, damping_, lower_, upper_, limit_stiffness_, limit_damping_, effort_;
};

}  // namespace handsim
