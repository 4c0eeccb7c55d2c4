// EnvironmentContactForce: the force a holed surface exerts on a grooved bolt pressed against it
// (paper 000, section 3.2, eq 17-20 as corrected in the errata, and the contact torsor of 3.1):
// F_C on the flat surface, an elliptic drop to 0 over the hole's edge, back up to F_C while the
// centred bolt's keys do not match the hole's grooves, plus Coulomb friction in the surface plane.
//
// Surface frame (used by every function and port here): origin at the hole centre, x and y in the
// surface plane, z along the surface's outward normal (from the surface towards the bolt). The
// wrench is the surface's action on the bolt, [f_x, f_y, f_z, m_x, m_y, m_z], reduced at the
// contact point (the centre of the bolt's tip), so its moments are 0 -- the paper's torsor
// [0, -mu F_C, F_C, 0, 0, 0] with the force components first and the normal force third.
#pragma once

#include <Eigen/Dense>
#include <string_view>

#include "framework/leaf_system.h"

namespace handsim::assembly {

using Wrench = Eigen::Matrix<double, 6, 1>;

struct HoleContactParameters {
  /// F_C = b of eq 17 [N], >= 0: the normal force with which the bolt is pressed on the surface.
  double pressing_force = 10.0;
  /// a of eq 17-20 [m], > 0: the distance from the hole centre over which the force varies. The
  /// paper writes a = D_a "hole's diameter", but eq 20 calls r < a "at the edge" and the ellipse
  /// (a - r)^2 / a^2 + z^2 / b^2 = 1 spans r in [0, a]: a acts as a radius, hence the name.
  double hole_radius = 5e-3;
  double friction_coefficient = 0.2;  ///< mu [1], >= 0: Coulomb friction on the surface
  /// [m], in (0, hole_radius]: the bolt counts as centred, and its grooves matter, for r below it.
  double centring_tolerance = 2e-4;
  /// n [1], >= 1: grooves (keys) around the bolt; the alignment repeats every 2 pi / n.
  int groove_count = 1;
  double groove_angle = 0.0;  ///< [rad]: the bolt rotation at which keys and grooves match
  /// [rad], in (0, pi / n]: the misalignment over which the groove force ramps from 0 to F_C.
  double alignment_tolerance = 0.05;
  /// v_eps [m/s], > 0: below this sliding speed friction falls linearly to 0 (regularisation).
  double slip_velocity = 1e-4;
};

/// Throws DiagramError, naming `who` and the field, unless every field is in its range above.
/// A System is named by its path or, inside its constructor, by its C++ type.
void CheckHoleContactParameters(const HoleContactParameters& p, const System& who);
void CheckHoleContactParameters(const HoleContactParameters& p, std::string_view who);

/// Eq 19-20 (corrected): the normal force at distance r >= 0 from the hole centre,
///   F_C                                  for r >= a   (on the surface),
///   F_z(r) = (F_C / a) sqrt(r (2a - r))  for 0 < r < a (on the edge: the ellipse of eq 17),
///   0                                    for r = 0    (centred; F_z(0) = 0 as well).
/// Continuous: F_z(a) = F_C.
double EdgeContactForce(double pressing_force, double hole_radius, double r);

/// The slope of the hole's edge at distance r from the hole centre: eq 17 read as the edge's
/// geometry, the quarter ellipse (a - r)^2 / a^2 + z^2 / h^2 = 1 of radial semi-axis a (the
/// hole_radius) and axial semi-axis h (edge_depth [m], >= 0), z = (h / a) sqrt(r (2a - r)) the
/// height of the edge above the hole centre. Returns the radial component of the ellipse's normal
/// over its axial component, dz/dr = (h / a) (a - r) / sqrt(r (2a - r)), for 0 < r < a (it grows
/// as h / sqrt(2 a r) towards the centre, where the profile is vertical), 0 for r >= a (the flat
/// surface) and +infinity for r <= 0.
double EdgeSlope(double hole_radius, double edge_depth, double r);

/// The bolt's angular distance from the nearest matching groove position: rotation -
/// groove_angle wrapped to [-pi / n, pi / n), n = groove_count >= 1.
double GrooveMisalignment(double rotation, double groove_angle, int groove_count);

/// 0 at u <= 0, 1 at u >= 1, 3u^2 - 2u^3 between: a C1 ramp.
double SmoothStep(double u);

/// The normal force F with the groove: the bolt can only drop into the hole as far as its keys
/// allow, so over the hole it is pushed back up towards F_C by the misalignment:
///   F = F_edge(r) + (F_C - F_edge(r)) * centred(r) * misaligned(delta),
///   centred(r) = 1 - SmoothStep(r / centring_tolerance),
///   misaligned(delta) = SmoothStep(|delta| / alignment_tolerance),
/// delta = GrooveMisalignment(rotation, ...). Continuous in x, y and rotation. Centred (r = 0) it
/// is F_C when |delta| >= alignment_tolerance and 0 when aligned; for r >= centring_tolerance
/// it is eq 20 alone.
double NormalContactForce(const HoleContactParameters& p, double x, double y, double rotation);

/// The contact wrench (surface frame, see the top of this file) for normal force F: friction
/// -mu F v / max(|v|, v_eps) opposes the sliding velocity v = (v_x, v_y); its magnitude is mu F
/// for |v| >= v_eps and falls linearly to 0 below, so the force stays continuous at rest.
Wrench ContactWrench(double normal_force, double friction_coefficient,
                     const Eigen::Vector2d& velocity, double slip_velocity);

/// The paper's fixed torsor [0, -mu F, F, 0, 0, 0]: sliding along +y (step 1 of the strategy).
Wrench PaperContactWrench(double normal_force, double friction_coefficient);

/// The block. Inputs "position" (2) [m]: the bolt centre (x, y) relative to the hole centre;
/// "rotation" (1) [rad]: the bolt's rotation psi about its axis; "velocity" (2) [m/s]: its
/// sliding velocity. Outputs "force" (1) [N]: NormalContactForce; "wrench" (6) [N, N*m]:
/// ContactWrench; "centred" (1) [1]: 1 if r < centring_tolerance, else 0 (geometry only: a
/// centred bolt whose grooves do not match still feels the force).
/// Parameters (names and units): "pressing_force" [N] in [0, inf), "hole_radius" [m] in (0, inf),
/// "friction_coefficient" [1] in [0, inf), "centring_tolerance" [m] in (0, inf),
/// "groove_count" [1] in [1, 1e6] (the fraction is ignored), "groove_angle" [rad],
/// "alignment_tolerance" [rad] in (0, pi], "slip_velocity" [m/s] in (0, inf).
class EnvironmentContactForce final : public LeafSystem {
 public:
  /// Throws DiagramError for a field of `p` outside its range.
  explicit EnvironmentContactForce(const HoleContactParameters& p = {});

  /// The parameters as set in `context`.
  HoleContactParameters GetParameters(const Context& context) const;

 private:
  void CalcForce(const Context& context, VectorView y) const;
  void CalcWrench(const Context& context, VectorView y) const;
  void CalcCentred(const Context& context, VectorView y) const;
  double ForceAt(const Context& context, const HoleContactParameters& p) const;

  ParameterIndex pressing_force_, hole_radius_, friction_coefficient_, centring_tolerance_,
      groove_count_, groove_angle_, alignment_tolerance_, slip_velocity_;
};

}  // namespace handsim::assembly
