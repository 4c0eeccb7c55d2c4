#include "plants/bullet/shape.h"

#include <cmath>
#include <string>

#include "framework/check.h"
#include "framework/types.h"

namespace handsim {

namespace {

bool PositiveFinite(double x) { return std::isfinite(x) && x > 0; }

// Whether the points span a volume: some tetrahedron of them has a non-negligible volume
// relative to the cube of their extent.
bool SpansVolume(const std::vector<Eigen::Vector3d>& v) {
  if (v.size() < 4) return false;
  double extent = 0;
  for (const auto& p : v) extent = std::max(extent, (p - v[0]).norm());
  if (!(extent > 0)) return false;
  // The farthest point from v[0], then the farthest from that line, then from that plane.
  size_t b = 0;
  for (size_t i = 1; i < v.size(); ++i)
    if ((v[i] - v[0]).norm() > (v[b] - v[0]).norm()) b = i;
  const Eigen::Vector3d axis = (v[b] - v[0]).normalized();
  size_t c = 0;
  double best = -1;
  for (size_t i = 0; i < v.size(); ++i) {
    const double d = (v[i] - v[0]).cross(axis).norm();
    if (d > best) best = d, c = i;
  }
  const Eigen::Vector3d normal = (v[b] - v[0]).cross(v[c] - v[0]);
  if (!(normal.norm() > 1e-12 * extent * extent)) return false;
  double height = 0;
  for (const auto& p : v) height = std::max(height, std::abs((p - v[0]).dot(normal.normalized())));
  return height > 1e-9 * extent;
}

}  // namespace

Shape Shape::Sphere(double radius) {
  ShapePiece p;
  p.kind = ShapePiece::Kind::kSphere;
  p.radius = radius;
  return Shape().Add(p);
}

Shape Shape::Box(const Eigen::Vector3d& half_extents) {
  ShapePiece p;
  p.kind = ShapePiece::Kind::kBox;
  p.half_extents = half_extents;
  return Shape().Add(p);
}

Shape Shape::Cylinder(double radius, double half_length) {
  ShapePiece p;
  p.kind = ShapePiece::Kind::kCylinder;
  p.radius = radius;
  p.half_length = half_length;
  return Shape().Add(p);
}

Shape Shape::ConvexHull(std::vector<Eigen::Vector3d> vertices) {
  ShapePiece p;
  p.kind = ShapePiece::Kind::kConvexHull;
  p.vertices = std::move(vertices);
  return Shape().Add(p);
}

Shape& Shape::Add(ShapePiece piece, const Pose& pose) {
  // The piece's own pose composes with the one given here.
  const Pose inner = piece.pose;
  piece.pose.position = pose.position + pose.orientation * inner.position;
  piece.pose.orientation = pose.orientation * inner.orientation;
  pieces.push_back(std::move(piece));
  return *this;
}

void ValidateShape(const Shape& shape, const std::string& owner) {
  if (shape.pieces.empty()) throw DiagramError(owner + ": the shape has no pieces");
  for (size_t i = 0; i < shape.pieces.size(); ++i) {
    const ShapePiece& p = shape.pieces[i];
    const auto fail = [&](const std::string& why) {
      ThrowDiagramError(owner, "shape piece " + std::to_string(i) + " " + why);
    };
    switch (p.kind) {
      case ShapePiece::Kind::kSphere:
        if (!PositiveFinite(p.radius))
          fail("(sphere) needs radius > 0, got " + FormatNumber(p.radius));
        break;
      case ShapePiece::Kind::kBox:
        for (int k = 0; k < 3; ++k)
          if (!PositiveFinite(p.half_extents[k]))
            fail("(box) needs half_extents > 0, got " + FormatNumber(p.half_extents[k]));
        break;
      case ShapePiece::Kind::kCylinder:
        if (!PositiveFinite(p.radius) || !PositiveFinite(p.half_length))
          fail("(cylinder) needs radius > 0 and half_length > 0, got " + FormatNumber(p.radius) +
               " and " + FormatNumber(p.half_length));
        break;
      case ShapePiece::Kind::kConvexHull:
        for (const auto& v : p.vertices)
          if (!v.allFinite()) fail("(convex hull) has a vertex that is not finite");
        if (!SpansVolume(p.vertices))
          fail("(convex hull) needs at least 4 vertices that span a volume, got " +
               std::to_string(p.vertices.size()) + " vertices");
        break;
    }
    if (!p.pose.position.allFinite() || !(std::abs(p.pose.orientation.norm() - 1) < 1e-9))
      fail("needs a finite position and a unit quaternion");
  }
}

Pose PoseFromVector(const double* v) {
  Pose pose;
  pose.position = Eigen::Vector3d(v[0], v[1], v[2]);
  Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  const double n = q.norm();
  // An integrated quaternion drifts off the unit sphere; a zero one means "no rotation".
  pose.orientation = n > 0 ? Eigen::Quaterniond(q.coeffs() / n) : Eigen::Quaterniond::Identity();
  return pose;
}

void PoseToVector(const Pose& pose, double* v) {
  v[0] = pose.position.x();
  v[1] = pose.position.y();
  v[2] = pose.position.z();
  v[3] = pose.orientation.w();
  v[4] = pose.orientation.x();
  v[5] = pose.orientation.y();
  v[6] = pose.orientation.z();
}

}  // namespace handsim
