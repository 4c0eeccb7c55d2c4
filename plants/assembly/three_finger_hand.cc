#include "plants/assembly/three_finger_hand.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "framework/check.h"

namespace handsim::assembly {
namespace {

using Dimensions = assembly::BoltGraspDimensions;

constexpr double kDegree = std::numbers::pi / 180;
constexpr double kMaxLinkLength = 1.0;       // [m]: a finger link, not an arm
constexpr double kMaxLinkDiameter = 0.1;     // [m]
constexpr double kMaxElasticModulus = 1e13;  // [Pa]: above any solid (diamond ~1.2e12)

// The grasp angles are joint angles from the straight finger, whose l1 points along +z: the grasp
// can only be reached if ThreeFingerBoltGrasp's l1 is vertical too.
static_assert(Dimensions::kLinkInclinations[0] == 0,
              "ThreeFingerHand assumes l1 parallel to the bolt axis in ThreeFingerBoltGrasp");

bool InHalfOpen(double x, double max) { return x > 0 && x <= max; }

void CheckFinger(int finger) {
  if (finger < 0 || finger >= kHandFingers)
    throw std::out_of_range("ThreeFingerHandKinematics: finger index must be 0, 1 or 2");
}

// z' and e_t' of a finger turned by q1 about -e_r (Rodrigues with -e_r x z = e_t and
// -e_r x e_t = -z).
void AbductedAxes(const Eigen::Vector3d& e_t, double q1, Eigen::Vector3d* z_turned,
                  Eigen::Vector3d* e_t_turned) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const double c = std::cos(q1), s = std::sin(q1);
  *z_turned = c * z + s * e_t;
  *e_t_turned = c * e_t - s * z;
}

// The checks of Validate, for either kind of `who` (a System or a name); each message is built
// only on failure so that validating a good geometry allocates nothing.
template <typename Who>
void ValidateGeometry(const ThreeFingerHandGeometry& g, const Who& who) {
  const auto not_allowed = [](const char* field, int index, const char* allowed, double value) {
    return std::string("'") + field + (index >= 0 ? "[" + std::to_string(index) + "]" : "") +
           "' must be " + allowed + ", not " + FormatNumber(value);
  };
  for (int k = 0; k < kFingerJoints; ++k)
    HANDSIM_THROW_UNLESS(InHalfOpen(g.link_lengths[k], kMaxLinkLength), who,
                         not_allowed("link_lengths", k, "in (0, 1] m", g.link_lengths[k]));
  for (int i = 0; i < kHandFingers; ++i) {
    HANDSIM_THROW_UNLESS(std::isfinite(g.finger_azimuths[i]), who,
                         not_allowed("finger_azimuths", i, "finite (rad)", g.finger_azimuths[i]));
    for (int j = 0; j < 3; ++j)
      HANDSIM_THROW_UNLESS(
          std::isfinite(g.finger_roots[i][j]), who,
          not_allowed("finger_roots", i, "finite in every component (m)", g.finger_roots[i][j]));
  }
  HANDSIM_THROW_UNLESS(InHalfOpen(g.link_diameter, kMaxLinkDiameter), who,
                       not_allowed("link_diameter", -1, "in (0, 0.1] m", g.link_diameter));
  HANDSIM_THROW_UNLESS(InHalfOpen(g.youngs_modulus, kMaxElasticModulus), who,
                       not_allowed("youngs_modulus", -1, "in (0, 1e13] Pa", g.youngs_modulus));
  HANDSIM_THROW_UNLESS(InHalfOpen(g.shear_modulus, kMaxElasticModulus), who,
                       not_allowed("shear_modulus", -1, "in (0, 1e13] Pa", g.shear_modulus));
  HANDSIM_THROW_UNLESS(
      g.contact == stiffness::ContactType::kPointWithFriction ||
          g.contact == stiffness::ContactType::kRigid,
      who,
      not_allowed("contact", -1, "kPointWithFriction or kRigid", static_cast<double>(g.contact)));
}

}  // namespace

void ThreeFingerHandGeometry::Validate(const char* who) const { ValidateGeometry(*this, who); }

void ThreeFingerHandGeometry::Validate(const System& who) const { ValidateGeometry(*this, who); }

std::array<Eigen::Vector3d, kHandFingers> ThreeFingerHandGeometry::BoltGraspFingerRoots() {
  std::array<Eigen::Vector3d, kHandFingers> roots;
  for (int i = 0; i < kHandFingers; ++i) {
    const double psi = Dimensions::kFingerAzimuths[i] * kDegree;
    const Eigen::Vector3d e_r(std::cos(psi), std::sin(psi), 0);
    // Inclination a from +z, positive towards the axis: d = cos(a) z - sin(a) e_r.
    Eigen::Vector3d point = Dimensions::kBoltRadius * e_r;
    for (int k = kFingerJoints - 1; k >= 0; --k) {
      const double a = Dimensions::kLinkInclinations[k] * kDegree;
      point -= Dimensions::kLinkLengths[k] *
               (std::cos(a) * Eigen::Vector3d::UnitZ() - std::sin(a) * e_r);
    }
    roots[i] = point;
  }
  return roots;
}

ThreeFingerHandKinematics::ThreeFingerHandKinematics(const ThreeFingerHandGeometry& geometry)
    : geometry_(geometry) {
  geometry_.Validate("ThreeFingerHandKinematics");
  for (int i = 0; i < kHandFingers; ++i) {
    const double psi = geometry_.finger_azimuths[i];
    basis_[i].e_r = Eigen::Vector3d(std::cos(psi), std::sin(psi), 0);
    basis_[i].e_t = Eigen::Vector3d(-std::sin(psi), std::cos(psi), 0);
  }
}

HandJointVector ThreeFingerHandKinematics::GraspJointAngles() {
  // Flexion theta_k = -inclination_k (the angle of link k from z', positive towards +e_r); the
  // joint angles are the differences between adjacent links.
  const auto& a = Dimensions::kLinkInclinations;
  HandJointVector q;
  for (int i = 0; i < kHandFingers; ++i) {
    q[3 * i + 0] = 0;
    q[3 * i + 1] = -(a[1] - a[0]) * kDegree;
    q[3 * i + 2] = -(a[2] - a[1]) * kDegree;
  }
  return q;
}

const ThreeFingerHandKinematics::FingerBasis& ThreeFingerHandKinematics::Basis(int finger) const {
  CheckFinger(finger);
  return basis_[finger];
}

FingerPose ThreeFingerHandKinematics::Pose(int finger, const Eigen::Vector3d& q) const {
  const FingerBasis& basis = Basis(finger);
  Eigen::Vector3d z_turned, e_t_turned;
  AbductedAxes(basis.e_t, q[0], &z_turned, &e_t_turned);
  const double theta[kFingerJoints] = {0, q[1], q[1] + q[2]};

  FingerPose pose;
  pose.joint_axes = {-basis.e_r, e_t_turned, e_t_turned};
  Eigen::Vector3d point = geometry_.finger_roots[finger];
  for (int k = 0; k < kFingerJoints; ++k) {
    pose.joint_positions[k] = point;
    pose.link_directions[k] = std::cos(theta[k]) * z_turned + std::sin(theta[k]) * basis.e_r;
    point += geometry_.link_lengths[k] * pose.link_directions[k];
  }
  pose.fingertip = point;
  return pose;
}

Eigen::Vector3d ThreeFingerHandKinematics::FingertipPosition(int finger,
                                                             const Eigen::Vector3d& q) const {
  return Pose(finger, q).fingertip;
}

FingerJacobian ThreeFingerHandKinematics::FingertipJacobian(int finger,
                                                            const Eigen::Vector3d& q) const {
  const FingerPose pose = Pose(finger, q);
  FingerJacobian jacobian;
  for (int k = 0; k < kFingerJoints; ++k) {
    // A revolute joint at p_k about a_k moves the tip with a_k x (tip - p_k).
    jacobian.col(k).head<3>() = pose.joint_axes[k].cross(pose.fingertip - pose.joint_positions[k]);
    jacobian.col(k).tail<3>() = pose.joint_axes[k];
  }
  return jacobian;
}

std::array<stiffness::FramePose, kFingerJoints> ThreeFingerHandKinematics::LinkFrames(
    int finger, const Eigen::Vector3d& q) const {
  const FingerPose pose = Pose(finger, q);
  const Eigen::Vector3d& flexion_axis = pose.joint_axes[1];
  std::array<stiffness::FramePose, kFingerJoints> frames;
  for (int k = 0; k < kFingerJoints; ++k) {
    const Eigen::Vector3d& x = pose.link_directions[k];
    frames[k].rotation.col(0) = x;
    frames[k].rotation.col(1) = flexion_axis.cross(x);
    frames[k].rotation.col(2) = flexion_axis;
    frames[k].position = pose.joint_positions[k] + geometry_.link_lengths[k] * x;
  }
  return frames;
}

stiffness::FramePose ThreeFingerHandKinematics::FingertipFrame(int finger,
                                                               const Eigen::Vector3d& q) const {
  const FingerPose pose = Pose(finger, q);
  const Eigen::Vector3d a = -pose.joint_axes[1];
  const Eigen::Vector3d& c = pose.link_directions[2];
  stiffness::FramePose frame;
  frame.rotation.col(0) = a;
  frame.rotation.col(1) = c.cross(a);
  frame.rotation.col(2) = c;
  frame.position = pose.fingertip;
  return frame;
}

stiffness::HandStiffnessModel ThreeFingerHandKinematics::StiffnessModel(
    const HandJointVector& q) const {
  stiffness::HandStiffnessModel hand;
  for (int i = 0; i < kHandFingers; ++i) {
    const Eigen::Vector3d qi = q.segment<kFingerJoints>(kFingerJoints * i);
    stiffness::FingerStiffnessModel finger;
    finger.fingertip_in_object = FingertipFrame(i, qi);
    finger.contact = geometry_.contact;
    // C -> D coordinates; D's origin is the fingertip, where the Jacobian's velocity is taken.
    const Eigen::Matrix3d r_dc = finger.fingertip_in_object.rotation.transpose();
    const Eigen::Vector3d& tip = finger.fingertip_in_object.position;

    const FingerJacobian jacobian_in_c = FingertipJacobian(i, qi);
    finger.jacobian.resize(6, kFingerJoints);
    finger.jacobian.topRows<3>() = r_dc * jacobian_in_c.topRows<3>();
    finger.jacobian.bottomRows<3>() = r_dc * jacobian_in_c.bottomRows<3>();

    const std::array<stiffness::FramePose, kFingerJoints> frames = LinkFrames(i, qi);
    for (int k = 0; k < kFingerJoints; ++k) {
      stiffness::FingerLink link;
      link.section =
          stiffness::SolidCircularSection(geometry_.link_lengths[k], geometry_.link_diameter,
                                          geometry_.youngs_modulus, geometry_.shear_modulus);
      link.pose_in_fingertip.rotation = r_dc * frames[k].rotation;
      link.pose_in_fingertip.position = r_dc * (frames[k].position - tip);
      finger.links.push_back(link);
    }
    hand.fingers.push_back(std::move(finger));
  }
  return hand;
}

ThreeFingerHand::ThreeFingerHand(const ThreeFingerHandGeometry& geometry) : geometry_(geometry) {
  geometry_.Validate(*this);
  const char* const names[kFingerJoints] = {"l1", "l2", "l3"};
  const char* const descriptions[kFingerJoints] = {
      "length of link 1 of every finger (joint 1 to joint 2)",
      "length of link 2 of every finger (joint 2 to joint 3)",
      "length of link 3 of every finger (joint 3 to the fingertip)"};
  for (int k = 0; k < kFingerJoints; ++k)
    link_length_[k] = DeclarePositiveParameter(names[k], geometry_.link_lengths[k], "m",
                                               descriptions[k], kMaxLinkLength);
  DeclareVectorInputPort("joint_angles", kHandJoints);
  DeclareVectorOutputPort("fingertip_positions", 3 * kHandFingers,
                          &ThreeFingerHand::CalcFingertipPositions);
  DeclareVectorOutputPort("fingertip_jacobians", 6 * kFingerJoints * kHandFingers,
                          &ThreeFingerHand::CalcFingertipJacobians);
}

ThreeFingerHandKinematics ThreeFingerHand::GetKinematics(const Context& context) const {
  ThreeFingerHandGeometry geometry = geometry_;
  for (int k = 0; k < kFingerJoints; ++k)
    geometry.link_lengths[k] = context.get_numeric_parameter_scalar(link_length_[k]);
  return ThreeFingerHandKinematics(geometry);
}

void ThreeFingerHand::CalcFingertipPositions(const Context& context, VectorView y) const {
  const ThreeFingerHandKinematics kinematics = GetKinematics(context);
  const ConstVectorView q = EvalVectorInput(context, InputPortIndex{0});
  for (int i = 0; i < kHandFingers; ++i)
    y.segment<3>(3 * i) =
        kinematics.FingertipPosition(i, q.segment<kFingerJoints>(kFingerJoints * i));
}

void ThreeFingerHand::CalcFingertipJacobians(const Context& context, VectorView y) const {
  using RowMajorJacobian = Eigen::Matrix<double, 6, kFingerJoints, Eigen::RowMajor>;
  constexpr int kBlock = 6 * kFingerJoints;
  const ThreeFingerHandKinematics kinematics = GetKinematics(context);
  const ConstVectorView q = EvalVectorInput(context, InputPortIndex{0});
  for (int i = 0; i < kHandFingers; ++i)
    Eigen::Map<RowMajorJacobian>(y.data() + kBlock * i) =
        kinematics.FingertipJacobian(i, q.segment<kFingerJoints>(kFingerJoints * i));
}

}  // namespace handsim::assembly
