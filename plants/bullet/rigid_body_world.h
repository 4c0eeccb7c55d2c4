// BulletRigidBodyWorld: a discrete-time rigid-body world. Its state is a Bullet
// btDiscreteDynamicsWorld (an abstract state, RigidBodyWorldState) stepped by a periodic update at
// a fixed period; applied forces and torques come in, poses, velocities and contact wrenches go
// out. The world is deep-copied with the Context, so batches run one world per Context and a
// cloned context resumes bit-identically.
//
// Determinism. Bullet keeps caches between steps: the broadphase pair list, the persistent
// contact manifolds and the impulses they carry for warm-starting the solver. Here they are reset
// at the start of every step (the pairs and their manifolds are removed, the solver's random seed
// is reset, and every body's derived state is rebuilt from its pose and velocity), and the
// broadphase is btSimpleBroadphase, which finds its pairs again in body order. A step is thus a
// function of the bodies' poses and velocities alone, which is all a copy has to copy. The price
// is no warm start: contacts are resolved from zero impulse every step (stacks need more solver
// iterations, hence the default of 50), and each step's manifolds must be complete at once: box
// against box gives up to four points directly, other convex pairs get theirs from Bullet's
// perturbed multi-point collision.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/leaf_system.h"
#include "plants/bullet/shape.h"

namespace handsim {

struct RigidBodySpec {
  std::string name;
  Shape shape;      ///< in the body frame, whose origin is the centre of mass
  double mass = 1;  ///< [kg]; 0 makes the body fixed (static)
  /// Principal moments of inertia about the body axes [kg*m^2]; zero: Bullet's value for the
  /// shape (exact for one box, sphere or cylinder centred on the origin, the bounding box's for
  /// other shapes).
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();
  Pose pose;                                                   ///< initial, world frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< initial [m/s], world frame
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< initial [rad/s], world frame
  double friction = 0.5;   ///< [1]; Bullet multiplies the two bodies' coefficients
  double restitution = 0;  ///< [1]; Bullet multiplies the two bodies' coefficients
};

struct RigidBodyWorldSpec {
  std::vector<RigidBodySpec> bodies;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  ///< default of the parameter [m/s^2]
  double period = 1e-3;                                    ///< step [s]
  /// Sequential-impulse iterations per step. Without warm start the solver starts from zero
  /// impulse every step; 50 bring a box resting on four contact points to m g within 1e-15
  /// (20 leave 7e-5 and a slow creep under a sideways push, Bullet's default 10 leave 7e-3).
  int solver_iterations = 50;
};

/// Throws DiagramError naming `owner` for no bodies, an empty or repeated name, a negative or
/// non-finite mass or inertia, a bad shape, a non-positive period or solver_iterations < 1.
void ValidateRigidBodyWorldSpec(const RigidBodyWorldSpec& spec, const std::string& owner);

/// The Bullet world of one Context. Copying builds a new Bullet world from the spec and copies
/// every body's pose and velocity and the last step's contact wrenches: the copy steps exactly
/// as the original does.
class RigidBodyWorldState {
 public:
  explicit RigidBodyWorldState(std::shared_ptr<const RigidBodyWorldSpec> spec);
  RigidBodyWorldState(const RigidBodyWorldState& other);
  RigidBodyWorldState& operator=(const RigidBodyWorldState& other);
  RigidBodyWorldState(RigidBodyWorldState&& other) noexcept;
  RigidBodyWorldState& operator=(RigidBodyWorldState&& other) noexcept;
  ~RigidBodyWorldState();

  const RigidBodyWorldSpec& spec() const;
  int num_bodies() const;
  /// One step of `dt` [s] under gravity `gravity` with `forces`: 6 per body (force [N], torque
  /// [N*m], world frame, at the centre of mass; ignored for fixed bodies).
  void Step(const double* forces, const Eigen::Vector3d& gravity, double dt);
  long steps() const;

  Pose pose(int body) const;
  Eigen::Vector3d linear_velocity(int body) const;
  Eigen::Vector3d angular_velocity(int body) const;
  /// Sets a moving body's pose and velocities (e.g. to start from a chosen state).
  void SetBodyState(int body, const Pose& pose, const Eigen::Vector3d& linear_velocity,
                    const Eigen::Vector3d& angular_velocity);
  /// The mean contact force on `body` over the last step [N] and its moment about the body's
  /// centre of mass [N*m], world frame: the solver's contact impulses divided by the step.
  Eigen::Matrix<double, 6, 1> contact_wrench(int body) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class BulletRigidBodyWorld final : public LeafSystem {
 public:
  /// With N = spec.bodies.size(), in spec order: input "forces" (6N) [N, N*m] (per body: force
  /// then torque, world frame, at the centre of mass, held over each step); outputs "poses" (7N)
  /// [m, unit quaternion w x y z], "velocities" (6N) [m/s, rad/s] (linear then angular, world
  /// frame) and "contact_wrenches" (6N) [N, N*m] (mean over the last step, moment about the
  /// centre of mass), all from the state only. Parameter "gravity" (3) [m/s^2]. One step every
  /// spec.period from t = 0 (a periodic unrestricted update). Throws DiagramError for a bad spec.
  explicit BulletRigidBodyWorld(RigidBodyWorldSpec spec);

  const RigidBodyWorldSpec& spec() const { return *spec_; }
  int num_bodies() const { return static_cast<int>(spec_->bodies.size()); }
  AbstractStateIndex world_state_index() const { return world_; }
  const RigidBodyWorldState& GetWorld(const Context& context) const;
  RigidBodyWorldState& GetMutableWorld(Context* context) const;

 private:
  void Step(const Context& context, State* state) const;
  void CalcPoses(const Context& context, VectorView y) const;
  void CalcVelocities(const Context& context, VectorView y) const;
  void CalcContactWrenches(const Context& context, VectorView y) const;

  std::shared_ptr<const RigidBodyWorldSpec> spec_;
  AbstractStateIndex world_;
  ParameterIndex gravity_;
};

}  // namespace handsim
