// Inside of RobotModel (not installed: it includes KDL). The validated description is a KDL::Tree
// plus per-joint data KDL does not carry (limits); the algorithms run over a flattened copy, one
// Body per movable joint in tree order, which never calls KDL::Joint::pose (that caches its last
// result in mutable members, so one model could not be evaluated from many threads at once).
#pragma once

#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/tree.hpp>
#include <map>
#include <string>
#include <vector>

#include "plants/robots/robot_model.h"

namespace handsim {

struct JointData {
  double lower = -kInfinity, upper = kInfinity;
  double effort = kInfinity, velocity = kInfinity;
  double damping = 0;
};

// The hot path's spatial algebra, in fixed-size Eigen so that it inlines: KDL's RigidBodyInertia
// operators are out-of-line library calls, which made the composite-inertia and Newton-Euler
// loops cost about 4x what they do now (bench/arm_impedance). Conventions are KDL's: a motion is
// (v, w) of the point at the frame's origin, a force (f, n) with the moment about the origin.
struct SpatialMotion {
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
};
struct SpatialForce {
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
};
/// Mass, first moment h = m c and rotational inertia about the frame's origin.
struct SpatialInertia {
  double m = 0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
};
/// A rigid transform: child coordinates to parent's, x_parent = R x_child + p.
struct RigidPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

struct RobotBody {
  int parent = -1;         ///< index of the parent body, -1 for the fixed base
  RigidPose before_joint;  ///< parent body frame -> this body's frame at q = 0
  Eigen::Vector3d axis;    ///< unit joint axis in this body's frame
  Eigen::Vector3d point;   ///< a point on a revolute joint's axis, in this body's frame
  bool prismatic = false;
  SpatialMotion motion;    ///< S: d(body twist)/d(qdot) in this body's frame
  SpatialInertia inertia;  ///< about this body's frame (fixed children merged in)
};

/// Where a link's frame is: on body `body` (-1: the base) at `offset` from the body's frame.
struct RobotFrameRef {
  int body = -1;
  RigidPose offset;
};

struct RobotModel::Impl {
  std::string name, source;
  KDL::Tree tree{"base"};
  std::map<std::string, JointData> joint_data;  ///< by joint name (movable joints)
  /// The root link's own inertia: not simulated (the root is fixed to the world), but carried by
  /// the arm when this robot is mounted on one (a hand's palm).
  KDL::RigidBodyInertia root_inertia = KDL::RigidBodyInertia::Zero();

  // Flattened by Flatten() from the two above.
  std::vector<RobotBody> bodies;
  std::vector<std::string> joint_names, link_names;
  std::vector<RobotFrameRef> frames;  ///< by link, in link_names order
  std::vector<bool> prismatic;
  Vector lower, upper, effort, velocity, damping;
  double total_mass = 0;

  /// Builds the flat bodies and frames from `tree` and `joint_data`.
  void Flatten();
};

struct RobotEvaluation::Scratch {
  std::vector<RigidPose> X;  ///< body -> parent at q
  std::vector<RigidPose> T;  ///< body -> base at q
  std::vector<SpatialMotion> v, a;
  /// The base-frame Coriolis pass: velocities and accelerations in base coordinates.
  std::vector<SpatialMotion> base_velocity, base_acceleration;
  std::vector<SpatialForce> f;
  std::vector<SpatialInertia> composite;
  std::vector<int> frame_indices;
};

/// KDL's types to ours (set-up only).
RigidPose ToPose(const KDL::Frame& F);
SpatialInertia ToInertia(const KDL::RigidBodyInertia& I);

}  // namespace handsim
