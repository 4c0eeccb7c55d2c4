// Paper 002's object workspace (section IV.A, Fig 3, eq 10), simulated. The paper back-drives
// the fingers of the Allegro hand holding an object and fits a GMM to the poses the object's
// virtual frame took; a pose is inside the workspace when its likelihood is above the threshold
// that covers about 95 % of the demonstration. Here the demonstrator is a random walk of the held
// object's pose (its velocity an Ornstein-Uhlenbeck process), the fingertips stay where they hold
// the object, and the fingers follow by inverse kinematics within the joint limits and a contact
// cone: a step the fingers cannot follow is where the demonstrator feels the hand's limit, and
// turns back. The study "allegro_workspace" learns the GMM from demonstrations of growing length
// and measures how much of a second, held-out demonstration it covers.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plants/robots/robot_model.h"

namespace handsim {

/// A held object's pose relative to the start of the grasp: the position of the fingertips'
/// centroid [m] (hand base frame) and the rotation vector [rad] of the object's orientation
/// relative to its start (base frame axes).
using ObjectPose = Eigen::Matrix<double, 6, 1>;

/// Three fingertips fixed on a held object: the grasp's start q0 fixes where they are on it.
/// Each contact is a point on the object and on the fingertip, and the fingertip may turn
/// against the object only within a cone: the object's inward normal at the contact (fixed in
/// the object; at q0 towards the fingertips' centroid) must stay within `contact_cone` [rad] of
/// the pad's normal (fixed in the fingertip's frame; the same direction at q0). Chosen 45 deg:
/// the Allegro's fingertips are hemispheres, and turned further the object would meet the side
/// of the distal link instead of the pad.
class HeldObjectKinematics {
 public:
  /// `tips`: the three fingertip frames (eq 7-8's p1, p2, p3 in this order). contact_cone in
  /// (0, pi].
  HeldObjectKinematics(std::shared_ptr<const RobotModel> hand, const std::vector<std::string>& tips,
                       Vector q0, double contact_cone = 0.7853981633974483);

  const RobotModel& hand() const { return *hand_; }
  const Vector& q0() const { return q0_; }
  /// The fingertip positions [m] (base frame) with the object at `pose`.
  std::array<Eigen::Vector3d, 3> TipTargets(const ObjectPose& pose) const;
  /// Joint positions that put the fingertips at TipTargets(pose): damped least squares from `q`
  /// (in: the start; out: the result), clamped to the joint limits. True when every fingertip
  /// ends within `tolerance` [m] of its target with the object's normal within the contact
  /// cone: the hand can hold the object there.
  bool Reach(const ObjectPose& pose, Vector* q, double tolerance = 1e-4) const;
  /// The pose eq 7-8's virtual frame of the fingertips at joint positions q gives: its origin
  /// and its rotation relative to the virtual frame at q0.
  ObjectPose VirtualFramePose(const Vector& q) const;

 private:
  std::shared_ptr<const RobotModel> hand_;
  std::vector<int> frames_;
  Vector q0_;
  Eigen::Vector3d centroid0_;
  Eigen::Matrix3d frame0_;                     // the virtual frame's rotation at q0
  std::array<Eigen::Vector3d, 3> local_;       // the fingertips relative to the centroid at q0
  std::array<Eigen::Vector3d, 3> pad_normal_;  // in each fingertip's frame
  double cos_cone_;
};

/// The simulated back-driving demonstration. Every value is chosen (the paper gives none): a
/// minute at 100 Hz, a hand moved at a few cm/s and a fraction of a rad/s, turning within
/// half a second.
struct WorkspaceDemonstrationOptions {
  int samples = 6000;             ///< recorded poses, >= 1
  double period = 0.01;           ///< [s], > 0
  double speed = 0.03;            ///< [m/s] RMS of each component of the object's velocity
  double angular_speed = 0.5;     ///< [rad/s] RMS of each component of its angular velocity
  double correlation_time = 0.5;  ///< [s], > 0: of the demonstrator's velocity
  std::uint64_t seed = 1;
};

struct WorkspaceDemonstration {
  Eigen::MatrixXd poses;  ///< one recorded pose per row (samples x 6), from the joints (eq 7-8)
  std::vector<Vector> q;  ///< the joint positions of each row
  int turned_back = 0;    ///< steps the fingers could not follow
};

/// Runs the demonstration from q0 (the object at its start pose).
WorkspaceDemonstration DemonstrateWorkspace(const HeldObjectKinematics& grasp,
                                            const WorkspaceDemonstrationOptions& options);

}  // namespace handsim
