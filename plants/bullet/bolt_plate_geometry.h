// The grooved bolt and the holed plate of paper 000 as convex pieces: a cylindrical bolt with a
// key along its side, and a square plate whose hole has a matching keyway (slot), the plate around
// the hole cut into convex prisms. The bolt fits the hole only when the key faces the slot.
//
// Frames. Plate: origin at the hole centre on the top surface, z up, the plate fills
// -plate_thickness <= z <= 0, the slot opens along +x. Bolt: origin at the centre of its tip (the
// bottom face), axis along +z, the key along +x. With the bolt frame at (x, y, z) and turned by
// theta about z, the key faces the slot when theta = 0 (mod 2 pi).
#pragma once

#include <string>

#include "plants/bullet/shape.h"

namespace handsim {

struct BoltPlateGeometry {
  double bolt_radius = 0.005;      ///< [m] radius of the bolt's cylinder
  double bolt_length = 0.03;       ///< [m] the key runs along the whole length
  double key_width = 0.002;        ///< [m] tangential width of the key, < 2 bolt_radius
  double key_height = 0.001;       ///< [m] how far the key stands out of the cylinder
  double hole_radius = 0.0055;     ///< [m] > bolt_radius: the radial clearance is the difference
  double slot_width = 0.0026;      ///< [m] > key_width, < 2 hole_radius
  double slot_depth = 0.0015;      ///< [m] beyond hole_radius; hole_radius + slot_depth > key reach
  double plate_thickness = 0.008;  ///< [m]
  double plate_half_width = 0.03;  ///< [m] half the side of the square plate
  int segments = 32;               ///< convex segments around the hole, [8, 1024]

  /// hole_radius - bolt_radius: the largest offset at which the bare cylinder fits the hole.
  double clearance() const { return hole_radius - bolt_radius; }
  /// bolt_radius + key_height: the key's radial reach.
  double key_reach() const { return bolt_radius + key_height; }
};

/// Throws DiagramError naming `owner`, the size and what is allowed, if a size is zero, negative
/// or not finite, the key is as wide as the bolt or wider, the bolt is as wide as the hole or
/// wider, the key does not fit the slot, the slot is wider than the hole, or the hole and slot do
/// not fit in the plate.
void ValidateBoltPlateGeometry(const BoltPlateGeometry& g, const std::string& owner);

/// The bolt: an exact cylinder (z from 0 to bolt_length) and a box key, in the bolt frame.
Shape MakeBoltShape(const BoltPlateGeometry& g);

/// The plate: convex prisms in the plate frame -- an inner ring of `segments` pieces between the
/// hole and a circle beyond the slot, split where the slot cuts them, and an outer ring out to the
/// square's edge. The hole polygon circumscribes the hole circle, so the bolt's cylinder fits
/// wherever its offset is below clearance().
Shape MakePlateShape(const BoltPlateGeometry& g);

}  // namespace handsim
