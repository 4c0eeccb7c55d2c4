// Internal to plants/bullet (included only by its .cc files; needs Bullet's include path and
// BT_USE_DOUBLE_PRECISION): conversions between handsim's shape and pose types and Bullet's.
#pragma once

#include <btBulletCollisionCommon.h>

#include <memory>
#include <vector>

#include "plants/bullet/shape.h"

namespace handsim::bullet_internal {

static_assert(sizeof(btScalar) == sizeof(double),
              "plants/bullet is built against Bullet's double-precision libraries");

inline btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d FromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
inline btQuaternion ToBt(const Eigen::Quaterniond& q) {
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
inline Eigen::Quaterniond FromBt(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}
inline btTransform ToBt(const Pose& pose) {
  return btTransform(ToBt(pose.orientation), ToBt(pose.position));
}
inline Pose FromBt(const btTransform& t) {
  Pose pose;
  pose.position = FromBt(t.getOrigin());
  pose.orientation = FromBt(t.getRotation());
  return pose;
}

/// A convex Bullet shape for one piece. Collision margins: a sphere's is its radius (exact); a
/// box's and a cylinder's lie inside the shape (exact faces, edges rounded by 1e-3 of the smallest
/// size); a hull gets none, since Bullet adds a hull's margin outside its faces.
std::unique_ptr<btConvexShape> MakeConvexShape(const ShapePiece& piece);

/// The Bullet shapes of one body: its convex pieces and, for more than one piece, a compound
/// holding them. root() is what a rigid body or collision object uses.
struct BodyShapes {
  std::vector<std::unique_ptr<btConvexShape>> pieces;
  std::vector<btTransform> piece_poses;  ///< in the body frame
  std::unique_ptr<btCompoundShape> compound;
  btCollisionShape* root() const;
};
BodyShapes MakeBodyShapes(const Shape& shape);

}  // namespace handsim::bullet_internal
