// GraspedObject: a sphere held by a BERUL fingertip (paper 003, Fig 7: rubber ball, spongy ball,
// balloon) and the normal contact force it exerts on the fingertip pad, computed from the radial
// coordinate r that the finger block outputs. The force is what the pressure sensor measures.
//
// Contact law (a Hunt-Crossley form, written with a secant stiffness so that k has the unit N/m
// whatever the exponent):
//   delta = R + pad_radius - r                              penetration [m]
//   delta_dot = -r_dot                                      penetration rate [m/s]
//   F = max(0, k * delta_ref * (delta / delta_ref)^n * (1 + d * delta_dot))   for delta > 0
//   F = 0                                                   for delta <= 0
// F(delta_ref) = k * delta_ref for a static contact. With n >= 1 the force and its slope are
// continuous at first touch (F = 0 there even at impact speed), so integrators need no event; the
// max() removes the pulling a withdrawing finger would otherwise feel (delta_dot < -1/d).
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

struct GraspedObjectParameters {
  double radius = 0.04;                  ///< R [m], (0, 1]: the object's radius
  double pad_radius = 0.008;             ///< [m], [0, 0.1]: the fingertip pad's radius (chosen)
  double stiffness = 1e4;                ///< k [N/m], (0, 1e8]: F / delta at delta_ref, static
  double reference_penetration = 0.001;  ///< delta_ref [m], (0, 0.1]
  double exponent = 1.5;                 ///< n [1], [1, 3]: 1.5 is Hertz, 1 a linear spring
  double damping = 6.0;                  ///< d [s/m], [0, 1e4]: Hunt-Crossley damping factor
};

/// The contact law above: normal force [N] for penetration `delta` [m] and its rate [m/s].
/// Allocation-free; used by the block and available to controllers and tests.
double ContactForce(const GraspedObjectParameters& p, double delta, double delta_dot);
/// The static penetration [m] under a normal force `force` [N] (the inverse of the law at
/// delta_dot = 0): delta_ref * (force / (k * delta_ref))^(1/n); 0 for force <= 0.
double StaticPenetration(const GraspedObjectParameters& p, double force);

class GraspedObject final : public LeafSystem {
 public:
  /// Inputs "r" (1) [m], the fingertip's distance from the object centre in the finger plane,
  /// and "r_dot" (1) [m/s]; output "force" (1) [N] >= 0, pushing the fingertip out of the object
  /// (along +r), direct feedthrough of both inputs. Parameters "radius" [m], "pad_radius" [m],
  /// "stiffness" [N/m], "reference_penetration" [m], "exponent" [1], "damping" [s/m], ranges as
  /// in GraspedObjectParameters. Throws DiagramError for a value outside its range.
  explicit GraspedObject(const GraspedObjectParameters& p = {});

  /// The parameters as set in `context`.
  GraspedObjectParameters GetParameters(const Context& context) const;

 private:
  void CalcForce(const Context& context, VectorView y) const;
  ParameterIndex radius_, pad_radius_, stiffness_, reference_penetration_, exponent_, damping_;
};

// The three objects of paper 003's experiments. Diameters are the paper's (8, 6, 7 cm); the paper
// gives no stiffness, so k, n and d are chosen -- see the .cc for what they rest on. At equal
// penetration above 10 um (forces above ~1 mN) the order is rubber > spongy > balloon.
/// Hard rubber ball, diameter 8 cm: Hertzian (n = 1.5), k = 1e4 N/m at 1 mm.
GraspedObjectParameters RubberBallParameters();
/// Hard spongy (foam) ball, diameter 6 cm: Hertzian (n = 1.5), k = 1e3 N/m at 1 mm.
GraspedObjectParameters SpongyBallParameters();
/// Soft balloon, diameter 7 cm: linear membrane (n = 1), k = 1e2 N/m.
GraspedObjectParameters BalloonParameters();

}  // namespace handsim
