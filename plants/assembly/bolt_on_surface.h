// BoltOnSurface: the grooved bolt of paper 000 held compliantly by the hand and pressed on the
// holed surface: its planar position, its penetration depth into the hole and its rotation about
// its axis, under the grasp stiffness, surface friction, the hole's edge (eq 17-20) and groove.
//
// Frame: the surface plane (x, y), origin at the bolt's start (the state's initial value); the hole
// centre is the parameter "hole_position". Depth z >= 0 grows into the hole.
//
// Model (state x, y, v_x, v_y, z, psi):
//   m a = K (p_cmd - p) - D v + f_friction + f_edge + f_wall,   D_i = 2 zeta sqrt(K_i m)
//   F_N = NormalContactForce(hole params with F_C = force_command, p - hole, psi)  (eq 20 + groove)
//   e = SmoothStep(z / engagement_depth): how far the bolt is in the hole (0 on the surface)
//   f_friction = Coulomb friction mu (1 - e) F_N against v, regularised below slip_velocity
//   f_edge = -s(r_e) (F_cmd - F_N)(1 - e) (p - hole) / r_e, r_e = max(r, centring_tolerance / 2):
//            the part of the pressing force eq 20's support does not carry rests on the hole's
//            edge, whose normal turns it into a push towards the centre; s is the normal's radial
//            over axial component for eq 17's ellipse read as the edge's geometry (EdgeSlope:
//            semi-axes a = hole_radius, h = edge_depth), s = (h / a)(a - r) / sqrt(r (2a - r)).
//            It is what lets a soft grasp centre itself
//   f_wall = -wall_stiffness e (p - hole): the hole's wall once the bolt is in
//   z' = gate F_cmd / insertion_damping until hole_depth, gate = max(centred(r) aligned(psi), e),
//        centred = 1 - SmoothStep(r / centring_tolerance), aligned = 1 - SmoothStep(|delta| /
//        alignment_tolerance), delta the groove misalignment: the bolt drops in only when centred
//        with its groove aligned, and once in it keeps going
//   D_psi psi' = K_psi (psi_cmd - psi) - groove_lock_stiffness e delta
//
// Environment-input mode (BoltOnSurfaceOptions::environment_force_input): the surface's normal
// force F_env and contact wrench W come from inputs (e.g. BulletBoltContact, fed with the
// outputs "position" - hole, "rotation", "velocity"), and replace eq 20 and its friction and
// edge push:
//   F_N = max(0, F_env),  f_friction + f_edge = (1 - e) (W_x, W_y)   (the environment's own
//        friction and sideways normals), f_wall as above
//   gate = max(unsupported, e), unsupported = 1 - SmoothStep(F_N / (drop_force_ratio F_cmd))
//        (0 when F_cmd <= 0): the bolt drops in when the surface no longer carries the pressing
//        force -- the environment decides where the hole is and whether the key fits; once in,
//        the plant's own wall and groove lock hold it (a pressing-mode environment has no
//        notion of depth).
// The plant's outputs position, velocity and rotation stay state-only, so an environment with
// direct feedthrough from them closes no algebraic loop.
#pragma once

#include "blocks/assembly/environment_contact_force.h"
#include "framework/leaf_system.h"

namespace handsim::assembly {

struct BoltOnSurfaceOptions {
  /// true: an input "grasp_stiffness" (36, a row-major 6x6 in the surface frame, translations
  /// x, y, z then rotations) gives K_x = G(0,0), K_y = G(1,1), K_psi = G(5,5); false: the
  /// parameters "stiffness" and "rotational_stiffness" do.
  bool grasp_stiffness_input = false;
  /// true: an input "hole_position" (2) [m] gives the hole centre instead of the parameter.
  bool hole_position_input = false;
  HoleContactParameters contact;  ///< pressing_force is unused: force_command gives it
  Eigen::Vector2d hole_position = Eigen::Vector2d::Zero();  ///< [m]
  /// true: inputs "environment_force" (1) [N] and "environment_wrench" (6) [N, N*m] give the
  /// surface's normal force and contact wrench (see the top of this file) instead of eq 20, and
  /// the parameter "drop_force_ratio" decides the drop into the hole.
  bool environment_force_input = false;
};

/// Inputs: "position_command" (2) [m], "rotation_command" (1) [rad], "force_command" (1) [N]
/// (negative is taken as 0), with grasp_stiffness_input "grasp_stiffness" (36), then with
/// hole_position_input "hole_position" (2) [m], then with environment_force_input
/// "environment_force" (1) [N] and "environment_wrench" (6) [N, N*m] (the surface's action on the
/// bolt, [f_x, f_y, f_z, m_x, m_y, m_z], surface frame; only f_x, f_y are used).
/// Outputs: "position" (2) [m], "velocity" (2) [m/s], "rotation" (1) [rad], "depth" (1) [m]
/// (state only); "force" (1) [N]: the surface's normal force F_N (1 - e), which depends on
/// force_command directly (on environment_force with environment_force_input).
/// Parameters: "mass" [kg] (0, inf) 0.1; "damping_ratio" [1] [0, inf) 0.7; "stiffness" (2)
/// [N/m] [0, inf) (2000, 2000); "rotational_stiffness" [N*m/rad] [0, inf) 0.05;
/// "rotational_damping" [N*m*s/rad] (0, inf) 5e-4; "insertion_damping" [N*s/m] (0, inf) 200;
/// "hole_position" (2) [m]; "hole_depth" [m] (0, inf) 0.02; "edge_depth" [m] [0, inf) 5e-3;
/// "wall_stiffness" [N/m] [0, inf) 1e4; "groove_lock_stiffness" [N*m/rad] [0, inf) 1;
/// "engagement_depth" [m] (0, inf) 1e-3; and the hole's "hole_radius", "friction_coefficient",
/// "centring_tolerance", "groove_count", "groove_angle", "alignment_tolerance", "slip_velocity"
/// as in EnvironmentContactForce; with environment_force_input "drop_force_ratio" [1] (0, 1] 0.5.
/// A parameter the block would not use is not declared: "stiffness" and "rotational_stiffness"
/// not with grasp_stiffness_input, "hole_position" not with hole_position_input, and with
/// environment_force_input not "edge_depth", "hole_radius", "friction_coefficient",
/// "centring_tolerance", "alignment_tolerance", "slip_velocity" (the environment replaces
/// eq 20; the groove's "groove_angle" and "groove_count" still set the groove lock once in).
class BoltOnSurface final : public LeafSystem {
 public:
  /// The default "edge_depth" h [m]: the default hole_radius, a quarter-circle edge profile
  /// (a chosen value: the paper gives the edge's profile only as an ellipse of semi-axis a).
  static constexpr double kDefaultEdgeDepth = 5e-3;
  /// Throws DiagramError for contact parameters outside their ranges.
  explicit BoltOnSurface(const BoltOnSurfaceOptions& options = {});

  static constexpr int kX = 0, kY = 1, kVx = 2, kVy = 3, kDepth = 4, kRotation = 5;

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  Eigen::Vector2d Hole(const Context& context) const;
  HoleContactParameters Contact(const Context& context, double pressing_force) const;
  double SurfaceForce(const Context& context) const;
  void CalcPosition(const Context& context, VectorView y) const;
  void CalcVelocity(const Context& context, VectorView y) const;
  void CalcRotation(const Context& context, VectorView y) const;
  void CalcDepth(const Context& context, VectorView y) const;
  void CalcForce(const Context& context, VectorView y) const;

  bool grasp_input_, hole_input_, environment_input_;
  InputPortIndex hole_port_, environment_force_port_, environment_wrench_port_;
  ParameterIndex drop_force_ratio_;
  ParameterIndex mass_, damping_ratio_, stiffness_, rotational_stiffness_, rotational_damping_,
      insertion_damping_, hole_position_, hole_depth_, edge_depth_, wall_stiffness_,
      groove_lock_stiffness_, engagement_depth_, hole_radius_, friction_coefficient_,
      centring_tolerance_, groove_count_, groove_angle_, alignment_tolerance_, slip_velocity_;
};

}  // namespace handsim::assembly
