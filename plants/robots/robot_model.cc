#include "plants/robots/robot_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>

#include "framework/check.h"
#include "plants/robots/robot_model_impl.h"

namespace handsim {
namespace {

// ---------------------------------------------------------------------------------------------
// Reading URDF: our own small reader over urdfdom's parser. Debian's kdl_parser (libkdl-parser-dev
// 1.14) depends on roscpp, rosconsole and ROS's urdf package, which do not fit a plain CMake
// build; it also accepts links without inertia (as zero inertia) silently, which we refuse.

// urdfdom reports why a parse failed through console_bridge, then returns null: collect those
// messages so the exception can say what the parser said. The handler is process-wide, hence
// the lock.
class CollectingHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw ModelError(source + ": " + what);
}

KDL::Vector ToKdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }
KDL::Rotation ToKdl(const urdf::Rotation& r) {
  return KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w);
}
KDL::Frame ToKdl(const urdf::Pose& p) { return KDL::Frame(ToKdl(p.rotation), ToKdl(p.position)); }

// A link's inertia about its own frame, checked: mass > 0, rotational inertia about the centre
// of mass positive definite and physically realisable (principal moments obey the triangle
// inequality).
KDL::RigidBodyInertia CheckedInertia(const std::string& source, const urdf::Link& link) {
  const urdf::Inertial& in = *link.inertial;
  const std::string where = "link '" + link.name + "': <inertial>";
  if (!(in.mass > 0) || !std::isfinite(in.mass))
    Fail(source, where + " has mass " + FormatNumber(in.mass) + " kg; give <mass value> > 0");
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  const Eigen::Vector3d m = eig.eigenvalues();  // ascending
  const double tol = 1e-12 * std::max(1e-12, m.cwiseAbs().maxCoeff());
  const std::string values = " (ixx " + FormatNumber(in.ixx) + ", iyy " + FormatNumber(in.iyy) +
                             ", izz " + FormatNumber(in.izz) + ", ixy " + FormatNumber(in.ixy) +
                             ", ixz " + FormatNumber(in.ixz) + ", iyz " + FormatNumber(in.iyz) +
                             " kg*m^2; principal moments " + FormatNumber(m[0]) + ", " +
                             FormatNumber(m[1]) + ", " + FormatNumber(m[2]) + ")";
  if (!I.allFinite() || !(m[0] > 0))
    Fail(source, where + " has an <inertia> that is not positive definite" + values +
                     "; give principal moments > 0 about the centre of mass");
  if (m[0] + m[1] < m[2] - tol)
    Fail(source, where + " has an <inertia> no rigid body can have" + values +
                     ": the two smaller principal moments must add up to at least the largest");
  // URDF gives the inertia in the inertial frame (origin at the centre of mass, rotated by rpy);
  // KDL wants it about the centre of mass in the link's axes.
  const KDL::Rotation R = ToKdl(in.origin.rotation);
  Eigen::Matrix3d Rm;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Rm(r, c) = R(r, c);
  const Eigen::Matrix3d Il = Rm * I * Rm.transpose();
  return KDL::RigidBodyInertia(
      in.mass, ToKdl(in.origin.position),
      KDL::RotationalInertia(Il(0, 0), Il(1, 1), Il(2, 2), Il(0, 1), Il(0, 2), Il(1, 2)));
}

void AddChildren(const std::string& source, const urdf::Link& link, RobotModel::Impl* impl) {
  for (const urdf::LinkSharedPtr& child : link.child_links) {
    const urdf::Joint& j = *child->parent_joint;
    const std::string where =
        "joint '" + j.name + "' (parent '" + j.parent_link_name + "', child '" + child->name + "')";
    const KDL::Frame origin = ToKdl(j.parent_to_joint_origin_transform);
    bool movable = true;
    KDL::Joint::JointType type = KDL::Joint::None;
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        type = KDL::Joint::RotAxis;
        break;
      case urdf::Joint::PRISMATIC:
        type = KDL::Joint::TransAxis;
        break;
      case urdf::Joint::FIXED:
        movable = false;
        break;
      case urdf::Joint::FLOATING:
      case urdf::Joint::PLANAR:
        Fail(source, where + " is of type " +
                         (j.type == urdf::Joint::FLOATING ? "floating" : "planar") +
                         ": handsim's robots have a fixed base and revolute, continuous, prismatic "
                         "or fixed joints; model a free object as its own plant");
      default:
        Fail(source, where + " has an unknown type; use revolute, continuous, prismatic or fixed");
    }
    if (j.mimic)
      Fail(source, where +
                       " has a <mimic>: coupled joints are not supported; give it its own "
                       "actuator or couple it in the controller");
    KDL::RigidBodyInertia inertia = KDL::RigidBodyInertia::Zero();
    if (child->inertial) {
      inertia = CheckedInertia(source, *child);
    } else if (movable) {
      Fail(source, "link '" + child->name + "' (moved by " + where +
                       ") has no <inertial>: give it <mass> > 0 and a positive-definite "
                       "<inertia>, or attach it with a fixed joint if it is only a frame");
    }
    KDL::Joint joint(j.name, KDL::Joint::None);
    if (movable) {
      const KDL::Vector axis = ToKdl(j.axis);
      if (!(axis.Norm() > 1e-9)) Fail(source, where + " has a zero <axis>; give a unit vector");
      joint = KDL::Joint(j.name, origin.p, origin.M * (axis / axis.Norm()), type);
      JointData data;
      if (j.type != urdf::Joint::CONTINUOUS) {
        if (!j.limits)
          Fail(source, where + " has no <limit>; give lower, upper, effort and velocity");
        data.lower = j.limits->lower;
        data.upper = j.limits->upper;
        if (!(data.lower <= data.upper))
          Fail(source, where + ": <limit> lower " + FormatNumber(data.lower) + " > upper " +
                           FormatNumber(data.upper) + "; give lower <= upper");
      }
      if (j.limits) {
        if (j.limits->effort > 0) data.effort = j.limits->effort;
        if (j.limits->velocity > 0) data.velocity = j.limits->velocity;
      }
      if (j.dynamics) {
        data.damping = j.dynamics->damping;
        if (!(data.damping >= 0))
          Fail(source,
               where + ": <dynamics damping> " + FormatNumber(data.damping) + " < 0; give >= 0");
      }
      impl->joint_data[j.name] = data;
    }
    impl->tree.addSegment(KDL::Segment(child->name, joint, origin, inertia), link.name);
    AddChildren(source, *child, impl);
  }
}

std::unique_ptr<RobotModel::Impl> ReadUrdf(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr model;
  std::string messages;
  {
    static std::mutex lock;
    const std::lock_guard<std::mutex> guard(lock);
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.messages += (handler.messages.empty() ? "" : "; ") + std::string(e.what());
      model.reset();
    }
    console_bridge::restorePreviousOutputHandler();
    messages = handler.messages;
  }
  if (!model)
    Fail(source, "not a usable URDF description (urdfdom: " +
                     (messages.empty() ? std::string("no message") : messages) +
                     "); handsim supports joint types revolute, continuous, prismatic and fixed");
  auto impl = std::make_unique<RobotModel::Impl>();
  impl->name = model->getName();
  impl->source = source;
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) Fail(source, "has no root link");
  impl->tree = KDL::Tree(root->name);
  if (root->inertial) impl->root_inertia = CheckedInertia(source, *root);
  AddChildren(source, *root, impl.get());
  impl->Flatten();
  if (impl->bodies.empty()) Fail(source, "has no movable joint: nothing to simulate");
  return impl;
}

// Copies the subtree below `element` of `from` into `to` under `hook`, prefixing names. A joint
// named in `locked` becomes a fixed joint at the given position: its segment keeps its tip frame
// (the pose at that position) and with it its inertia, which KDL expresses in the tip frame.
void CopySubtree(const KDL::Tree& from, KDL::SegmentMap::const_iterator element,
                 const std::string& hook, const std::string& prefix, KDL::Tree* to,
                 const std::map<std::string, double>& locked = {}) {
  for (const KDL::SegmentMap::const_iterator& child : GetTreeElementChildren(element->second)) {
    const KDL::Segment& s = GetTreeElementSegment(child->second);
    const KDL::Joint& j = s.getJoint();
    KDL::Joint joint(prefix + j.getName(), KDL::Joint::None);
    KDL::Frame tip = s.getFrameToTip();
    const auto lock = locked.find(j.getName());
    if (lock != locked.end())
      tip = s.pose(lock->second);
    else if (j.getType() != KDL::Joint::None)
      joint = KDL::Joint(prefix + j.getName(), j.JointOrigin(), j.JointAxis(), j.getType());
    to->addSegment(KDL::Segment(prefix + s.getName(), joint, tip, s.getInertia()), hook);
    CopySubtree(from, child, prefix + s.getName(), prefix, to, locked);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

RigidPose ToPose(const KDL::Frame& F) {
  RigidPose P;
  for (int r = 0; r < 3; ++r) {
    P.p[r] = F.p(r);
    for (int c = 0; c < 3; ++c) P.R(r, c) = F.M(r, c);
  }
  return P;
}

SpatialInertia ToInertia(const KDL::RigidBodyInertia& I) {
  SpatialInertia S;
  S.m = I.getMass();
  const KDL::Vector c = I.getCOG();
  S.h = S.m * Eigen::Vector3d(c.x(), c.y(), c.z());
  const KDL::RotationalInertia Io = I.getRotationalInertia();  // about the reference point
  S.I = Eigen::Map<const Eigen::Matrix3d>(Io.data);
  return S;
}

void RobotModel::Impl::Flatten() {
  bodies.clear();
  joint_names.clear();
  link_names.clear();
  frames.clear();
  prismatic.clear();
  total_mass = 0;
  std::vector<JointData> data;
  std::vector<KDL::RigidBodyInertia> inertias;  // merged in KDL's algebra, converted at the end
  // Depth first from the root: a parent's body precedes its children's.
  std::function<void(KDL::SegmentMap::const_iterator, int, const KDL::Frame&)> visit =
      [&](KDL::SegmentMap::const_iterator element, int body, const KDL::Frame& body_to_root) {
        for (const KDL::SegmentMap::const_iterator& child :
             GetTreeElementChildren(element->second)) {
          const KDL::Segment& s = GetTreeElementSegment(child->second);
          const KDL::Joint& j = s.getJoint();
          const KDL::RigidBodyInertia& inertia = s.getInertia();
          total_mass += inertia.getMass();
          if (j.getType() == KDL::Joint::None) {
            // Rigidly attached: merge its inertia into the carrying body, keep its frame.
            const KDL::Frame offset = body_to_root * s.getFrameToTip();
            if (body >= 0) inertias[body] = inertias[body] + offset * inertia;
            link_names.push_back(s.getName());
            frames.push_back({body, ToPose(offset)});
            visit(child, body, offset);
            continue;
          }
          // Movable: a new body whose frame is the segment's tip at q = 0. KDL's joint turns
          // about (or slides along) a line through JointOrigin() with direction JointAxis(),
          // both in the segment's root frame; we express them in the tip frame, where they stay
          // put as the joint moves.
          if (j.getType() != KDL::Joint::RotAxis && j.getType() != KDL::Joint::TransAxis)
            throw ModelError(source + ": joint '" + j.getName() +
                             "' has a KDL joint type other than RotAxis or TransAxis");
          const KDL::Frame tip = s.getFrameToTip();
          const KDL::Frame tip_inv = tip.Inverse();
          KDL::Vector axis = tip_inv.M * j.JointAxis();
          axis.Normalize();
          const KDL::Vector point = tip_inv * j.JointOrigin();
          RobotBody b;
          b.parent = body;
          b.before_joint = ToPose(body_to_root * tip);
          b.axis = Eigen::Vector3d(axis.x(), axis.y(), axis.z());
          b.point = Eigen::Vector3d(point.x(), point.y(), point.z());
          b.prismatic = j.getType() == KDL::Joint::TransAxis;
          // Velocity of the body frame's origin for a unit rate: w x (0 - point) for a rotation.
          if (b.prismatic) {
            b.motion.v = b.axis;
          } else {
            b.motion.v = b.point.cross(b.axis);
            b.motion.w = b.axis;
          }
          bodies.push_back(b);
          inertias.push_back(inertia);
          const int index = static_cast<int>(bodies.size()) - 1;
          joint_names.push_back(j.getName());
          prismatic.push_back(b.prismatic);
          const auto found = joint_data.find(j.getName());
          data.push_back(found == joint_data.end() ? JointData{} : found->second);
          link_names.push_back(s.getName());
          frames.push_back({index, RigidPose{}});
          visit(child, index, KDL::Frame::Identity());
        }
      };
  const KDL::SegmentMap::const_iterator root = tree.getRootSegment();
  link_names.push_back(root->first);
  frames.push_back({-1, RigidPose{}});
  visit(root, -1, KDL::Frame::Identity());
  const int n = static_cast<int>(bodies.size());
  lower.resize(n);
  upper.resize(n);
  effort.resize(n);
  velocity.resize(n);
  damping.resize(n);
  for (int i = 0; i < n; ++i) {
    bodies[i].inertia = ToInertia(inertias[i]);
    lower[i] = data[i].lower;
    upper[i] = data[i].upper;
    effort[i] = data[i].effort;
    velocity[i] = data[i].velocity;
    damping[i] = data[i].damping;
  }
}

// ---------------------------------------------------------------------------------------------

std::string RobotModelPath(const std::string& file_name) {
  std::vector<std::string> places;
  if (const char* env = std::getenv("HANDSIM_ROBOT_MODELS")) places.emplace_back(env);
#ifdef HANDSIM_ROBOT_MODELS_SOURCE_DIR
  places.emplace_back(HANDSIM_ROBOT_MODELS_SOURCE_DIR);
#endif
#ifdef HANDSIM_ROBOT_MODELS_INSTALL_DIR
  places.emplace_back(HANDSIM_ROBOT_MODELS_INSTALL_DIR);
#endif
  std::string tried;
  for (const std::string& dir : places) {
    const std::filesystem::path p = std::filesystem::path(dir) / file_name;
    if (std::filesystem::is_regular_file(p)) return p.string();
    tried += (tried.empty() ? "" : ", ") + dir;
  }
  throw ModelError("robot description '" + file_name + "' not found in " +
                   (tried.empty() ? std::string("(no folder configured)") : tried) +
                   "; set HANDSIM_ROBOT_MODELS to the folder that holds it");
}

RobotModel RobotModel::FromUrdfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ModelError(path +
                     ": cannot open the URDF file (missing or unreadable); check the "
                     "path, or use RobotModelPath(name) for a file shipped with handsim");
  std::stringstream text;
  text << in.rdbuf();
  return RobotModel(ReadUrdf(text.str(), path));
}

RobotModel RobotModel::FromUrdfString(const std::string& xml, const std::string& source) {
  return RobotModel(ReadUrdf(xml, source));
}

RobotModel::RobotModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RobotModel::RobotModel(const RobotModel& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
RobotModel& RobotModel::operator=(const RobotModel& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

RobotModel RobotModel::WithMounted(const RobotModel& child, const std::string& at_frame,
                                   const Eigen::Matrix4d& offset, const std::string& prefix) const {
  FrameIndex(at_frame);  // throws for an unknown frame
  auto impl = std::make_unique<Impl>(*impl_);
  impl->name = impl_->name + "+" + child.name();
  impl->source = impl_->source + " with " + child.source();
  const std::set<std::string> links(impl_->link_names.begin(), impl_->link_names.end());
  for (const std::string& l : child.link_names())
    if (links.count(prefix + l))
      throw ModelError(impl->source + ": link name '" + prefix + l +
                       "' is in both robots; mount with a prefix that makes names unique");
  for (const auto& [name, data] : child.impl_->joint_data) {
    if (impl->joint_data.count(prefix + name) ||
        std::find(impl_->joint_names.begin(), impl_->joint_names.end(), prefix + name) !=
            impl_->joint_names.end())
      throw ModelError(impl->source + ": joint name '" + prefix + name +
                       "' is in both robots; mount with a prefix that makes names unique");
    impl->joint_data[prefix + name] = data;
  }
  KDL::Frame mount;
  for (int r = 0; r < 3; ++r) {
    mount.p(r) = offset(r, 3);
    for (int c = 0; c < 3; ++c) mount.M(r, c) = offset(r, c);
  }
  // The child's root link becomes a link fixed to `at_frame` at `offset`.
  const KDL::Tree& ct = child.impl_->tree;
  const KDL::SegmentMap::const_iterator croot = ct.getRootSegment();
  const std::string root_name = prefix + croot->first;
  impl->tree.addSegment(KDL::Segment(root_name, KDL::Joint(root_name + "_mount", KDL::Joint::None),
                                     mount, child.impl_->root_inertia),
                        at_frame);
  CopySubtree(ct, croot, root_name, prefix, &impl->tree);
  impl->Flatten();
  return RobotModel(std::move(impl));
}

RobotModel RobotModel::WithJointsLocked(const std::vector<std::string>& joints,
                                        const Vector& positions) const {
  if (static_cast<int>(joints.size()) != positions.size())
    throw ModelError(impl_->source + ": " + std::to_string(joints.size()) + " joints to lock but " +
                     std::to_string(positions.size()) + " positions; give one per joint");
  std::map<std::string, double> locked;
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const int i = JointIndex(joints[k]);  // throws for a name that is not a movable joint
    const double q = positions[static_cast<int>(k)];
    if (!(q >= impl_->lower[i] && q <= impl_->upper[i]))
      throw ModelError(impl_->source + ": joint '" + joints[k] + "' locked at " + FormatNumber(q) +
                       ", outside its limits [" + FormatNumber(impl_->lower[i]) + ", " +
                       FormatNumber(impl_->upper[i]) + "]");
    if (!locked.emplace(joints[k], q).second)
      throw ModelError(impl_->source + ": joint '" + joints[k] + "' is listed twice to lock");
  }
  if (locked.size() == impl_->joint_names.size())
    throw ModelError(impl_->source + ": locking every joint leaves nothing to simulate");
  auto impl = std::make_unique<Impl>(*impl_);
  const KDL::SegmentMap::const_iterator root = impl_->tree.getRootSegment();
  impl->tree = KDL::Tree(root->first);
  CopySubtree(impl_->tree, root, root->first, "", &impl->tree, locked);
  for (const auto& [name, q] : locked) impl->joint_data.erase(name);
  impl->Flatten();
  return RobotModel(std::move(impl));
}

const std::string& RobotModel::name() const { return impl_->name; }
const std::string& RobotModel::source() const { return impl_->source; }
int RobotModel::num_joints() const { return static_cast<int>(impl_->bodies.size()); }
const std::vector<std::string>& RobotModel::joint_names() const { return impl_->joint_names; }
const Vector& RobotModel::lower_limits() const { return impl_->lower; }
const Vector& RobotModel::upper_limits() const { return impl_->upper; }
const Vector& RobotModel::effort_limits() const { return impl_->effort; }
const Vector& RobotModel::velocity_limits() const { return impl_->velocity; }
const Vector& RobotModel::damping() const { return impl_->damping; }
const std::vector<bool>& RobotModel::prismatic() const { return impl_->prismatic; }
const std::vector<std::string>& RobotModel::link_names() const { return impl_->link_names; }
double RobotModel::total_mass() const { return impl_->total_mass; }
double RobotModel::total_mass_with_root() const {
  return impl_->total_mass + impl_->root_inertia.getMass();
}

int RobotModel::JointIndex(const std::string& joint) const {
  const auto& names = impl_->joint_names;
  const auto it = std::find(names.begin(), names.end(), joint);
  if (it == names.end()) {
    std::string all;
    for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
    throw ModelError(impl_->source + ": no movable joint named '" + joint + "'; the joints are " +
                     all);
  }
  return static_cast<int>(it - names.begin());
}

int RobotModel::FrameIndex(const std::string& link) const {
  const auto& names = impl_->link_names;
  const auto it = std::find(names.begin(), names.end(), link);
  if (it == names.end()) {
    std::string all;
    for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
    throw ModelError(impl_->source + ": no link (frame) named '" + link +
                     "'; export one of the links " + all);
  }
  return static_cast<int>(it - names.begin());
}

// ---------------------------------------------------------------------------------------------
// The algorithms. Notation: X[i] takes body i's coordinates to its parent's, T[i] to the base's;
// motions and forces of body i are in body i's frame about its origin.

RobotEvaluation::ScratchPtr::ScratchPtr() : p_(std::make_unique<Scratch>()) {}
RobotEvaluation::ScratchPtr::ScratchPtr(const ScratchPtr& o)
    : p_(std::make_unique<Scratch>(*o)) {}
RobotEvaluation::ScratchPtr& RobotEvaluation::ScratchPtr::operator=(const ScratchPtr& o) {
  if (this != &o) *p_ = *o;
  return *this;
}
RobotEvaluation::ScratchPtr::~ScratchPtr() = default;

RobotEvaluation::RobotEvaluation() = default;
// Defaulted here, where Scratch is complete: every field is copied, whatever fields are added.
RobotEvaluation::RobotEvaluation(const RobotEvaluation&) = default;
RobotEvaluation& RobotEvaluation::operator=(const RobotEvaluation&) = default;
RobotEvaluation::RobotEvaluation(RobotEvaluation&&) noexcept = default;
RobotEvaluation& RobotEvaluation::operator=(RobotEvaluation&&) noexcept = default;
RobotEvaluation::~RobotEvaluation() = default;

RobotEvaluation RobotModel::MakeEvaluation(const std::vector<int>& frame_indices,
                                           bool floating_base) const {
  const int n = num_joints();
  RobotEvaluation e;
  e.mass = Matrix::Zero(n, n);
  e.coriolis = Vector::Zero(n);
  e.gravity = Vector::Zero(n);
  if (floating_base) {
    e.floating_mass = Matrix::Zero(6 + n, 6 + n);
    e.floating_bias = Vector::Zero(6 + n);
  }
  for (const int k : frame_indices) {
    if (k < 0 || k >= static_cast<int>(impl_->frames.size()))
      throw ModelError(impl_->source + ": frame index " + std::to_string(k) + " out of range");
    RobotEvaluation::FrameState f;
    f.jacobian = Matrix::Zero(6, n);
    e.frames.push_back(f);
  }
  RobotEvaluation::Scratch& s = *e.scratch_;
  s.X.resize(n);
  s.T.resize(n);
  s.v.resize(n);
  s.a.resize(n);
  s.base_velocity.resize(n);
  s.base_acceleration.resize(n);
  s.f.resize(n);
  s.composite.resize(n);
  s.frame_indices = frame_indices;
  return e;
}

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Body i's pose in its parent at joint position q.
inline void JointPose(const RobotBody& b, double q, RigidPose* X) {
  Matrix3d Rj;
  Vector3d pj;
  if (b.prismatic) {
    Rj.setIdentity();
    pj = b.axis * q;
  } else {
    // Rodrigues: a rotation by q about the line through `point` along the unit `axis`.
    const double s = std::sin(q), c = std::cos(q);
    const Vector3d& a = b.axis;
    Rj = (1 - c) * a * a.transpose();
    Rj.diagonal().array() += c;
    Rj(0, 1) -= s * a.z();
    Rj(1, 0) += s * a.z();
    Rj(0, 2) += s * a.y();
    Rj(2, 0) -= s * a.y();
    Rj(1, 2) -= s * a.x();
    Rj(2, 1) += s * a.x();
    pj = b.point - Rj * b.point;
  }
  X->R.noalias() = b.before_joint.R * Rj;
  X->p = b.before_joint.p;
  X->p.noalias() += b.before_joint.R * pj;
}

// A parent's motion seen in the child frame (X: child -> parent).
inline SpatialMotion ToChild(const RigidPose& X, const SpatialMotion& m) {
  SpatialMotion r;
  r.v.noalias() = X.R.transpose() * (m.v + m.w.cross(X.p));
  r.w.noalias() = X.R.transpose() * m.w;
  return r;
}
// A child's force seen in the parent frame.
inline SpatialForce ToParent(const RigidPose& X, const SpatialForce& f) {
  SpatialForce r;
  r.f.noalias() = X.R * f.f;
  r.n.noalias() = X.R * f.n;
  r.n += X.p.cross(r.f);
  return r;
}
inline SpatialMotion CrossMotion(const SpatialMotion& a, const SpatialMotion& b) {
  return {a.w.cross(b.v) + a.v.cross(b.w), a.w.cross(b.w)};
}
inline SpatialForce CrossForce(const SpatialMotion& a, const SpatialForce& f) {
  return {a.w.cross(f.f), a.w.cross(f.n) + a.v.cross(f.f)};
}
// Momentum of a body with inertia I moving with m: (m v + w x h, I w + h x v).
inline SpatialForce Times(const SpatialInertia& I, const SpatialMotion& m) {
  SpatialForce r;
  r.f = I.m * m.v + m.w.cross(I.h);
  r.n.noalias() = I.I * m.w;
  r.n += I.h.cross(m.v);
  return r;
}
inline double Dot(const SpatialMotion& m, const SpatialForce& f) {
  return m.v.dot(f.f) + m.w.dot(f.n);
}
// Adds the child's inertia I, expressed in the parent frame, to `to`.
inline void AddToParent(const RigidPose& X, const SpatialInertia& I, SpatialInertia* to) {
  const Vector3d hr = X.R * I.h;
  const Vector3d& p = X.p;
  Matrix3d J;
  J.noalias() = X.R * I.I * X.R.transpose();
  // Parallel axes: sum m_k (|s + p|^2 1 - (s + p)(s + p)^T) with s = R r_k.
  const double pp = p.squaredNorm(), hp = hr.dot(p);
  J.noalias() -= hr * p.transpose() + p * hr.transpose() + I.m * p * p.transpose();
  J.diagonal().array() += 2 * hp + I.m * pp;
  to->m += I.m;
  to->h += hr + I.m * p;
  to->I += J;
}

void Kinematics(const RobotModel::Impl& m, const double* q, RobotEvaluation::Scratch* s) {
  const int n = static_cast<int>(m.bodies.size());
  for (int i = 0; i < n; ++i) {
    const RobotBody& b = m.bodies[i];
    JointPose(b, q[i], &s->X[i]);
    if (b.parent < 0) {
      s->T[i] = s->X[i];
    } else {
      const RigidPose& P = s->T[b.parent];
      s->T[i].R.noalias() = P.R * s->X[i].R;
      s->T[i].p = P.p;
      s->T[i].p.noalias() += P.R * s->X[i].p;
    }
  }
}

// Recursive Newton-Euler: joint forces for rates qd, accelerations qdd (null: zero) and a base
// acceleration a0 (minus gravity, linear), with X already computed.
void NewtonEuler(const RobotModel::Impl& m, const double* qd, const double* qdd, const Vector3d& a0,
                 RobotEvaluation::Scratch* s, double* tau) {
  const int n = static_cast<int>(m.bodies.size());
  SpatialMotion base_a;
  base_a.v = a0;
  for (int i = 0; i < n; ++i) {
    const RobotBody& b = m.bodies[i];
    const RigidPose& X = s->X[i];
    const SpatialMotion vj{b.motion.v * qd[i], b.motion.w * qd[i]};
    SpatialMotion& v = s->v[i];
    SpatialMotion& a = s->a[i];
    if (b.parent < 0) {
      v = vj;
      a = ToChild(X, base_a);
    } else {
      v = ToChild(X, s->v[b.parent]);
      v.v += vj.v;
      v.w += vj.w;
      a = ToChild(X, s->a[b.parent]);
    }
    // Spatial acceleration: the parent's, the joint's, and v x vj (S is constant in the body).
    const SpatialMotion c = CrossMotion(v, vj);
    a.v += c.v;
    a.w += c.w;
    if (qdd != nullptr) {
      a.v += b.motion.v * qdd[i];
      a.w += b.motion.w * qdd[i];
    }
    const SpatialForce Ia = Times(b.inertia, a);
    const SpatialForce vIv = CrossForce(v, Times(b.inertia, v));
    s->f[i].f = Ia.f + vIv.f;
    s->f[i].n = Ia.n + vIv.n;
  }
  for (int i = n - 1; i >= 0; --i) {
    const RobotBody& b = m.bodies[i];
    tau[i] = Dot(b.motion, s->f[i]);
    if (b.parent >= 0) {
      const SpatialForce up = ToParent(s->X[i], s->f[i]);
      s->f[b.parent].f += up.f;
      s->f[b.parent].n += up.n;
    }
  }
}

// C(q, qd) qd by Newton-Euler in base coordinates about the base origin, with s->v holding each
// joint's S_i and s->composite each body's own inertia, both in those coordinates. A vector fixed
// in body i changes in base coordinates as V_i x (.), so a body's acceleration at qdd = 0 gains
// V_i x S_i qd_i over its parent's; forces are summed up the tree without transforms.
void BaseFrameCoriolis(const RobotModel::Impl& m, const double* qd, RobotEvaluation::Scratch* s,
                       double* coriolis) {
  const int n = static_cast<int>(m.bodies.size());
  for (int i = 0; i < n; ++i) {
    const RobotBody& b = m.bodies[i];
    const SpatialMotion& S = s->v[i];
    const SpatialMotion vj{S.v * qd[i], S.w * qd[i]};
    SpatialMotion& V = s->base_velocity[i];
    SpatialMotion& acc = s->base_acceleration[i];
    if (b.parent >= 0) {
      V.v = s->base_velocity[b.parent].v + vj.v;
      V.w = s->base_velocity[b.parent].w + vj.w;
      acc = s->base_acceleration[b.parent];
    } else {
      V = vj;
      acc = SpatialMotion{};
    }
    const SpatialMotion c = CrossMotion(V, vj);
    acc.v += c.v;
    acc.w += c.w;
    const SpatialInertia& I = s->composite[i];
    const SpatialForce Ia = Times(I, acc);
    const SpatialForce vIv = CrossForce(V, Times(I, V));
    s->f[i].f = Ia.f + vIv.f;
    s->f[i].n = Ia.n + vIv.n;
  }
  for (int i = n - 1; i >= 0; --i) {
    coriolis[i] = Dot(s->v[i], s->f[i]);
    const int parent = m.bodies[i].parent;
    if (parent >= 0) {
      s->f[parent].f += s->f[i].f;
      s->f[parent].n += s->f[i].n;
    }
  }
}

// The torque at a joint of motion S (base coordinates, about the base origin) that holds a
// subtree of mass `mass` and first moment `moment` (base coordinates) still against `gravity`:
// S . (I_c a) with a the base's upward acceleration -gravity, i.e. the force -m g at the origin
// with the moment -h x g.
inline double HoldingTorque(const SpatialMotion& S, double mass, const Vector3d& moment,
                            const Vector3d& gravity) {
  return -mass * S.v.dot(gravity) - S.w.dot(moment.cross(gravity));
}

// Each joint's S_i (into s->v) and each body's own inertia (into s->composite) in base
// coordinates about the base origin, from Kinematics' T.
void BaseCoordinates(const RobotModel::Impl& m, RobotEvaluation::Scratch* s) {
  const int n = static_cast<int>(m.bodies.size());
  for (int i = 0; i < n; ++i) {
    const RigidPose& T = s->T[i];
    SpatialMotion& S = s->v[i];  // reused as S_i in base coordinates
    S.w.noalias() = T.R * m.bodies[i].motion.w;
    S.v.noalias() = T.R * m.bodies[i].motion.v;
    S.v += T.p.cross(S.w);
    s->composite[i] = SpatialInertia{};
    AddToParent(T, m.bodies[i].inertia, &s->composite[i]);
  }
}

// The requested frames' poses, Jacobians (joint columns) and velocities relative to the base,
// in its axes, from Kinematics' T; `base_twist` (null: a fixed base) adds the base's own motion.
void EvaluateFrames(const RobotModel::Impl& m, const RobotEvaluation::Scratch& s, const double* qd,
                    const double* base_twist, RobotEvaluation* out) {
  for (std::size_t k = 0; k < out->frames.size(); ++k) {
    const RobotFrameRef& ref = m.frames[s.frame_indices[k]];
    RobotEvaluation::FrameState& f = out->frames[k];
    if (ref.body < 0) {
      f.rotation = ref.offset.R;
      f.position = ref.offset.p;
    } else {
      const RigidPose& T = s.T[ref.body];
      f.rotation.noalias() = T.R * ref.offset.R;
      f.position = T.p;
      f.position.noalias() += T.R * ref.offset.p;
    }
    // Column j: body j's joint twist in base axes about the frame's origin.
    f.jacobian.setZero();
    for (int j = ref.body; j >= 0; j = m.bodies[j].parent) {
      const RigidPose& T = s.T[j];
      const Vector3d w = T.R * m.bodies[j].motion.w;
      const Vector3d v = T.R * m.bodies[j].motion.v + w.cross(f.position - T.p);
      f.jacobian.block<3, 1>(0, j) = v;
      f.jacobian.block<3, 1>(3, j) = w;
    }
    // Only the columns of the frame's ancestors are non-zero (a fixed-size sum: Eigen's dynamic
    // matrix-vector product costs more than the Jacobian for a 7-joint arm).
    f.velocity.setZero();
    for (int j = ref.body; j >= 0; j = m.bodies[j].parent)
      f.velocity += f.jacobian.block<6, 1>(0, j) * qd[j];
    if (base_twist != nullptr) {
      const Vector3d vb(base_twist[0], base_twist[1], base_twist[2]);
      const Vector3d wb(base_twist[3], base_twist[4], base_twist[5]);
      f.velocity.head<3>() += vb + wb.cross(f.position);
      f.velocity.tail<3>() += wb;
    }
  }
}

}  // namespace

void RobotModel::Evaluate(const double* q, const double* qd, const Eigen::Vector3d& gravity,
                          bool dynamics, RobotEvaluation* out) const {
  const Impl& m = *impl_;
  RobotEvaluation::Scratch& s = *out->scratch_;
  const int n = num_joints();
  Kinematics(m, q, &s);
  EvaluateFrames(m, s, qd, nullptr, out);
  if (!dynamics) return;
  // Everything below is in base coordinates about the base origin: S_i, each body's inertia and
  // the composites. There a joint's motion needs no transform to its parent frame, so both
  // passes are plain sums down and up the tree (about half the work of Newton-Euler in body
  // frames), and a subtree's inertia is the sum of its bodies'.
  BaseCoordinates(m, &s);
  BaseFrameCoriolis(m, qd, &s, out->coriolis.data());
  // M and g: composite rigid bodies, M_ij = S_j . (I_c,i S_i) with no transforms up the tree.
  for (int i = n - 1; i >= 0; --i) {
    const RobotBody& b = m.bodies[i];
    const SpatialInertia& Ic = s.composite[i];
    if (b.parent >= 0) {
      SpatialInertia& P = s.composite[b.parent];
      P.m += Ic.m;
      P.h += Ic.h;
      P.I += Ic.I;
    }
    const SpatialForce F = Times(Ic, s.v[i]);
    out->mass(i, i) = Dot(s.v[i], F);
    for (int j = b.parent; j >= 0; j = m.bodies[j].parent)
      out->mass(i, j) = out->mass(j, i) = Dot(s.v[j], F);
    out->gravity[i] = HoldingTorque(s.v[i], Ic.m, Ic.h, gravity);
  }
}

void RobotModel::EvaluateFloatingBase(const double* q, const double* qd, const double* base_twist,
                                      const Eigen::Vector3d& gravity_in_base,
                                      RobotEvaluation* out) const {
  const Impl& m = *impl_;
  RobotEvaluation::Scratch& s = *out->scratch_;
  const int n = num_joints();
  Kinematics(m, q, &s);
  EvaluateFrames(m, s, qd, base_twist, out);
  // As in Evaluate: S_i and each body's inertia in the root's coordinates about its origin. The
  // root moves, but at this instant its axes can be taken as an inertial frame: the sums hold
  // with every velocity offset by the root's twist V0. The root's own coordinates u_b = V0 (a
  // body-axes twist) need no bias term: V0 x V0 = 0.
  BaseCoordinates(m, &s);
  const SpatialMotion V0{Vector3d(base_twist[0], base_twist[1], base_twist[2]),
                         Vector3d(base_twist[3], base_twist[4], base_twist[5])};
  // Gravity enters as an upward acceleration of the root, so h includes g(q).
  const SpatialMotion a0{-gravity_in_base, Vector3d::Zero()};
  // h: Newton-Euler at u' = 0 down the tree, then summed up it (joints: S_i . f, root: the sum).
  for (int i = 0; i < n; ++i) {
    const RobotBody& b = m.bodies[i];
    const SpatialMotion& S = s.v[i];
    const SpatialMotion vj{S.v * qd[i], S.w * qd[i]};
    const SpatialMotion& V_parent = b.parent >= 0 ? s.base_velocity[b.parent] : V0;
    const SpatialMotion& a_parent = b.parent >= 0 ? s.base_acceleration[b.parent] : a0;
    SpatialMotion& V = s.base_velocity[i];
    SpatialMotion& acc = s.base_acceleration[i];
    V.v = V_parent.v + vj.v;
    V.w = V_parent.w + vj.w;
    const SpatialMotion c = CrossMotion(V, vj);
    acc.v = a_parent.v + c.v;
    acc.w = a_parent.w + c.w;
    const SpatialInertia& I = s.composite[i];
    const SpatialForce Ia = Times(I, acc);
    const SpatialForce vIv = CrossForce(V, Times(I, V));
    s.f[i].f = Ia.f + vIv.f;
    s.f[i].n = Ia.n + vIv.n;
  }
  const SpatialInertia root = ToInertia(m.root_inertia);
  SpatialForce base = Times(root, a0);
  const SpatialForce root_vIv = CrossForce(V0, Times(root, V0));
  base.f += root_vIv.f;
  base.n += root_vIv.n;
  Vector& h = out->floating_bias;
  for (int i = n - 1; i >= 0; --i) {
    h[6 + i] = Dot(s.v[i], s.f[i]);
    SpatialForce& up = m.bodies[i].parent >= 0 ? s.f[m.bodies[i].parent] : base;
    up.f += s.f[i].f;
    up.n += s.f[i].n;
  }
  h.head<3>() = base.f;
  h.segment<3>(3) = base.n;
  // M by composite rigid bodies: the joints' block as in Evaluate, the base's row of joint i the
  // momentum I_c,i S_i of its subtree, the base's block the whole robot's spatial inertia.
  Matrix& M = out->floating_mass;
  SpatialInertia total = root;
  for (int i = n - 1; i >= 0; --i) {
    const RobotBody& b = m.bodies[i];
    const SpatialInertia& Ic = s.composite[i];
    SpatialInertia& P = b.parent >= 0 ? s.composite[b.parent] : total;
    P.m += Ic.m;
    P.h += Ic.h;
    P.I += Ic.I;
    const SpatialForce F = Times(Ic, s.v[i]);
    M(6 + i, 6 + i) = Dot(s.v[i], F);
    for (int j = b.parent; j >= 0; j = m.bodies[j].parent)
      M(6 + i, 6 + j) = M(6 + j, 6 + i) = Dot(s.v[j], F);
    M.block<3, 1>(0, 6 + i) = F.f;
    M.block<3, 1>(3, 6 + i) = F.n;
    M.block<1, 3>(6 + i, 0) = F.f.transpose();
    M.block<1, 3>(6 + i, 3) = F.n.transpose();
    // g(q) as in Evaluate, from the same composite: the torques that would hold the joints still
    // were the root held (the plant's gravity_torque output), without a second kinematics pass.
    out->gravity[i] = HoldingTorque(s.v[i], Ic.m, Ic.h, gravity_in_base);
  }
  // [f; n] = [m v + w x h; I w + h x v] as a matrix acting on [v; w].
  Matrix3d hx;
  hx << 0, -total.h.z(), total.h.y(), total.h.z(), 0, -total.h.x(), -total.h.y(), total.h.x(), 0;
  M.topLeftCorner<3, 3>() = total.m * Matrix3d::Identity();
  M.block<3, 3>(0, 3) = -hx;
  M.block<3, 3>(3, 0) = hx;
  M.block<3, 3>(3, 3) = total.I;
}

void RobotModel::GravityTorque(const double* q, const Eigen::Vector3d& gravity,
                               RobotEvaluation* scratch, double* tau) const {
  const Impl& m = *impl_;
  RobotEvaluation::Scratch& s = *scratch->scratch_;
  const int n = num_joints();
  Kinematics(m, q, &s);
  // Only each subtree's mass and first moment matter: gravity acts at its centre of mass.
  for (int i = 0; i < n; ++i) {
    const RigidPose& T = s.T[i];
    const SpatialInertia& I = m.bodies[i].inertia;
    s.composite[i].m = I.m;
    s.composite[i].h.noalias() = T.R * I.h;
    s.composite[i].h += I.m * T.p;
  }
  for (int i = n - 1; i >= 0; --i) {
    const RobotBody& b = m.bodies[i];
    const RigidPose& T = s.T[i];
    SpatialMotion S;
    S.w.noalias() = T.R * b.motion.w;
    S.v.noalias() = T.R * b.motion.v;
    S.v += T.p.cross(S.w);
    const SpatialInertia& Ic = s.composite[i];
    tau[i] = HoldingTorque(S, Ic.m, Ic.h, gravity);
    if (b.parent >= 0) {
      s.composite[b.parent].m += Ic.m;
      s.composite[b.parent].h += Ic.h;
    }
  }
}

void RobotModel::InverseDynamics(const double* q, const double* qd, const double* qdd,
                                 const Eigen::Vector3d& gravity, RobotEvaluation* scratch,
                                 double* tau) const {
  Kinematics(*impl_, q, scratch->scratch_.get());
  NewtonEuler(*impl_, qd, qdd, -gravity, scratch->scratch_.get(), tau);
}

Matrix RobotModel::MassMatrix(const Vector& q) const {
  RobotEvaluation e = MakeEvaluation();
  const Vector qd = Vector::Zero(num_joints());
  Evaluate(q.data(), qd.data(), Eigen::Vector3d::Zero(), true, &e);
  return e.mass;
}

Vector RobotModel::CoriolisTimesQd(const Vector& q, const Vector& qd) const {
  RobotEvaluation e = MakeEvaluation();
  Evaluate(q.data(), qd.data(), Eigen::Vector3d::Zero(), true, &e);
  return e.coriolis;
}

Vector RobotModel::GravityTorque(const Vector& q, const Eigen::Vector3d& gravity) const {
  RobotEvaluation e = MakeEvaluation();
  const Vector qd = Vector::Zero(num_joints());
  Evaluate(q.data(), qd.data(), gravity, true, &e);
  return e.gravity;
}

Eigen::Matrix4d RobotModel::FramePose(const Vector& q, const std::string& link) const {
  RobotEvaluation e = MakeEvaluation({FrameIndex(link)});
  const Vector qd = Vector::Zero(num_joints());
  Evaluate(q.data(), qd.data(), Eigen::Vector3d::Zero(), false, &e);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = e.frames[0].rotation;
  T.topRightCorner<3, 1>() = e.frames[0].position;
  return T;
}

Matrix RobotModel::FrameJacobian(const Vector& q, const std::string& link) const {
  RobotEvaluation e = MakeEvaluation({FrameIndex(link)});
  const Vector qd = Vector::Zero(num_joints());
  Evaluate(q.data(), qd.data(), Eigen::Vector3d::Zero(), false, &e);
  return e.frames[0].jacobian;
}

}  // namespace handsim
