// ThreeFingerHand: the kinematics of paper 000's three-finger hand (Fig 2; each finger three
// revolute joints) as functions of its nine joint angles -- fingertip positions, geometric
// Jacobians, link frames and the compliant grasping model of assembly::ThreeFingerBoltGrasp at
// any configuration -- and a block that outputs the fingertip positions and Jacobians.
//
// Frames and joints (those of assembly::ThreeFingerBoltGrasp, generalised to any angles):
//  - Everything is in the object/palm frame C of ThreeFingerBoltGrasp: z along the bolt axis
//    towards its tip, the palm on the -z side. Finger i has the azimuth psi_i about z from x,
//    e_r = (cos psi_i, sin psi_i, 0) (outwards), e_t = (-sin psi_i, cos psi_i, 0).
//  - Joint 1 sits at the finger root (a point fixed in C) and turns about -e_r (abduction: it
//    tilts the finger out of its plane towards +e_t). Joints 2 and 3 sit at the roots of l2 and
//    l3 and turn about the flexion axis e_t' = R1(q1) e_t, e_t turned with the finger by joint 1.
//  - A positive angle is a right-handed turn about the axis just named. q = 0 is the straight
//    finger: l1, l2, l3 all along +z. With z' = R1(q1) z, link k points along
//      d_k = cos(theta_k) z' + sin(theta_k) e_r,  theta_1 = 0, theta_2 = q2, theta_3 = q2 + q3,
//    so flexion towards the bolt axis (-e_r) is a negative angle. ThreeFingerBoltGrasp's link
//    inclinations (0, -30, 90 deg from +z, positive towards the axis) are
//    q = GraspJointAngles() = (0, +30, -120) deg for every finger.
//  - Joint angle vectors of the hand: finger 0 joints 1-3, finger 1 joints 1-3, finger 2 joints
//    1-3 (the order of ThreeFingerBoltGrasp's joint stiffnesses).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <numbers>

#include "blocks/stiffness/grasp_stiffness.h"
#include "framework/leaf_system.h"
#include "plants/assembly/three_finger_bolt_grasp.h"

namespace handsim::assembly {

inline constexpr int kHandFingers = 3;
inline constexpr int kFingerJoints = 3;
inline constexpr int kHandJoints = kHandFingers * kFingerJoints;

using HandJointVector = Eigen::Matrix<double, kHandJoints, 1>;
/// A finger's fingertip Jacobian: (linear velocity [m/s]; angular velocity [rad/s]) = J qdot.
using FingerJacobian = Eigen::Matrix<double, 6, kFingerJoints>;

/// The dimensions of the hand. The defaults are those of assembly::ThreeFingerBoltGrasp
/// (assembly::BoltGraspDimensions): the finger roots are placed so that GraspJointAngles() puts
/// the fingertips on the bolt's contact points.
struct ThreeFingerHandGeometry {
  using Dimensions = assembly::BoltGraspDimensions;

  /// l1, l2, l3 [m], each in (0, 1]: from joint 1 to joint 2, joint 2 to joint 3, joint 3 to the
  /// fingertip (contact point). The three fingers are alike.
  std::array<double, kFingerJoints> link_lengths = {
      Dimensions::kLinkLengths[0], Dimensions::kLinkLengths[1], Dimensions::kLinkLengths[2]};
  /// psi_i [rad], finite: the azimuth of finger i's plane about z of C, from x.
  std::array<double, kHandFingers> finger_azimuths = {
      Dimensions::kFingerAzimuths[0] * (std::numbers::pi / 180),
      Dimensions::kFingerAzimuths[1] * (std::numbers::pi / 180),
      Dimensions::kFingerAzimuths[2] * (std::numbers::pi / 180)};
  /// The position of finger i's joint 1 in C [m], every component finite. The default puts it
  /// 20 mm from the bolt axis along e_r and 71 mm below the contact plane (BoltGraspFingerRoots).
  std::array<Eigen::Vector3d, kHandFingers> finger_roots = BoltGraspFingerRoots();
  /// [m], in (0, 0.1]: the links are solid round rods (only the stiffness model uses it).
  double link_diameter = Dimensions::kLinkDiameter;
  /// E of the link material [Pa], in (0, 1e13] (only the stiffness model uses it).
  double youngs_modulus = assembly::kAluminiumYoungsModulus;
  /// G of the link material [Pa], in (0, 1e13] (only the stiffness model uses it).
  double shear_modulus = assembly::kAluminiumShearModulus;
  /// What each fingertip contact transmits (only the stiffness model uses it).
  stiffness::ContactType contact = stiffness::ContactType::kPointWithFriction;

  /// Throws DiagramError naming `who`, the field, its unit and valid range for a value outside
  /// the ranges above. Allocates nothing when every field is valid. A System `who` (a block
  /// checking its geometry, usually *this) is named by its path or C++ type.
  void Validate(const char* who = "ThreeFingerHandGeometry") const;
  void Validate(const System& who) const;

  /// Finger i's joint 1 in ThreeFingerBoltGrasp: reached from its contact point
  /// kBoltRadius e_r by walking back along l3, l2, l1 at the grasp inclinations.
  static std::array<Eigen::Vector3d, kHandFingers> BoltGraspFingerRoots();
};

/// One finger at one configuration, everything in C.
struct FingerPose {
  /// Joint k's position [m]: joint 1 at the root, joints 2 and 3 at the roots of l2 and l3.
  std::array<Eigen::Vector3d, kFingerJoints> joint_positions;
  /// Joint k's unit axis: -e_r, e_t', e_t'.
  std::array<Eigen::Vector3d, kFingerJoints> joint_axes;
  /// Link k's unit direction d_k, from its root to its distal end.
  std::array<Eigen::Vector3d, kFingerJoints> link_directions;
  Eigen::Vector3d fingertip;  ///< the distal end of l3 [m]
};

/// Forward kinematics of the hand (plain functions of the joint angles; no Context). The
/// position, pose and Jacobian functions allocate nothing. `finger` is 0, 1 or 2
/// (std::out_of_range otherwise); finger joint angles are (q1, q2, q3) [rad].
class ThreeFingerHandKinematics {
 public:
  /// Validates `geometry` (DiagramError, see ThreeFingerHandGeometry::Validate).
  explicit ThreeFingerHandKinematics(const ThreeFingerHandGeometry& geometry = {});

  const ThreeFingerHandGeometry& geometry() const { return geometry_; }

  /// The angles [rad] at which the hand is in ThreeFingerBoltGrasp's configuration (with the
  /// default geometry): (0, 30, -120) deg for every finger, from the link inclinations of
  /// assembly::BoltGraspDimensions.
  static HandJointVector GraspJointAngles();

  /// Joint positions and axes, link directions and the fingertip of finger `finger`.
  FingerPose Pose(int finger, const Eigen::Vector3d& q) const;
  /// The fingertip (distal end of l3) in C [m].
  Eigen::Vector3d FingertipPosition(int finger, const Eigen::Vector3d& q) const;
  /// The geometric Jacobian in C: rows 0-2 the velocity of the fingertip point [m/s], rows 3-5
  /// the angular velocity of l3 [rad/s], per unit joint rate; column k = (a_k x (tip - p_k); a_k).
  FingerJacobian FingertipJacobian(int finger, const Eigen::Vector3d& q) const;
  /// The link frames O_k (stiffness::CantileverCompliance) in C: origin at link k's distal end,
  /// x = d_k, z = e_t' (the flexion axis), y = z x x. Fixed to their links.
  std::array<stiffness::FramePose, kFingerJoints> LinkFrames(int finger,
                                                             const Eigen::Vector3d& q) const;
  /// The fingertip (contact) frame D in C, fixed to l3: origin at the fingertip, c = d_3 (along
  /// l3 towards its tip: the inward contact normal when l3 points at the bolt), a = -e_t',
  /// b = c x a. At GraspJointAngles() these are ThreeFingerBoltGrasp's a, b = z, c = -e_r.
  stiffness::FramePose FingertipFrame(int finger, const Eigen::Vector3d& q) const;

  /// The compliant grasping model at configuration q (9 angles, hand order), built as
  /// ThreeFingerBoltGrasp builds it: per finger the Jacobian in D, the link frames O_k in D with
  /// solid circular sections (link_diameter, youngs_modulus, shear_modulus) and D in C; contact
  /// type from the geometry. At GraspJointAngles() with the default geometry it reproduces
  /// ThreeFingerBoltGrasp(). Allocates (it returns std::vectors): not for a hot path.
  stiffness::HandStiffnessModel StiffnessModel(const HandJointVector& q) const;

 private:
  struct FingerBasis {
    Eigen::Vector3d e_r, e_t;
  };
  const FingerBasis& Basis(int finger) const;

  ThreeFingerHandGeometry geometry_;
  std::array<FingerBasis, kHandFingers> basis_;
};

/// The hand as a block: input "joint_angles" (9) [rad], hand order. Outputs (direct
/// feedthrough, allocation-free):
///  - "fingertip_positions" (9) [m]: the three fingertips in C, finger 0 first;
///  - "fingertip_jacobians" (54): the three FingerJacobians (6 x 3, in C, linear rows [m/rad],
///    angular rows [1]), finger after finger, each row-major: entry (r, k) of finger i at
///    18 i + 3 r + k.
/// Parameters: "l1", "l2", "l3" [m] in (0, 1], the link lengths of every finger (defaults from
/// the geometry). The finger azimuths and roots, and the link section and material, are
/// structural: constructor arguments only. Throws DiagramError for an invalid geometry.
class ThreeFingerHand final : public LeafSystem {
 public:
  explicit ThreeFingerHand(const ThreeFingerHandGeometry& geometry = {});

  /// The kinematics with the link lengths set in `context` (for StiffnessModel at its angles).
  ThreeFingerHandKinematics GetKinematics(const Context& context) const;

 private:
  void CalcFingertipPositions(const Context& context, VectorView y) const;
  void CalcFingertipJacobians(const Context& context, VectorView y) const;

  ThreeFingerHandGeometry geometry_;
  std::array<ParameterIndex, kFingerJoints> link_length_;
};

}  // namespace handsim::assembly
