#include "plants/bullet/bolt_plate_geometry.h"

#include <cmath>
#include <string>

#include "framework/check.h"
#include "framework/types.h"

namespace handsim {

namespace {

using Polygon = std::vector<Eigen::Vector2d>;

std::string Metres(double x) { return FormatNumber(x) + " m"; }

// Keeps the part of the convex polygon where a . p <= c (one Sutherland-Hodgman pass).
Polygon Clip(const Polygon& poly, const Eigen::Vector2d& a, double c) {
  Polygon out;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % n];
    const double dp = a.dot(p) - c, dq = a.dot(q) - c;
    if (dp <= 0) out.push_back(p);
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
  }
  return out;
}

double Area(const Polygon& poly) {
  double twice = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * twice;
}

// Drops vertices that coincide with their predecessor (clipping through a vertex makes them).
Polygon Simplify(const Polygon& poly, double tolerance) {
  Polygon out;
  for (const auto& p : poly)
    if (out.empty() || (p - out.back()).norm() > tolerance) out.push_back(p);
  while (out.size() > 1 && (out.front() - out.back()).norm() <= tolerance) out.pop_back();
  return out;
}

ShapePiece Prism(const Polygon& poly, double thickness) {
  ShapePiece piece;
  piece.kind = ShapePiece::Kind::kConvexHull;
  for (const auto& p : poly) {
    piece.vertices.emplace_back(p.x(), p.y(), 0.0);
    piece.vertices.emplace_back(p.x(), p.y(), -thickness);
  }
  return piece;
}

}  // namespace

void ValidateBoltPlateGeometry(const BoltPlateGeometry& g, const std::string& owner) {
  const std::pair<const char*, double> sizes[] = {{"bolt_radius", g.bolt_radius},
                                                  {"bolt_length", g.bolt_length},
                                                  {"key_width", g.key_width},
                                                  {"key_height", g.key_height},
                                                  {"hole_radius", g.hole_radius},
                                                  {"slot_width", g.slot_width},
                                                  {"slot_depth", g.slot_depth},
                                                  {"plate_thickness", g.plate_thickness},
                                                  {"plate_half_width", g.plate_half_width}};
  for (const auto& [name, value] : sizes)
    HANDSIM_THROW_UNLESS(std::isfinite(value) && value > 0, owner,
                         name + std::string(" = ") + Metres(value) +
                             " is not allowed: every size must be finite and > 0");
  const auto refuse = [&](const std::string& why) { ThrowDiagramError(owner, why); };
  if (g.segments < 8 || g.segments > 1024)
    refuse("segments = " + std::to_string(g.segments) + " is not allowed: use 8 to 1024");
  if (g.key_width >= 2 * g.bolt_radius)
    refuse("key_width = " + Metres(g.key_width) +
           " is not allowed: the key must be narrower than the bolt's diameter 2 * bolt_radius = " +
           Metres(2 * g.bolt_radius));
  if (g.bolt_radius >= g.hole_radius)
    refuse("bolt_radius = " + Metres(g.bolt_radius) +
           " is not allowed: the bolt must be narrower than the hole, hole_radius = " +
           Metres(g.hole_radius));
  if (g.slot_width >= 2 * g.hole_radius)
    refuse("slot_width = " + Metres(g.slot_width) +
           " is not allowed: the slot must be narrower than the hole's diameter " +
           Metres(2 * g.hole_radius));
  if (g.key_width >= g.slot_width)
    refuse("key_width = " + Metres(g.key_width) +
           " is not allowed: the key must be narrower than the slot, slot_width = " +
           Metres(g.slot_width));
  if (g.key_reach() <= g.hole_radius)
    refuse("key_height = " + Metres(g.key_height) +
           " is not allowed: the key must reach beyond the hole (bolt_radius + key_height > "
           "hole_radius = " +
           Metres(g.hole_radius) + "), or it would never meet the plate");
  if (g.key_reach() >= g.hole_radius + g.slot_depth)
    refuse("slot_depth = " + Metres(g.slot_depth) +
           " is not allowed: the slot must reach beyond the key, hole_radius + slot_depth > "
           "bolt_radius + key_height = " +
           Metres(g.key_reach()));
  const double slot_end = g.hole_radius + g.slot_depth;
  const double ring = (slot_end + 0.5 * g.hole_radius) / std::cos(M_PI / g.segments);
  if (ring >= 0.9 * g.plate_half_width)
    refuse("plate_half_width = " + Metres(g.plate_half_width) +
           " is not allowed: the hole and its slot need plate_half_width > " + Metres(ring / 0.9));
}

Shape MakeBoltShape(const BoltPlateGeometry& g) {
  ValidateBoltPlateGeometry(g, "MakeBoltShape");
  const double half = 0.5 * g.bolt_length;
  Pose centre;
  centre.position = Eigen::Vector3d(0, 0, half);
  Shape bolt;
  ShapePiece cylinder;
  cylinder.kind = ShapePiece::Kind::kCylinder;
  cylinder.radius = g.bolt_radius;
  cylinder.half_length = half;
  bolt.Add(cylinder, centre);
  // The key's inner face lies well inside the cylinder so that the two pieces leave no gap.
  const double x_in =
      0.5 * std::sqrt(g.bolt_radius * g.bolt_radius - 0.25 * g.key_width * g.key_width);
  const double x_out = g.key_reach();
  ShapePiece key;
  key.kind = ShapePiece::Kind::kBox;
  key.half_extents = Eigen::Vector3d(0.5 * (x_out - x_in), 0.5 * g.key_width, half);
  Pose key_pose;
  key_pose.position = Eigen::Vector3d(0.5 * (x_in + x_out), 0, half);
  bolt.Add(key, key_pose);
  return bolt;
}

Shape MakePlateShape(const BoltPlateGeometry& g) {
  ValidateBoltPlateGeometry(g, "MakePlateShape");
  const int n = g.segments;
  const double w = g.plate_half_width;
  const double slot_end = g.hole_radius + g.slot_depth;
  const double ring = slot_end + 0.5 * g.hole_radius;  // inscribed radius of the inner ring's rim
  const double half_slot = 0.5 * g.slot_width;
  const double tolerance = 1e-9 * g.hole_radius;
  const double min_area = 1e-8 * g.hole_radius * g.hole_radius;
  const Polygon square = {{-w, -w}, {w, -w}, {w, w}, {-w, w}};
  Shape plate;
  const auto add = [&](const Polygon& poly) {
    const Polygon p = Simplify(poly, tolerance);
    if (p.size() >= 3 && Area(p) > min_area) plate.pieces.push_back(Prism(p, g.plate_thickness));
  };
  // Segment i spans the angles [phi_i, phi_i+1]; segment 0 is centred on the slot's axis (+x).
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * (i - 0.5) / n, a1 = 2 * M_PI * (i + 0.5) / n;
    const double am = 0.5 * (a0 + a1);
    const Eigen::Vector2d d0(std::cos(a0), std::sin(a0)), d1(std::cos(a1), std::sin(a1));
    const Eigen::Vector2d mid(std::cos(am), std::sin(am));
    Polygon wedge = Clip(square, Eigen::Vector2d(d0.y(), -d0.x()), 0);  // left of ray a0
    wedge = Clip(wedge, Eigen::Vector2d(-d1.y(), d1.x()), 0);           // right of ray a1
    // Inner ring piece: between the hole's edge (tangent to the hole circle) and the rim.
    Polygon inner = Clip(Clip(wedge, -mid, -g.hole_radius), mid, ring);
    // Outer ring piece: from the rim out to the square.
    add(Clip(wedge, -mid, -ring));
    // The slot {0 <= x <= slot_end, |y| <= slot_width / 2} is cut out of the inner pieces it
    // crosses: the rest of such a piece is three convex parts (beside, beside, beyond the slot).
    Polygon in_slot =
        Clip(Clip(inner, Eigen::Vector2d(0, 1), half_slot), Eigen::Vector2d(0, -1), half_slot);
    in_slot = Clip(Clip(in_slot, Eigen::Vector2d(1, 0), slot_end), Eigen::Vector2d(-1, 0), 0);
    if (Simplify(in_slot, tolerance).size() < 3 || Area(in_slot) <= min_area) {
      add(inner);
      continue;
    }
    add(Clip(inner, Eigen::Vector2d(0, -1), -half_slot));  // y >= half_slot
    add(Clip(inner, Eigen::Vector2d(0, 1), -half_slot));   // y <= -half_slot
    const Polygon band =
        Clip(Clip(inner, Eigen::Vector2d(0, 1), half_slot), Eigen::Vector2d(0, -1), half_slot);
    add(Clip(band, Eigen::Vector2d(-1, 0), -slot_end));  // x >= slot_end
    add(Clip(band, Eigen::Vector2d(1, 0), 0));           // x <= 0
  }
  return plate;
}

}  // namespace handsim
