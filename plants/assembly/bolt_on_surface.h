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
//
// Tilt mode (BoltOnSurfaceOptions::tilt, issue 19; needs grasp_stiffness_input, not with
// environment_force_input): the bolt also tilts about x and y, and the whole 6 x 6 grasp
// stiffness acts. The state adds the tilts theta = (theta_x, theta_y) [rad] about the grasp
// centre and their rates omega. Frame: StiffnessSubsystem's C
// (ThreeFingerBoltGrasp): x, y across the bolt, z along its axis towards the tip, i.e. into the
// hole -- so the tip is at r = (0, 0, +L) from the grasp centre, L = tip_offset (default 0.04 m,
// StiffnessStrategySettings::compliance_centre_offset, the bolt tip of step 3's compliance
// centre). (x, y) is the grasp centre. The stiffness acts on theta as on a small rotation
// vector; the tip's geometry is that of R_x(theta_x) R_y(theta_y), so that it stays within L of
// the grasp centre at large tilts (a linear tip offset let a tip caught on the edge tilt the bolt
// by 10 rad in the closed loop):
//   tip = (x + L sin theta_y, y - L cos theta_y sin theta_x),   v_tip = v + J omega,
//   J = d(tip)/d(theta) = [0, L cos theta_y; -L cos theta_y cos theta_x, L sin theta_y sin
//   theta_x]; for small angles tip = (x + L theta_y, y - L theta_x) = (x, y) + theta x r.
//   dX = (x - x_cmd, y - y_cmd, 0, theta_x, theta_y, psi - psi_cmd),  W = -K dX (all 36 terms)
//   m a = (W_x, W_y) - D v + F,      I omega' = (W_rx, W_ry) - D_r omega + J' F
//   D_psi psi' = W_rz - groove_lock_stiffness e delta
// F = f_friction + f_edge + f_wall as above, but all evaluated at the TIP (its position relative
// to the hole, its velocity v_tip): the contact is at the tip, and J' F is its moment about the
// grasp centre, r x F = (-L F_y, L F_x) for small angles. D = diag(2 zeta sqrt(K_ii m)) and
// D_r = diag(2 zeta sqrt(K_rr I)) (r = rx, ry), as the existing D_i = 2 zeta sqrt(K_i m).
// The axial row and column of K do not act: the depth stays the force-driven model above (the
// hand presses with F_cmd along z; its axial deflection is not a state), so dz = 0 in dX and the
// axial force is F_cmd. A tilted bolt wedges: a peg of diameter d tilted by theta fits a hole of
// diameter D over an engaged length l only while theta < (D - d) / l, so
//   gate = upright(theta) max(centred aligned, e),  upright = 1 - SmoothStep(|theta| /
//   tilt_tolerance):
// a tilt near tilt_tolerance slows the insertion and beyond it jams it, also once in. The
// compliance centre (stiffness::ComplianceCentreHeight, z_c = K(0,4) / K(0,0) when only x and
// theta_y couple) decides what a tip force does: the steady tilt under a tip force F_x is
// theta_y = C(ry,ry) (L - z_c) F_x with C = K^-1 -- 0 with the centre at the tip, F_x L / K_ry
// for a diagonal K (centre at the grasp).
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
  /// true: the bolt tilts about x and y under the whole 6 x 6 grasp stiffness, with the contact
  /// at its tip (see the top of this file). Needs grasp_stiffness_input; not with
  /// environment_force_input. Adds the state theta_x, theta_y, omega_x, omega_y, the output
  /// "tilt" and the parameters "tip_offset", "tilt_inertia", "tilt_tolerance".
  bool tilt = false;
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
/// With tilt: output "tilt" (2) [rad] (theta_x, theta_y) and "tip_position" (2) [m] (state
/// only; "position" stays the grasp centre, what the hand knows); parameters "tip_offset" L [m]
/// (0, inf) 0.04 (StiffnessStrategySettings::compliance_centre_offset, the bolt tip);
/// "tilt_inertia" I [kg*m^2] (0, inf) 5e-5 (the 0.1 kg "mass" as a rod pivoting at one end over
/// L: m L^2 / 3 = 5.3e-5, rounded; a steel M10 x 60 bolt alone, 37 g, has 4e-5 about its end);
/// "tilt_tolerance" [rad] (0, pi/2] 0.1 (the wedging angle (D - d) / l of plants/bullet's bolt,
/// 1 mm diametral clearance, over l = 10 mm, half the default hole depth).
class BoltOnSurface final : public LeafSystem {
 public:
  /// The default "edge_depth" h [m]: the default hole_radius, a quarter-circle edge profile
  /// (a chosen value: the paper gives the edge's profile only as an ellipse of semi-axis a).
  static constexpr double kDefaultEdgeDepth = 5e-3;
  /// Throws DiagramError for contact parameters outside their ranges.
  explicit BoltOnSurface(const BoltOnSurfaceOptions& options = {});

  static constexpr int kX = 0, kY = 1, kVx = 2, kVy = 3, kDepth = 4, kRotation = 5;
  /// Tilt mode's extra state (after the six above).
  static constexpr int kTiltX = 6, kTiltY = 7, kTiltRateX = 8, kTiltRateY = 9;

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  Eigen::Vector2d Hole(const Context& context) const;
  HoleContactParameters Contact(const Context& context, double pressing_force) const;
  /// Eq 20's surface at the contact point `rel` from the hole (moving at `velocity`, groove
  /// misalignment `delta`): its planar force on the bolt (friction and the edge's push) and the
  /// drop gate max(centred aligned, engaged).
  struct SurfaceAction {
    Eigen::Vector2d force;
    double gate;
  };
  SurfaceAction HoleSurface(const Context& context, const HoleContactParameters& p,
                            const Eigen::Vector2d& rel, const Eigen::Vector2d& velocity,
                            double rotation, double delta, double f_cmd, double engaged) const;
  double SurfaceForce(const Context& context) const;
  void CalcPosition(const Context& context, VectorView y) const;
  void CalcVelocity(const Context& context, VectorView y) const;
  void CalcRotation(const Context& context, VectorView y) const;
  void CalcDepth(const Context& context, VectorView y) const;
  void CalcForce(const Context& context, VectorView y) const;
  void CalcTilt(const Context& context, VectorView y) const;
  void CalcTipPosition(const Context& context, VectorView y) const;
  /// Where the contact is: the grasp centre without tilt, the tip with it.
  Eigen::Vector2d ContactPoint(const Context& context) const;
  void TiltDerivatives(const Context& context, VectorView derivatives) const;

  bool grasp_input_, hole_input_, environment_input_, tilt_;
  ParameterIndex tip_offset_, tilt_inertia_, tilt_tolerance_;
  InputPortIndex hole_port_, environment_force_port_, environment_wrench_port_;
  ParameterIndex drop_force_ratio_;
  ParameterIndex mass_, damping_ratio_, stiffness_, rotational_stiffness_, rotational_damping_,
      insertion_damping_, hole_position_, hole_depth_, edge_depth_, wall_stiffness_,
      groove_lock_stiffness_, engagement_depth_, hole_radius_, friction_coefficient_,
      centring_tolerance_, groove_count_, groove_angle_, alignment_tolerance_, slip_velocity_;
};

}  // namespace handsim::assembly
