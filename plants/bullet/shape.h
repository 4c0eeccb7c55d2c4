// Shapes for the Bullet-backed contact geometry and rigid-body worlds, described without Bullet
// types: a body's shape is a list of convex pieces (sphere, box, cylinder, convex hull), each at a
// pose in the body frame. plants/bullet turns them into Bullet shapes internally, so that nothing
// that includes this header needs Bullet's include path.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace handsim {

/// A rigid transform: where a frame is and how it is turned, relative to a parent frame.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               ///< [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< unit quaternion
};

/// One convex piece of a body, in the body frame.
struct ShapePiece {
  enum class Kind { kSphere, kBox, kCylinder, kConvexHull };
  Kind kind = Kind::kSphere;
  double radius = 0;                                       ///< sphere, cylinder [m]
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< box [m]
  double half_length = 0;                                  ///< cylinder, along its local z [m]
  std::vector<Eigen::Vector3d> vertices;                   ///< convex hull, in the piece frame [m]
  Pose pose;                                               ///< the piece frame in the body frame
};

/// A body's collision shape: the union of its convex pieces.
struct Shape {
  std::vector<ShapePiece> pieces;

  static Shape Sphere(double radius);
  static Shape Box(const Eigen::Vector3d& half_extents);
  /// A cylinder along the body's z axis, centred on the origin.
  static Shape Cylinder(double radius, double half_length);
  static Shape ConvexHull(std::vector<Eigen::Vector3d> vertices);
  /// Appends a piece at `pose` (in the body frame) and returns *this.
  Shape& Add(ShapePiece piece, const Pose& pose = {});
};

/// Throws DiagramError naming `owner` and the piece if a size is not finite and positive, a hull
/// has fewer than 4 vertices or no volume, or a piece's orientation is not a unit quaternion.
void ValidateShape(const Shape& shape, const std::string& owner);

/// A pose as the 7 numbers handsim ports carry: [x, y, z, qw, qx, qy, qz].
Pose PoseFromVector(const double* xyz_wxyz);
void PoseToVector(const Pose& pose, double* xyz_wxyz);

}  // namespace handsim
