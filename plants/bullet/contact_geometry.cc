#include "plants/bullet/contact_geometry.h"

#include <BulletCollision/CollisionShapes/btConvexPolyhedron.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>

#include <algorithm>

#include "framework/types.h"
#include "plants/bullet/bullet_internal.h"

namespace handsim {

using bullet_internal::FromBt;
using bullet_internal::ToBt;

struct ContactGeometry::Impl {
  struct Body {
    std::string name;
    bullet_internal::BodyShapes shapes;
    // Per piece, its face planes n . x + d = 0 (outward n, piece frame) for a box or hull, none
    // for curved pieces: they give a cheap separating-axis test before GJK.
    std::vector<std::vector<btVector4>> planes;
  };
  std::vector<Body> bodies;
};

namespace {

std::vector<btVector4> FacePlanes(const ShapePiece& piece, btConvexShape* shape) {
  std::vector<btVector4> planes;
  if (piece.kind == ShapePiece::Kind::kBox) {
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {-1.0, 1.0}) {
        btVector3 n(0, 0, 0);
        n[axis] = sign;
        planes.emplace_back(n.x(), n.y(), n.z(), -piece.half_extents[axis]);
      }
  } else if (piece.kind == ShapePiece::Kind::kConvexHull) {
    auto* hull = static_cast<btConvexHullShape*>(shape);
    hull->initializePolyhedralFeatures();
    const btConvexPolyhedron* polyhedron = hull->getConvexPolyhedron();
    if (polyhedron == nullptr) return planes;
    for (int f = 0; f < polyhedron->m_faces.size(); ++f) {
      const btScalar* p = polyhedron->m_faces[f].m_plane;
      btVector4 plane(p[0], p[1], p[2], p[3]);
      // The test needs outward normals: every vertex on the plane's inner side.
      double above = -kInfinity, below = kInfinity;
      for (const auto& v : piece.vertices) {
        const double side = plane.x() * v.x() + plane.y() * v.y() + plane.z() * v.z() + plane.w();
        above = std::max(above, side);
        below = std::min(below, side);
      }
      if (above > -below) plane = btVector4(-plane.x(), -plane.y(), -plane.z(), -plane.w());
      planes.push_back(plane);
    }
  }
  return planes;
}

}  // namespace

ContactGeometry::ContactGeometry() : impl_(std::make_unique<Impl>()) {}
ContactGeometry::~ContactGeometry() = default;
ContactGeometry::ContactGeometry(ContactGeometry&&) noexcept = default;
ContactGeometry& ContactGeometry::operator=(ContactGeometry&&) noexcept = default;

int ContactGeometry::AddBody(std::string name, const Shape& shape) {
  ValidateShape(shape, "ContactGeometry body '" + name + "'");
  Impl::Body body{std::move(name), bullet_internal::MakeBodyShapes(shape), {}};
  for (size_t i = 0; i < shape.pieces.size(); ++i)
    body.planes.push_back(FacePlanes(shape.pieces[i], body.shapes.pieces[i].get()));
  impl_->bodies.push_back(std::move(body));
  return num_bodies() - 1;
}

int ContactGeometry::num_bodies() const { return static_cast<int>(impl_->bodies.size()); }

void ContactGeometry::CheckBody(int body) const {
  if (body < 0 || body >= num_bodies())
    throw DiagramError("ContactGeometry: no body " + std::to_string(body) + " (there are " +
                       std::to_string(num_bodies()) + ")");
}

const std::string& ContactGeometry::body_name(int body) const {
  CheckBody(body);
  return impl_->bodies[body].name;
}

int ContactGeometry::num_pieces(int body) const {
  CheckBody(body);
  return static_cast<int>(impl_->bodies[body].shapes.pieces.size());
}

namespace {

bool Overlap(const btVector3& min0, const btVector3& max0, const btVector3& min1,
             const btVector3& max1) {
  return min0.x() <= max1.x() && min1.x() <= max0.x() && min0.y() <= max1.y() &&
         min1.y() <= max0.y() && min0.z() <= max1.z() && min1.z() <= max0.z();
}

// Whether a face plane of piece b (world transform tb) has all of piece a outside it: then the
// pieces are apart and GJK is not needed. Bullet's supporting vertex includes a's margin.
bool SeparatedByFace(const btConvexShape* a, const btTransform& ta,
                     const std::vector<btVector4>& b_planes, const btTransform& tb) {
  for (const btVector4& plane : b_planes) {
    const btVector3 n = tb.getBasis() * btVector3(plane.x(), plane.y(), plane.z());
    const btScalar d = plane.w() - n.dot(tb.getOrigin());
    const btVector3 deepest = ta(a->localGetSupportingVertex(-n * ta.getBasis()));
    if (n.dot(deepest) + d > 0) return true;
  }
  return false;
}

// The contact of two convex pieces, if they penetrate. Returns -1 if GJK or EPA failed, 1 for a
// contact, 0 for none. EPA on the full shapes gives the depth; GJK's distance between the cores
// (the shapes without their margins) comes first when a piece is a sphere, whose core is a point
// so that GJK is exact and fast where EPA would have to approximate a curved surface.
int PieceContact(const btConvexShape* sa, const btTransform& ta, const btConvexShape* sb,
                 const btTransform& tb, bool try_distance, ContactPoint* c) {
  btVector3 guess = tb.getOrigin() - ta.getOrigin();
  if (guess.length2() < SIMD_EPSILON) guess = btVector3(1, 0, 0);
  btGjkEpaSolver2::sResults r;
  if (try_distance) {
    if (btGjkEpaSolver2::Distance(sa, ta, sb, tb, guess, r)) {
      const btScalar ma = sa->getMargin(), mb = sb->getMargin();
      const btVector3 apart = r.witnesses[0] - r.witnesses[1];
      const btScalar length = apart.length();
      const btScalar distance = length - ma - mb;
      if (!(distance < 0)) return 0;
      if (!(length > 0)) return -1;
      const btVector3 n = apart / length;
      const btVector3 on_a = r.witnesses[0] - n * ma, on_b = r.witnesses[1] + n * mb;
      c->normal = FromBt(n);
      c->point = FromBt(0.5 * (on_a + on_b));
      c->depth = -distance;
      return 1;
    }
    if (r.status != btGjkEpaSolver2::sResults::Penetrating) return -1;
  }
  // GJK on the full shapes decides whether they overlap at all; EPA then gives the depth.
  if (!btGjkEpaSolver2::Penetration(sa, ta, sb, tb, guess, r, true))
    return r.status == btGjkEpaSolver2::sResults::Separated ? 0 : -1;
  // witnesses[0] is a's deepest point inside b, witnesses[1] the nearest point of b's surface:
  // moving a by their difference separates the pieces.
  const btVector3 out = r.witnesses[1] - r.witnesses[0];
  const btScalar depth = out.length();
  if (!(depth > 0)) return 0;
  c->normal = FromBt(out / depth);
  c->point = FromBt(0.5 * (r.witnesses[0] + r.witnesses[1]));
  c->depth = depth;
  return 1;
}

}  // namespace

int ContactGeometry::Query(int a, const Pose& pose_a, int b, const Pose& pose_b, Visitor visit,
                           const void* user) const {
  CheckBody(a);
  CheckBody(b);
  const bullet_internal::BodyShapes& A = impl_->bodies[a].shapes;
  const bullet_internal::BodyShapes& B = impl_->bodies[b].shapes;
  const btTransform ta = ToBt(pose_a), tb = ToBt(pose_b);
  btVector3 a_min, a_max;
  A.root()->getAabb(ta, a_min, a_max);
  int failures = 0;
  ContactPoint c;
  c.body_a = a;
  c.body_b = b;
  for (size_t j = 0; j < B.pieces.size(); ++j) {
    const btTransform tbj = tb * B.piece_poses[j];
    btVector3 b_min, b_max;
    B.pieces[j]->getAabb(tbj, b_min, b_max);
    if (!Overlap(a_min, a_max, b_min, b_max)) continue;
    for (size_t i = 0; i < A.pieces.size(); ++i) {
      const btTransform tai = ta * A.piece_poses[i];
      btVector3 ai_min, ai_max;
      A.pieces[i]->getAabb(tai, ai_min, ai_max);
      if (!Overlap(ai_min, ai_max, b_min, b_max)) continue;
      if (SeparatedByFace(A.pieces[i].get(), tai, impl_->bodies[b].planes[j], tbj) ||
          SeparatedByFace(B.pieces[j].get(), tbj, impl_->bodies[a].planes[i], tai))
        continue;
      const bool sphere = A.pieces[i]->getShapeType() == SPHERE_SHAPE_PROXYTYPE ||
                          B.pieces[j]->getShapeType() == SPHERE_SHAPE_PROXYTYPE;
      const int found = PieceContact(A.pieces[i].get(), tai, B.pieces[j].get(), tbj, sphere, &c);
      if (found < 0) ++failures;
      if (found <= 0) continue;
      c.piece_a = static_cast<int>(i);
      c.piece_b = static_cast<int>(j);
      visit(c, user);
    }
  }
  return failures;
}

std::vector<ContactPoint> ContactGeometry::FindContacts(int a, const Pose& pose_a, int b,
                                                        const Pose& pose_b) const {
  std::vector<ContactPoint> out;
  ForEachContact(a, pose_a, b, pose_b, [&out](const ContactPoint& c) { out.push_back(c); });
  return out;
}

}  // namespace handsim
