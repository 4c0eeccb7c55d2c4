// FingertipContact: spheres on a robot's fingertips against one object's shape, through
// plants/bullet's contact geometry (GJK/EPA) and compliant contact law: normal force from the
// penetration, Coulomb friction with a regularised stick. Per fingertip it gives the wrench for
// the robot plant's wrench input (at the fingertip frame's origin, the sphere's centre), the
// contact force and point (what a SynTouch fingertip reports), and the total wrench on the
// object about its centre of mass, for a FreeBody.
#pragma once

#include <string>
#include <vector>

#include "plants/bullet/compliant_contact_system.h"
#include "plants/bullet/contact_geometry.h"

namespace handsim {

struct FingertipContactOptions {
  std::vector<std::string> fingertips;  ///< names (the robot's fingertip links), one port each
  double tip_radius = 0.012;            ///< [m], > 0 (Allegro: 12 mm)
  Shape object = Shape::Sphere(0.03);   ///< in the object's frame (its centre of mass)
  CompliantContactParameters law;
};

class FingertipContact final : public CompliantContactSystem {
 public:
  /// Inputs, per fingertip T: "T_position" (3) [m] and "T_velocity" (6) [m/s, rad/s] (the robot
  /// plant's frame slices); then "object_pose" (7) [m; w, x, y, z] and "object_velocity" (6)
  /// (a FreeBody's outputs). Output "contacts" (10 per fingertip + 6), computed once per state,
  /// and its slices: "wrench_T" (6) [N, N*m] on the fingertip about its centre, "force_T" (3) [N]
  /// on the fingertip, "point_T" (3) [m] (the contact point; the sphere's centre when not
  /// touching), "normal_force_T" (1) [N]; "object_wrench" (6) on the object about its centre of
  /// mass. All world axes. Parameters: the contact law's (stiffness, damping,
  /// friction_coefficient, slip_velocity).
  explicit FingertipContact(const FingertipContactOptions& options);

 private:
  void CalcContacts(const Context& context, VectorView y) const;
  ContactGeometry geometry_;
  int num_tips_;
  int object_body_;
  std::vector<int> tip_bodies_;
};

}  // namespace handsim
