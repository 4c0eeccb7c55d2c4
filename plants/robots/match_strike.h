// MatchStrike: paper 004's match-lighting task (section 5.2, Table 1) as a contact between the
// match head, held by the robot, and the matchbox's striking surface. The surface is a plane
// (a point on it and its outward normal n); the head, a point, presses into it by
// delta = (p_s - x) . n, and the surface pushes back through the match's own compliance:
//   F_n = max(0, k delta + c delta'),   F = F_n n - mu F_n v_t / max(|v_t|, v_s)
// (v_t the head's velocity along the surface; the friction regularised below v_s). Sampled every
// `period`, the match's condition changes:
//   - F_n > break_force: the stick breaks, and from then on the head no longer touches (F = 0);
//   - light_force <= F_n <= break_force: the head is being struck, and the distance slid,
//     |v_t| T per sample, accumulates; once it reaches ignition_distance the match is lit.
// Table 1's outcomes follow from the two flags at the end: lit, broke and was lit, broke, not lit.
//
// Chosen, with reasons (the paper gives no match):
//  - stiffness 600 N/m: a wooden match as a cantilever pressed at its head, 3 E I / L^3 with
//    E = 10 GPa (pine along the grain), a 2 mm square section (I = a^4 / 12) and L = 40 mm
//    free: 625 N/m;
//  - break_force 2.7 N: the same cantilever breaks at its root when F L reaches the section's
//    bending strength sigma a^3 / 6, sigma = 80 MPa (pine): 0.107 N*m over 40 mm;
//  - friction 0.5 (an abrasive striking strip), light_force 1 N (a firm stroke, well below the
//    breaking force), ignition_distance 15 mm (about the strip's width on a small box);
//  - damping 0.5 N*s/m, slip speed 1 mm/s.
#pragma once

#include <Eigen/Core>

#include "framework/leaf_system.h"

namespace handsim {

struct MatchStrikeOptions {
  Eigen::Vector3d surface_point = Eigen::Vector3d::Zero();    ///< [m], world
  Eigen::Vector3d surface_normal = Eigen::Vector3d::UnitZ();  ///< out of the box (normalised)
  double surface_offset = 0;         ///< [m], [-0.02, 0.02]: the surface moved along its normal
  double stiffness = 600;            ///< k [N/m], (0, 1e6]
  double damping = 0.5;              ///< c [N*s/m], [0, 1e4]
  double friction = 0.5;             ///< mu [1], [0, 2]
  double slip_speed = 1e-3;          ///< v_s [m/s], (0, 1]
  double break_force = 2.7;          ///< [N], (0, inf)
  double light_force = 1.0;          ///< [N], [0, inf)
  double ignition_distance = 0.015;  ///< [m], (0, inf)
  double period = 1e-3;              ///< [s] of the condition's samples, structural
};

/// Table 1's classes.
enum class MatchOutcome { kNotLit, kLit, kBroke, kBrokeAndLit };
/// "not lit", "lit", "broke", "broke and was lit" (Table 1's headings).
const char* MatchOutcomeName(MatchOutcome outcome);
/// The outcome from the flags of the output "condition".
MatchOutcome ClassifyMatch(bool lit, bool broken);

class MatchStrike final : public LeafSystem {
 public:
  /// Inputs "head_position" (3) [m] and "head_velocity" (3) [m/s] (world). Outputs "force" (3)
  /// [N], the surface's force on the head (direct feedthrough of both inputs); "normal_force"
  /// (1) [N]; "condition" (3) = [distance struck [m], lit (0/1), broken (0/1)], held between
  /// samples. Parameters as the options' fields of the same names, with their units and ranges;
  /// "surface_point" (3) [m], "surface_offset" [m] (out of the box: towards the head). Throws
  /// DiagramError for options outside their ranges.
  explicit MatchStrike(const MatchStrikeOptions& options = {});

  static constexpr int kStruck = 0, kLit = 1, kBroken = 2;

 private:
  double Penetration(const Context& context, double* rate) const;
  double NormalForce(const Context& context) const;
  void CalcForce(const Context& context, VectorView y) const;
  void CalcNormalForce(const Context& context, VectorView y) const;
  void CalcCondition(const Context& context, VectorView y) const;
  void Update(const Context& context, DiscreteValues* next) const;

  Eigen::Vector3d normal_;
  double period_;
  ParameterIndex point_, offset_, stiffness_, damping_, friction_, slip_speed_, break_force_,
      light_force_, ignition_distance_;
};

}  // namespace handsim
