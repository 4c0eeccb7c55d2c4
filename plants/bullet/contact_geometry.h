// ContactGeometry: the geometry world of continuous-time plants. It holds bodies made of convex
// Bullet shapes and, for poses given with each query (taken from a plant's state), returns the
// contact points, normals and penetration depths -- Bullet's GJK/EPA (btGjkEpaSolver2) on every
// pair of convex pieces whose bounding boxes overlap. No Bullet dynamics and no Bullet collision
// world are involved.
//
// Why not a btCollisionWorld: its dispatcher, pair cache and algorithm pools change on every
// query, so one world could not serve several Contexts at once, and a query would depend on what
// the previous ones left behind. Here the shapes are immutable after construction and each query
// is a pure, const function of the poses: safe at any state an integrator tries (finite-difference
// Jacobians see a deterministic function), from any number of threads, and it allocates nothing.
//
// One contact point per pair of convex pieces: the deepest point that GJK/EPA finds. A flat face
// resting on a flat face therefore gives one point per piece pair, somewhere on the touching area;
// compliant laws built on it act per piece pair (see compliant_contact.h).
#pragma once

#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "plants/bullet/shape.h"

namespace handsim {

struct ContactPoint {
  int body_a = -1, body_b = -1;                       ///< the two bodies of the query, as passed
  int piece_a = -1, piece_b = -1;                     ///< which convex pieces touch
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< world [m], midway between the surfaces
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< world, unit: moves a out of b
  double depth = 0;                                   ///< penetration [m], > 0
};

class ContactGeometry {
 public:
  ContactGeometry();
  ~ContactGeometry();
  ContactGeometry(ContactGeometry&&) noexcept;
  ContactGeometry& operator=(ContactGeometry&&) noexcept;
  ContactGeometry(const ContactGeometry&) = delete;
  ContactGeometry& operator=(const ContactGeometry&) = delete;

  /// Adds a body; returns its index. Throws DiagramError for an invalid shape.
  int AddBody(std::string name, const Shape& shape);
  int num_bodies() const;
  const std::string& body_name(int body) const;
  int num_pieces(int body) const;

  /// Calls visit(const ContactPoint&) for every penetrating pair of pieces of bodies a and b at
  /// the given world poses, in a fixed order (pieces of b outer, of a inner). Allocation-free.
  /// Returns the number of piece pairs where GJK/EPA failed (then treated as not touching).
  template <class Visit>
  int ForEachContact(int a, const Pose& pose_a, int b, const Pose& pose_b, Visit&& visit) const {
    using V = std::remove_reference_t<Visit>;
    return Query(
        a, pose_a, b, pose_b,
        [](const ContactPoint& c, const void* f) { (*static_cast<const V*>(f))(c); }, &visit);
  }
  /// The same contacts in a vector (allocates; for tests and maps).
  std::vector<ContactPoint> FindContacts(int a, const Pose& pose_a, int b,
                                         const Pose& pose_b) const;

 private:
  using Visitor = void (*)(const ContactPoint&, const void*);
  int Query(int a, const Pose& pose_a, int b, const Pose& pose_b, Visitor visit,
            const void* user) const;
  void CheckBody(int body) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace handsim
