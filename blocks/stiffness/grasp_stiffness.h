// The compliant grasping model of paper 000 (section 1, eq 1-16) as plain functions on Eigen
// types: joint (servo) and structural link compliance of each finger, fingertip stiffness, the
// grasp stiffness of the held object, the contact-force and joint-torque variations under an
// external wrench, and the inverse model (the joint stiffnesses that best realise a grasp
// stiffness), which the paper takes from its references [1], [2] and which is derived here.
//
// Conventions used by every function in this file:
//  - A twist (small displacement) is (translation [m]; rotation [rad]) of a reference point, a
//    wrench is (force [N]; moment about that point [N m]); both in the coordinates of one frame.
//  - A compliance C maps a wrench to the twist it causes (t = C w); a stiffness is K = C^-1.
//  - Joint stiffnesses of a hand are one vector, finger after finger, joint after joint.
//  - The contact frame P_i of the paper is the fingertip frame D_i: the contact point is the
//    origin of D_i.
//  - Contact loads F are the forces (and, for a rigid contact, moments) that the object exerts
//    on the fingertips, in D_i coordinates: the load the fingers carry. The external wrench
//    F_ext is applied to the object about the origin of the object frame C, in C coordinates.
//    So the fingers balance it: G^T dF = F_ext.
//  - Joint torques Gamma = J^T H^T F are the torques these loads exert on the joints (paper
//    eq 1: Gamma = K_theta dtheta, dtheta the deflection the load causes); a motor holding the
//    load applies -Gamma to its link.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "solvers/global_box_search.h"

namespace handsim::stiffness {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// The pose of a frame B in a frame A: x_A = rotation * x_B + position.
struct FramePose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< columns: B's axes in A
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< B's origin in A [m]
};

/// The pose of A in B from the pose of B in A. `rotation` must be a rotation matrix.
FramePose InversePose(const FramePose& b_in_a);

// ---- Joint stiffness and compliance (eq 1-4) ----

/// Eq 2 (one finger) and eq 3 (a hand: the fingers' diagonal blocks one after the other): the
/// diagonal joint stiffness matrix K_theta [N m/rad] from one stiffness per joint. Every
/// stiffness must be finite and > 0 (std::invalid_argument otherwise). Eq 1 is then
/// Gamma = K_theta dtheta.
Eigen::MatrixXd JointStiffnessMatrix(const Eigen::VectorXd& joint_stiffness);
/// Eq 3 from the fingers' joint stiffness vectors: the block-diagonal hand matrix.
Eigen::MatrixXd HandJointStiffnessMatrix(const std::vector<Eigen::VectorXd>& finger_stiffness);
/// Eq 4: C_theta = K_theta^-1 = diag(1 / k_i) [rad/(N m)].
Eigen::MatrixXd JointComplianceMatrix(const Eigen::VectorXd& joint_stiffness);

// ---- Fingertip compliance of one finger (eq 5-8) ----

/// Eq 5: the servo compliance at the fingertip, C_a = J C_theta J^T (6 x 6, frame D), with J the
/// 6 x m fingertip Jacobian in D: (linear velocity of D's origin; angular velocity) = J thetadot.
/// Rank <= m: singular for m < 6 (the structural compliance makes the sum invertible).
Matrix6d ServoCompliance(const Matrix6Xd& jacobian, const Eigen::VectorXd& joint_stiffness);

/// A straight prismatic link seen as a cantilever beam (Euler-Bernoulli, no shear deformation).
struct LinkSection {
  double length = 0;  ///< l [m], > 0
  double E = 0;       ///< Young's modulus [Pa], > 0
  double G = 0;       ///< shear modulus [Pa], > 0
  double A = 0;       ///< cross-section area [m^2], > 0
  double I_y = 0;     ///< second moment of area about the section's y axis [m^4], > 0
  double I_z = 0;     ///< second moment of area about the section's z axis [m^4], > 0
  double I_p = 0;     ///< torsion constant (polar moment for a circular section) [m^4], > 0
};

/// A solid circular section of diameter d [m]: A = pi d^2 / 4, I_y = I_z = pi d^4 / 64,
/// I_p = pi d^4 / 32.
LinkSection SolidCircularSection(double length, double diameter, double youngs_modulus,
                                 double shear_modulus);

/// Eq 6: the compliance of a link clamped at its root and loaded at its free end, in the link
/// frame O_i: origin at the free (distal) end, x along the link from root to free end, y and z
/// the principal axes of the section. The entries, from beam theory (the paper's print differs,
/// see grasp_stiffness.cc):
///   C_xx = l/(EA), C_yy = l^3/(3 E I_z), C_zz = l^3/(3 E I_y),
///   C_(rx,rx) = l/(G I_p), C_(ry,ry) = l/(E I_y), C_(rz,rz) = l/(E I_z),
///   C_(y,rz) = +l^2/(2 E I_z), C_(z,ry) = -l^2/(2 E I_y) (and symmetric).
/// The coupling signs follow from the axes: a force along +y bends the tip towards +y, which
/// turns its x axis towards +y, a rotation about +z; a force along +z turns it towards +z, a
/// rotation about -y. Throws std::invalid_argument for a non-positive or non-finite field.
Matrix6d CantileverCompliance(const LinkSection& link);

/// Eq 7 (errata): the 6 x 6 twist transformation T of a frame O whose pose in D is `o_in_d`
/// (R, p): a twist of a rigid body at O's origin in O coordinates maps to the twist at D's origin
/// in D coordinates, t_D = T t_O, T = [R, [p]x R; 0, R]. Its transpose maps wrenches the other
/// way: w_O = T^T w_D (the same physical load about O, in O coordinates).
Matrix6d TwistTransform(const FramePose& o_in_d);
/// Eq 7: C_D = T C_O T^T. The same physical load gives the same physical displacement.
Matrix6d TransformCompliance(const Matrix6d& compliance_in_o, const FramePose& o_in_d);
/// The stiffness counterpart: K_D = T^-T K_O T^-1 (= (T C_O T^T)^-1 when K_O is invertible,
/// but also valid for a singular K_O).
Matrix6d TransformStiffness(const Matrix6d& stiffness_in_o, const FramePose& o_in_d);

/// One link of a finger: its section and the pose of its frame O_i (eq 6) in the fingertip
/// frame D.
struct FingerLink {
  LinkSection section;
  FramePose pose_in_fingertip;
};

/// Eq 8 (errata: the finger's links l1, l2, l3, any number here): the structural compliance at
/// the fingertip, sum over links of eq 7. A link is loaded through the links distal to it, which
/// move with its free end as a rigid body for its own contribution; the links act in series,
/// so their compliances in one frame add.
Matrix6d FingerStructuralCompliance(const std::vector<FingerLink>& links);

// ---- A hand holding an object (eq 9-16) ----

/// What a contact transmits (the rows of the selection matrix H of eq 14).
enum class ContactType {
  kPointWithFriction,  ///< the three force components (H_i = [I_3 0])
  kRigid,              ///< force and moment (H_i = I_6)
};

struct FingerStiffnessModel {
  /// Fingertip Jacobian in D at D's origin: (linear velocity; angular velocity) = J thetadot,
  /// 6 x m (m >= 1 joints), joint velocities in rad/s.
  Matrix6Xd jacobian;
  /// The finger's links (eq 6-8); may be empty (no structural compliance).
  std::vector<FingerLink> links;
  /// The pose of the fingertip (contact) frame D in the object frame C.
  FramePose fingertip_in_object;
  ContactType contact = ContactType::kPointWithFriction;

  int num_joints() const { return static_cast<int>(jacobian.cols()); }
  int num_transmitted() const { return contact == ContactType::kRigid ? 6 : 3; }
};

/// A hand holding an object in one configuration: everything the forward and inverse models need.
struct HandStiffnessModel {
  std::vector<FingerStiffnessModel> fingers;

  int num_joints() const;       ///< m, the size of a joint stiffness vector
  int num_transmitted() const;  ///< h, the number of rows of H (3 per point contact)
};

/// Eq 9 (errata: one 6 x 6 block per finger): block-diagonal structural compliance, 6n x 6n.
Eigen::MatrixXd HandStructuralCompliance(const HandStiffnessModel& hand);
/// The servo part of eq 10: block-diagonal eq 5 of every finger, 6n x 6n.
Eigen::MatrixXd HandServoCompliance(const HandStiffnessModel& hand,
                                    const Eigen::VectorXd& joint_stiffness);
/// Eq 10: C = C_theta,D + C_s (6n x 6n) [m/N, rad/(N m)].
Eigen::MatrixXd HandFingertipCompliance(const HandStiffnessModel& hand,
                                        const Eigen::VectorXd& joint_stiffness);
/// The fingertip stiffness K = C^-1 of eq 10 (6n x 6n); throws std::invalid_argument if C is
/// singular (a finger with too few joints and no structural compliance).
Eigen::MatrixXd HandFingertipStiffness(const HandStiffnessModel& hand,
                                       const Eigen::VectorXd& joint_stiffness);
/// Eq 14's H: h x 6n, block-diagonal, selecting the transmitted components of each fingertip
/// wrench.
Eigen::MatrixXd ContactSelectionMatrix(const HandStiffnessModel& hand);
/// Eq 14's J: the block-diagonal hand Jacobian, 6n x m.
Eigen::MatrixXd HandJacobian(const HandStiffnessModel& hand);
/// Eq 11's grasp matrix ^P_c J (h x 6): maps a small displacement of the object (twist about
/// C's origin, C coordinates) to the transmitted components of the displacements of the contact
/// points (the points of the object at the origins of D_i, in D_i coordinates):
/// G_i = H_i T_i^-1, T_i the twist transformation of C in D_i. Its transpose maps contact loads to
/// the wrench they make about C: G^T F.
Eigen::MatrixXd GraspMatrix(const HandStiffnessModel& hand);
/// The contact stiffness ^P K of eq 11 (h x h, block-diagonal): K_P = (H C H^T)^-1. At a point
/// contact the fingertip may rotate freely, so its moment stays zero and only the translational
/// compliance block of the fingertip matters (not H K H^T, which would clamp its rotation).
Eigen::MatrixXd ContactStiffness(const HandStiffnessModel& hand,
                                 const Eigen::VectorXd& joint_stiffness);
/// Eq 11: K_C = G^T K_P G (6 x 6, about C's origin in C coordinates).
Matrix6d GraspStiffness(const Eigen::MatrixXd& grasp_matrix,
                        const Eigen::MatrixXd& contact_stiffness);
Matrix6d GraspStiffness(const HandStiffnessModel& hand, const Eigen::VectorXd& joint_stiffness);

/// Eq 12 solved for the displacement: the object's twist dX = K_C^-1 F_ext under an external
/// wrench. Throws std::invalid_argument if K_C is not positive definite.
Vector6d ObjectDisplacement(const Matrix6d& grasp_stiffness, const Vector6d& external_wrench);
/// Eq 13: the contact-load variations dF = K_P G K_C^-1 F_ext (h), in D_i coordinates.
Eigen::VectorXd ContactForceVariation(const Eigen::MatrixXd& contact_stiffness,
                                      const Eigen::MatrixXd& grasp_matrix,
                                      const Matrix6d& grasp_stiffness,
                                      const Vector6d& external_wrench);
/// Eq 14: the joint-torque variations dGamma = J^T H^T dF (m) [N m] (the paper writes
/// J^T H^T H dF with dF the full 6n fingertip wrench; here dF already holds only the h
/// transmitted components, so H^T re-inserts the zero moments).
Eigen::VectorXd JointTorqueVariation(const HandStiffnessModel& hand,
                                     const Eigen::VectorXd& contact_force_variation);
/// Gamma_0 of eq 16: the joint torques J^T H^T F_0 of the imposed grasp loads F_0 (h), the
/// loads' torques on the joints. The motors that hold the grip apply the opposite, -J^T H^T F_0
/// (tau = J^T f for the force f = -F_0 each fingertip applies to the object).
Eigen::VectorXd GraspJointTorques(const HandStiffnessModel& hand,
                                  const Eigen::VectorXd& grasp_loads);
/// Eq 15: F = F_0 + dF.
Eigen::VectorXd TotalContactForces(const Eigen::VectorXd& grasp_loads,
                                   const Eigen::VectorXd& contact_force_variation);
/// Eq 16: Gamma_C = Gamma_0 + dGamma.
Eigen::VectorXd TotalJointTorques(const Eigen::VectorXd& grasp_joint_torques,
                                  const Eigen::VectorXd& joint_torque_variation);

/// Every intermediate product of the forward model for one joint stiffness vector.
struct GraspStiffnessBreakdown {
  Eigen::MatrixXd fingertip_compliance;  ///< C of eq 10, 6n x 6n
  Eigen::MatrixXd selection;             ///< H, h x 6n
  Eigen::MatrixXd grasp_matrix;          ///< G, h x 6
  Eigen::MatrixXd contact_stiffness;     ///< K_P, h x h
  Matrix6d grasp_stiffness;              ///< K_C of eq 11
};
GraspStiffnessBreakdown EvaluateGraspStiffness(const HandStiffnessModel& hand,
                                               const Eigen::VectorXd& joint_stiffness);

// ---- The inverse model (references [1], [2] of paper 000: derived here) ----

/// The distance between a realised and a desired grasp stiffness used by the inverse model:
/// || log(K_d^-1/2 K_C K_d^-1/2) ||_F, dimensionless. It is zero only for K_C = K_d, does not
/// depend on units or on the frame, weighs every direction by its relative error (a direction
/// where K_C is e times K_d contributes 1, whether stiff or soft), and is the same for the
/// compliances (too soft by a factor counts as much as too stiff by it). Both must be symmetric
/// positive definite (std::invalid_argument otherwise).
double GraspStiffnessDistance(const Matrix6d& realised, const Matrix6d& desired);

struct InverseStiffnessOptions {
  double k_min = 0.05;  ///< smallest joint stiffness [N m/rad], > 0
  double k_max = 50;    ///< largest joint stiffness [N m/rad], >= k_min, finite
  /// Weights of the axes (x, y, z, rx, ry, rz of C) in the distance: the residual is
  /// W log(K_d^-1/2 K_C K_d^-1/2) W, W = diag(weights), each >= 0, not all 0.
  Vector6d weights = Vector6d::Ones();
  int max_iterations = 200;
  double tolerance = 1e-12;  ///< stop when a step lowers the squared distance by less (relative)
};

struct InverseStiffnessResult {
  Eigen::VectorXd joint_stiffness;  ///< k [N m/rad], one per joint, in [k_min, k_max]
  Matrix6d grasp_stiffness;         ///< K_C realised by it (eq 11)
  /// The weighted distance ||W log(K_d^-1/2 K_C K_d^-1/2) W||_F; with the default unit weights
  /// it is GraspStiffnessDistance(grasp_stiffness, K_desired).
  double residual = 0;
  int iterations = 0;
  bool converged = false;  ///< a local minimum was reached within max_iterations
};

/// The diagonal joint stiffness (one value per joint, within [k_min, k_max]) whose grasp
/// stiffness (eq 5-11) is closest to `desired` (symmetric positive definite, about C in C) in
/// the sense of GraspStiffnessDistance: a bounded nonlinear least-squares problem in
/// u_j = log k_j, solved by Levenberg-Marquardt with an exact Jacobian (dK_C/du_j is the rank-one
/// c_j b_j b_j^T, b_j = G_i^T K_P,i H J_i e_j) and a box-constrained subproblem at each step.
/// Started from the geometric mean of the bounds and from the best uniform stiffness.
/// Throws std::invalid_argument for bad bounds or weights, a desired stiffness that is not
/// symmetric positive definite, or a singular configuration: a grasp matrix of rank < 6 (the
/// contacts do not hold the object) or a finger at a kinematic singularity (rank H_i J_i <
/// min(m_i, h_i): its joints do not move the contact point independently).
InverseStiffnessResult SolveJointStiffness(const HandStiffnessModel& hand,
                                           const Matrix6d& desired_grasp_stiffness,
                                           const InverseStiffnessOptions& options = {});

/// The same problem as SolveJointStiffness (the same weighted distance in u = log k over the same
/// box, the same checks), searched globally: solvers::MinimiseOverBox on 0.5 ||r(u)||^2 with its
/// exact gradient J^T r (a multistart of bounded SLSQP searches from a Sobol sequence, or
/// DIRECT-L), then Levenberg-Marquardt from the best point found, which keeps it if no step lowers
/// the distance. A check of the local solver: on a problem with several basins it is not misled by
/// its starts. Much slower (`search.max_evaluations` forward models). `iterations` counts the
/// final Levenberg-Marquardt's, `converged` is its own.
InverseStiffnessResult SolveJointStiffnessGlobally(
    const HandStiffnessModel& hand, const Matrix6d& desired_grasp_stiffness,
    const InverseStiffnessOptions& options = {},
    const solvers::GlobalBoxSearchOptions& search = {});

}  // namespace handsim::stiffness
