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

struct RobotBody {
  int parent = -1;          ///< index of the parent body, -1 for the fixed base
  KDL::Frame before_joint;  ///< parent body frame -> this body's frame at q = 0
  KDL::Vector axis;         ///< unit joint axis in this body's frame
  KDL::Vector point;        ///< a point on a revolute joint's axis, in this body's frame
  bool prismatic = false;
  KDL::Twist motion;        ///< S: d(body twist)/d(qdot) in this body's frame
  KDL::RigidBodyInertia inertia;  ///< about this body's frame (fixed children merged in)
};

/// Where a link's frame is: on body `body` (-1: the base) at `offset` from the body's frame.
struct RobotFrameRef {
  int body = -1;
  KDL::Frame offset;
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
  std::vector<KDL::Frame> X;   ///< parent -> body at q
  std::vector<KDL::Frame> T;   ///< base -> body at q
  std::vector<KDL::Twist> v, a;
  std::vector<KDL::Wrench> f;
  std::vector<KDL::RigidBodyInertia> composite;
  std::vector<int> frame_indices;
};

}  // namespace handsim
