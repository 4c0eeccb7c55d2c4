// RobotModel: a robot read from a URDF description and validated, as a kinematic tree of rigid
// bodies (one per movable joint; links attached by fixed joints are merged into the body that
// carries them), with forward kinematics, frame Jacobians, the joint-space mass matrix, the
// Coriolis and gravity terms and inverse dynamics.
//
// The spatial algebra is Orocos KDL's (frames, twists, wrenches, rigid-body inertias); the
// algorithms run over the tree (composite rigid bodies for M, recursive Newton-Euler for C qd and
// inverse dynamics), so a hand mounted on an arm's flange is one tree. KDL stays behind this
// header (pimpl): a consumer of the installed package needs neither KDL nor urdfdom.
//
// Errors: every malformed input is refused with a ModelError naming the source (file or
// "<string>"), the URDF element and what to fix; nothing is built from a half-read description.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/types.h"

namespace handsim {

/// A URDF description that cannot be used, with the source, the element and what to fix.
class ModelError : public DiagramError {
 public:
  using DiagramError::DiagramError;
};

/// The full path of a robot description shipped with handsim ("kuka_lwr4.urdf"): the source
/// tree's plants/robots/models when run from a build tree, else the installed data folder
/// (<prefix>/share/handsim/robots). Throws ModelError listing both places when it is in neither.
std::string RobotModelPath(const std::string& file_name);

/// Kinematics and dynamics of one configuration, with the scratch space the algorithms need:
/// allocated once by RobotModel::MakeEvaluation, reused without allocating. One per thread or per
/// Context (the plant keeps one in its per-Context output): it is not shared.
class RobotEvaluation {
 public:
  RobotEvaluation();
  RobotEvaluation(const RobotEvaluation&);
  RobotEvaluation& operator=(const RobotEvaluation&);
  RobotEvaluation(RobotEvaluation&&) noexcept;
  RobotEvaluation& operator=(RobotEvaluation&&) noexcept;
  ~RobotEvaluation();

  Matrix mass;      ///< M(q) [kg*m^2, kg*m, kg], n x n (when evaluated with dynamics)
  Vector coriolis;  ///< C(q, qd) qd [N*m or N], n
  Vector gravity;   ///< g(q): the torques that hold the robot still [N*m or N], n
  /// One entry per requested frame, all in the base frame.
  struct FrameState {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m]
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 6, 1> velocity = Eigen::Matrix<double, 6, 1>::Zero();  ///< [v; w]
    /// d[v; w]/d qd: rows [v; w] of the frame's origin, expressed in the base frame [m, 1].
    Matrix jacobian;
  };
  std::vector<FrameState> frames;

  /// With a floating base (RobotModel::EvaluateFloatingBase; sized by MakeEvaluation's
  /// `floating_base`): the generalized velocities are u = [v_b; w_b; qd] (6 + n), v_b the root
  /// link's origin velocity and w_b its angular velocity, both in the root's own axes, and
  /// M(q) u' + h(q, u) = generalized forces, the base's a wrench [f; n] (root axes, the moment
  /// about the root's origin). `floating_mass` is M [kg, kg*m, kg*m^2] ((6 + n) x (6 + n)),
  /// `floating_bias` h = C(q, u) u + g(q) (6 + n), gravity included.
  Matrix floating_mass;
  Vector floating_bias;

  struct Scratch;  ///< the algorithms' workspace (defined where KDL is visible)

 private:
  friend class RobotModel;
  // An owning pointer that copies its pointee, so that the copy operations can be defaulted and
  // never miss a field. Defined in robot_model.cc, where Scratch is complete.
  class ScratchPtr {
   public:
    ScratchPtr();
    ScratchPtr(const ScratchPtr& o);
    ScratchPtr& operator=(const ScratchPtr& o);
    ScratchPtr(ScratchPtr&&) noexcept = default;
    ScratchPtr& operator=(ScratchPtr&&) noexcept = default;
    ~ScratchPtr();
    Scratch& operator*() const { return *p_; }
    Scratch* operator->() const { return p_.get(); }
    Scratch* get() const { return p_.get(); }

   private:
    std::unique_ptr<Scratch> p_;
  };
  ScratchPtr scratch_;
};

class RobotModel {
 public:
  /// Reads and validates a URDF file; throws ModelError naming the file for anything unusable.
  static RobotModel FromUrdfFile(const std::string& path);
  /// The same from URDF text; `source` names it in messages.
  static RobotModel FromUrdfString(const std::string& xml, const std::string& source = "<string>");

  RobotModel(const RobotModel&);
  RobotModel& operator=(const RobotModel&);
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  ~RobotModel();

  /// This robot with `child` mounted rigidly on its frame `at_frame` (a hand on an arm's flange):
  /// one tree, this robot's joints first. `offset` places the child's root link in `at_frame`
  /// (4x4 homogeneous transform). `prefix` is prepended to the child's link and joint names;
  /// names must stay unique (ModelError otherwise).
  RobotModel WithMounted(const RobotModel& child, const std::string& at_frame,
                         const Eigen::Matrix4d& offset = Eigen::Matrix4d::Identity(),
                         const std::string& prefix = "") const;

  /// This robot with the joints `joints` fixed at `positions` (one each, within the limits): a
  /// part of a robot the experiment does not use (a hand's fourth finger) costs nothing in the
  /// simulation. The other joints keep their order; every link stays a frame.
  RobotModel WithJointsLocked(const std::vector<std::string>& joints,
                              const Vector& positions) const;

  const std::string& name() const;
  /// The file it was read from, or the string's source name (for messages).
  const std::string& source() const;
  int num_joints() const;
  /// Movable joints in tree order (a parent before its children): the order of q.
  const std::vector<std::string>& joint_names() const;
  int JointIndex(const std::string& joint) const;  ///< throws ModelError for an unknown name
  /// Lower and upper position limits [rad or m] (-inf / +inf for continuous joints).
  const Vector& lower_limits() const;
  const Vector& upper_limits() const;
  const Vector& effort_limits() const;    ///< [N*m or N] (inf when the URDF gives none)
  const Vector& velocity_limits() const;  ///< [rad/s or m/s] (inf when the URDF gives none)
  const Vector& damping() const;          ///< URDF <dynamics damping> [N*m*s/rad or N*s/m]
  /// Whether each joint is prismatic (else revolute or continuous).
  const std::vector<bool>& prismatic() const;
  /// Every link name: the frames that can be exported.
  const std::vector<std::string>& link_names() const;
  /// Index of a link for MakeEvaluation; throws ModelError listing the links for an unknown name.
  int FrameIndex(const std::string& link) const;
  /// Mass of everything the base carries [kg] (the root link's own mass is not part of the
  /// dynamics: it is fixed to the world; a mounted robot's root is carried, and counted).
  double total_mass() const;

  /// Scratch and results for the frames `frame_indices` (from FrameIndex); with `floating_base`
  /// also floating_mass and floating_bias.
  RobotEvaluation MakeEvaluation(const std::vector<int>& frame_indices = {},
                                 bool floating_base = false) const;
  /// Evaluates, at joint positions q and rates qd (n each), the requested frames' poses,
  /// velocities and Jacobians and, with `dynamics`, M, C qd and g for gravity `gravity` [m/s^2]
  /// in the base frame. Allocates nothing.
  void Evaluate(const double* q, const double* qd, const Eigen::Vector3d& gravity, bool dynamics,
                RobotEvaluation* out) const;
  /// The same with the root link floating free (6 dof) instead of fixed to the world: q and qd
  /// the joints' (n each), `base_twist` (6) = [v_b; w_b] the root's origin velocity and angular
  /// velocity in its own axes, `gravity_in_base` [m/s^2] in the root's axes. Gives the requested
  /// frames (poses and Jacobians relative to the root, in its axes; velocities including the
  /// root's motion) and, in `out`, floating_mass and floating_bias (see RobotEvaluation). The
  /// root link's own inertia is part of the dynamics here. Allocates nothing.
  void EvaluateFloatingBase(const double* q, const double* qd, const double* base_twist,
                            const Eigen::Vector3d& gravity_in_base, RobotEvaluation* out) const;
  /// Mass of every link, the root's included [kg] (what floats with a floating base).
  double total_mass_with_root() const;

  /// Inverse dynamics tau = M qdd + C qd + g (recursive Newton-Euler). Allocates nothing.
  void InverseDynamics(const double* q, const double* qd, const double* qdd,
                       const Eigen::Vector3d& gravity, RobotEvaluation* scratch, double* tau) const;

  /// g(q), the torques that hold the robot still against `gravity` [m/s^2] in the base frame,
  /// from each subtree's mass and centre of mass (cheaper than InverseDynamics at rest).
  /// Allocates nothing.
  void GravityTorque(const double* q, const Eigen::Vector3d& gravity, RobotEvaluation* scratch,
                     double* tau) const;

  // Conveniences for tests and set-up (they allocate).
  Matrix MassMatrix(const Vector& q) const;
  Vector CoriolisTimesQd(const Vector& q, const Vector& qd) const;
  Vector GravityTorque(const Vector& q, const Eigen::Vector3d& gravity) const;
  /// Pose of link `link` as a 4x4 homogeneous transform in the base frame.
  Eigen::Matrix4d FramePose(const Vector& q, const std::string& link) const;
  Matrix FrameJacobian(const Vector& q, const std::string& link) const;

  struct Impl;
  /// For tests and KDL-aware code inside handsim (plants/robots/robot_model_kdl.h).
  const Impl& impl() const { return *impl_; }

 private:
  explicit RobotModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace handsim
