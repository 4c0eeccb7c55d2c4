#include "plants/bullet/bullet_internal.h"

#include <algorithm>

namespace handsim::bullet_internal {

namespace {

// Bullet's default margin (0.04 m) is larger than a bolt; an inside margin of a thousandth of the
// smallest size keeps faces exact and rounds edges by an amount far below any penetration.
double InsideMargin(double smallest_size) { return std::min(0.04, 1e-3 * smallest_size); }

bool IsIdentity(const Pose& pose) {
  return pose.position.isZero(0) && pose.orientation.isApprox(Eigen::Quaterniond::Identity(), 0);
}

}  // namespace

std::unique_ptr<btConvexShape> MakeConvexShape(const ShapePiece& piece) {
  switch (piece.kind) {
    case ShapePiece::Kind::kSphere:
      return std::make_unique<btSphereShape>(piece.radius);
    case ShapePiece::Kind::kBox: {
      auto box = std::make_unique<btBoxShape>(ToBt(piece.half_extents));
      box->setMargin(InsideMargin(piece.half_extents.minCoeff()));
      return box;
    }
    case ShapePiece::Kind::kCylinder: {
      auto cylinder = std::make_unique<btCylinderShapeZ>(
          btVector3(piece.radius, piece.radius, piece.half_length));
      cylinder->setMargin(InsideMargin(std::min(piece.radius, piece.half_length)));
      return cylinder;
    }
    case ShapePiece::Kind::kConvexHull: {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const auto& v : piece.vertices) hull->addPoint(ToBt(v), false);
      hull->setMargin(0);  // a hull's margin would lie outside its faces
      hull->recalcLocalAabb();
      return hull;
    }
  }
  return nullptr;
}

btCollisionShape* BodyShapes::root() const {
  if (compound) return compound.get();
  return pieces.front().get();
}

BodyShapes MakeBodyShapes(const Shape& shape) {
  BodyShapes out;
  for (const ShapePiece& piece : shape.pieces) {
    out.pieces.push_back(MakeConvexShape(piece));
    out.piece_poses.push_back(ToBt(piece.pose));
  }
  if (shape.pieces.size() > 1 || !IsIdentity(shape.pieces.front().pose)) {
    out.compound = std::make_unique<btCompoundShape>(true, static_cast<int>(out.pieces.size()));
    for (size_t i = 0; i < out.pieces.size(); ++i)
      out.compound->addChildShape(out.piece_poses[i], out.pieces[i].get());
  }
  return out;
}

}  // namespace handsim::bullet_internal
