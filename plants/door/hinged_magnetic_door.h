// HingedMagneticDoor: paper 001's test-bed door (section IV, Fig 1): a door leaf on a hinge, held
// shut against its frame by an electromagnet of holding force F_door that the controller does not
// know. It stays shut while the hand pulls the handle with less than F_door and swings open once
// the pull exceeds it (the magnet's force falls off with the gap).
//
// The leaf turns by phi about the hinge; the handle, at `handle_radius` r_h from the hinge, moves
// by x = r_h phi along the pull direction (the handle's arc is taken as straight: over the 10 mm
// that count as open at r_h = 0.45 m, phi = 0.022 rad and the arc leaves the line by 0.1 mm). In
// the handle's coordinate, with the leaf's inertia about the hinge I and m = I / r_h^2:
//
//   m x'' = F_hand - F_mag(x) + F_frame(x, x') - (b / r_h^2) x',
//   F_mag = F_door / (1 + max(x, 0) / g)^2        (the magnet, gap scale g),
//   F_frame = max(0, -k_f x - c_f x'),  c_f = 2 sqrt(k_f m)   (the frame's stop, x < 0 only).
//
// At rest and shut the magnet presses the leaf into the frame: x = -F_door / k_f.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

struct HingedMagneticDoorOptions {
  /// F_door [N], in (0, 1000]: the magnet's force at zero gap (paper 001, Table I: 9.3-15.6 N).
  double holding_force = 9.3;
  /// [kg*m^2], > 0: the leaf about its hinge. Chosen: a 3 kg, 0.5 m wide test-bed leaf,
  /// m w^2 / 3 = 0.25 kg*m^2.
  double inertia = 0.25;
  /// r_h [m], > 0: hinge to handle. Chosen: 0.45 m, near the free edge of the 0.5 m leaf.
  double handle_radius = 0.45;
  /// g [m], > 0: the gap over which the magnet's force falls to a quarter. Chosen: 1 mm, the
  /// pole size of a small holding magnet.
  double magnet_gap_scale = 1e-3;
  /// k_f [N/m], > 0: the frame's stop (a rubber seal). Chosen: 1e5 N/m.
  double frame_stiffness = 1e5;
  /// b [N*m*s/rad], >= 0: the hinge's friction. Chosen: 0.2 N*m*s/rad.
  double hinge_damping = 0.2;
  /// [s], >= 0: the door is shut again every try_duration (each try of paper 001 starts with
  /// the door shut); 0 never.
  double try_duration = 0;
};

class HingedMagneticDoor final : public LeafSystem {
 public:
  /// Input "handle_force" (1) [N]: the hand's force on the handle along the pull (opening)
  /// direction. Output "handle" (2): the handle's position x [m] (0 at the frame, > 0 open) and
  /// velocity [m/s]. Parameters "holding_force" [N], "inertia" [kg*m^2], "handle_radius" [m],
  /// "magnet_gap_scale" [m], "frame_stiffness" [N/m], "hinge_damping" [N*m*s/rad]. Throws
  /// DiagramError naming the option out of range.
  explicit HingedMagneticDoor(const HingedMagneticDoorOptions& options);

  /// The handle's acceleration [m/s^2] at position x [m], velocity v [m/s] and hand force [N].
  double HandleAcceleration(const Context& context, double x, double v, double force) const;

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcHandle(const Context& context, VectorView y) const;
  void Shut(const Context& context, State* state) const;

  ParameterIndex holding_, inertia_, radius_, gap_, frame_, damping_;
};

}  // namespace handsim
