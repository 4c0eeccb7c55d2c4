// BulletContactForce: contact wrenches for continuous-time plants. The poses and twists of the
// moving bodies come in on input ports (from the plants' states); the block finds their contacts
// with each other and with fixed bodies in a ContactGeometry and applies the compliant law of
// compliant_contact.h. Each evaluation is a pure function of the inputs and parameters.
// Contact layers are thin (a penetration of F / k): give adaptive integrators a max_step below
// (F / k) / (approach speed), or a fast body can step over the contact in one step.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/leaf_system.h"
#include "plants/bullet/compliant_contact_system.h"
#include "plants/bullet/contact_geometry.h"

namespace handsim {

struct ContactBody {
  std::string name;    ///< names the body's ports; letters, digits and '_'
  Shape shape;         ///< in the body frame
  bool fixed = false;  ///< a fixed body has no ports and stays at `pose`
  Pose pose;           ///< world pose of a fixed body
};

class BulletContactForce final : public CompliantContactSystem {
 public:
  /// For each moving body <n> (in the order given): inputs "<n>_pose" (7) [m, unit quaternion
  /// w x y z], world frame, and "<n>_twist" (6) [m/s, rad/s]: the velocity of the body-frame
  /// origin and the angular velocity, world frame; output "<n>_wrench" (6) [N, N*m]: the total
  /// contact force on the body and its moment about the body-frame origin, world frame (direct
  /// feedthrough). Parameters "stiffness" [N/m] (0, 1e12], "damping" [N*s/m] [0, 1e9],
  /// "friction_coefficient" [1] [0, 10], "slip_velocity" [m/s] (0, 10]: the law of
  /// compliant_contact.h. Throws DiagramError for no moving body, a repeated or bad name, or an
  /// invalid shape.
  explicit BulletContactForce(std::vector<ContactBody> bodies,
                              const CompliantContactParameters& law = {});

  const ContactGeometry& geometry() const { return *geometry_; }
  int num_moving_bodies() const { return static_cast<int>(moving_.size()); }

 private:
  void CalcWrench(int moving, const Context& context, VectorView wrench) const;

  std::shared_ptr<const ContactGeometry> geometry_;
  std::vector<int> moving_;                ///< geometry body index of each moving body
  std::vector<InputPortIndex> pose_port_;  ///< per geometry body: its pose input, invalid if fixed
  std::vector<InputPortIndex> twist_port_;
  std::vector<Pose> fixed_pose_;  ///< per geometry body
};

}  // namespace handsim
