// RigidBodyTreePlant: a robot read from URDF (RobotModel) as a continuous-time plant with a fixed
// base -- an arm, a hand, or a hand mounted on an arm (one tree). Equations:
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

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "framework/leaf_system.h"
#include "plants/robots/robot_model.h"

namespace handsim {

struct RigidBodyTreeOptions {
  /// Links whose pose, spatial velocity and Jacobian are outputs (see the class comment).
  std::vector<std::string> frames;
  /// Links that get an input "wrench_<link>" (6) [N, N*m]: a wrench at the link's origin in base
  /// axes (a push of a human, a contact). Need not be in `frames`.
  std::vector<std::string> wrench_frames;
  Vector q0;   ///< initial joint positions [rad or m] (empty: zero)
  Vector qd0;  ///< initial joint rates [rad/s or m/s] (empty: zero)
  Eigen::Vector3d gravity{0, 0, -9.81};  ///< [m/s^2] in the base frame
  Vector damping;                        ///< [N*m*s/rad] per joint (empty: the URDF's)
  /// Joint limits as one-sided springs: stiffness [N*m/rad] and damping [N*m*s/rad] beyond a limit.
  double limit_stiffness = 1000;
  double limit_damping = 10;
  /// Clamp commanded torques to the URDF's effort limits (saturating actuators).
  bool saturate_effort = true;
};

/// What "rigid_body_terms" holds: the model's evaluation at the state and M's Cholesky factor.
struct RigidBodyTreeTerms {
  RobotEvaluation evaluation;
  Eigen::LLT<Matrix> mass_factor;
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
  void CalcTerms(const Context& context, RigidBodyTreeTerms* terms) const;
  void CalcState(const Context& context, VectorView y) const;
  void CalcGravityTorque(const Context& context, VectorView y) const;
  void CalcFrame(const Context& context, int k, VectorView y) const;

  std::shared_ptr<const RobotModel> model_;
  int n_;
  std::vector<std::string> evaluation_links_;  ///< frames, then wrench-only frames
  std::vector<int> wrench_frame_;              ///< per wrench input: its evaluation frame
  bool saturate_effort_;
  OutputPortIndex terms_port_;
  ParameterIndex gravity_, damping_, lower_, upper_, limit_stiffness_, limit_damping_, effort_;
};

}  // namespace handsim
