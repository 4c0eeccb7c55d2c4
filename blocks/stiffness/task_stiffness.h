// The task-oriented stiffness setting of paper 001 (section II, eq 1-10) as plain functions on
// Eigen types: the endpoint stiffness of a finger and the grasp stiffness of an object, the
// stiffness transmission ratio along a task direction and its hardware range, the division of a
// task behaviour among the fingers by their distance to the goal plane, the virtual object frame
// and internal stiffness, and the choice of joint stiffness from a look-up table of feasible
// settings.
//
// Conventions used by every function in this file:
//  - Positions [m] and directions are in one (world) frame W.
//  - A finger's translational Jacobian J is 3 x m [m/rad]: fingertip velocity = J qdot.
//  - A joint stiffness matrix K_q is m x m, symmetric positive definite [N m/rad].
//  - A Cartesian (endpoint) stiffness K_Cart is 3 x 3 [N/m]: force = K_Cart displacement.
//  - Behaviours (K_task%, K_grasp%) are fractions of the hardware range: 0.06 is 6 %.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <utility>
#include <vector>

namespace handsim::stiffness {

// ---- Endpoint and grasp stiffness (eq 1, 2, 5) ----

/// Eq 2 / eq 5 for one finger: K_Cart = (J K_q^-1 J^T)^-1 [N/m], with `jacobian` the 3 x m
/// translational Jacobian J [m/rad] and `joint_stiffness` K_q (m x m, symmetric positive
/// definite) [N m/rad]. When the finger cannot move its tip in every direction (m < 3 or
/// rank J < 3), J K_q^-1 J^T is singular and the stiffness is defined only in the subspace the
/// finger spans (the range of J): the result is then the pseudo-inverse (J K_q^-1 J^T)^+, the
/// inverse of the compliance on range(J) and zero on its orthogonal complement. Zero, not
/// infinite, stiffness out of the subspace: the finger cannot push there, so it resists nothing
/// along those directions (a displacement there meets no force from it). The rank is judged with
/// a relative tolerance of 1e-10 on the eigenvalues of J K_q^-1 J^T.
/// Throws std::invalid_argument for a Jacobian that is not 3 x m (m >= 1) or not finite, a K_q
/// that is not m x m or not symmetric positive definite.
Eigen::Matrix3d EndpointStiffness(const Eigen::MatrixXd& jacobian,
                                  const Eigen::MatrixXd& joint_stiffness);

/// The grasp matrix G of eq 1 for hard-finger contacts (6 x 3n): column block i maps the contact
/// force f_i [N] at `contact_points[i]` [m] to the wrench it makes on the object about `centre`
/// [m]: (f_i; (p_i - centre) x f_i) [N; N m]. Built from GraspMatrix of grasp_stiffness.h (which
/// is its transpose). Throws std::invalid_argument for no contacts or a non-finite point.
Eigen::MatrixXd HardFingerGraspMatrix(const std::vector<Eigen::Vector3d>& contact_points,
                                      const Eigen::Vector3d& centre);

/// Eq 1: the grasp stiffness K = G K_c G^T (6 x 6, about `centre`: [N/m, N/rad; N, N m/rad]) for
/// hard-finger contacts at `contact_points` [m], with the contact stiffness K_c (3n x 3n [N/m],
/// e.g. the fingers' EndpointStiffness on its diagonal blocks, or eq 2 for the whole hand).
/// Throws std::invalid_argument if K_c is not 3n x 3n, not finite or not symmetric.
Eigen::Matrix<double, 6, 6> HardFingerGraspStiffness(
    const std::vector<Eigen::Vector3d>& contact_points, const Eigen::Vector3d& centre,
    const Eigen::MatrixXd& contact_stiffness);

/// The block-diagonal contact stiffness K_c of eq 1 from one 3 x 3 block per finger [N/m].
Eigen::MatrixXd BlockDiagonalContactStiffness(const std::vector<Eigen::Matrix3d>& finger_blocks);

// ---- Stiffness transmission ratio (eq 3) ----

/// Eq 3, read physically (see task_stiffness.cc): the stiffness capability along `direction`
/// (any non-zero vector; only its direction counts), sigma = 1 / ||K^+ x|| [N/m], x the unit
/// direction. It is the radius along x of the stiffness ellipsoid {K u : ||u|| = 1} (the forces a
/// unit displacement can produce, semi-axes the eigenvalues of K along its eigenvectors): the
/// force along x that the finger applies per metre of displacement. For a diagonal K and an axis
/// direction it is that axis' stiffness. For a singular K (a finger with fewer than 3 effective
/// joints, see EndpointStiffness) the ellipsoid is flat: sigma = 0 along any direction with a
/// component out of range(K) (relative tolerance 1e-9), since the finger cannot push along it.
/// Throws std::invalid_argument for a zero or non-finite direction, or a K that is not
/// symmetric positive semi-definite.
double TransmissionRatio(const Eigen::Matrix3d& cartesian_stiffness,
                         const Eigen::Vector3d& direction);

/// Eq 3 with eq 5: the transmission ratio of a finger (`jacobian` 3 x m [m/rad]) along
/// `direction` at the joint stiffness K_q [N m/rad].
double FingerTransmissionRatio(const Eigen::MatrixXd& jacobian,
                               const Eigen::MatrixXd& joint_stiffness,
                               const Eigen::Vector3d& direction);

/// The range of transmission ratio a finger can reach along a direction [N/m].
struct TransmissionRange {
  double sigma_min = 0;  ///< at the hardware's smallest joint stiffness [N/m]
  double sigma_max = 0;  ///< at its largest [N/m]
};

/// Section II-A: sigma_min and sigma_max of a finger (`jacobian` 3 x m [m/rad]) along
/// `direction`, from the hardware's minimum and maximum joint stiffness matrices [N m/rad]
/// (eq 5 then eq 3). Throws std::invalid_argument if sigma_min > sigma_max (the two K_q are
/// swapped).
TransmissionRange FingerTransmissionRange(const Eigen::MatrixXd& jacobian,
                                          const Eigen::MatrixXd& min_joint_stiffness,
                                          const Eigen::MatrixXd& max_joint_stiffness,
                                          const Eigen::Vector3d& direction);

/// The target of section II-A: sigma_des = sigma_min + K% (sigma_max - sigma_min) [N/m], with the
/// behaviour K% a fraction (0 = the softest setting, 1 = the stiffest). K% is not clipped to
/// [0, 1] (a finger's share of eq 7 may exceed 1: the optimiser then picks the stiffest entry);
/// it must be finite and >= 0. Throws std::invalid_argument otherwise or for sigma_min >
/// sigma_max.
double DesiredTransmissionRatio(const TransmissionRange& range, double behaviour);

// ---- Finger roles (eq 6-7) ----

/// Eq 6: the signed distance delta_i [m] of each fingertip `fingertips[i]` [m] to the goal plane
/// through x_desB = x_Vobj + x_ref with normal x_ref: delta_i = <x_fin,i - x_desB, x_ref/|x_ref|>.
/// `task_vector` x_ref [m] gives the task direction and, by its length, how far beyond the
/// virtual object (eq 8) the goal plane lies. Throws std::invalid_argument for no fingertips or
/// a zero task vector.
Eigen::VectorXd GoalPlaneDistances(const std::vector<Eigen::Vector3d>& fingertips,
                                   const Eigen::Vector3d& task_vector);

/// Section III-b (errata): the shared distance of two coupled (index) fingers, the harmonic mean
/// delta_index = 2 delta_i delta_j / (delta_i + delta_j) [m]. Throws std::invalid_argument if
/// delta_i + delta_j = 0.
double CoupledFingerDistance(double delta_i, double delta_j);

/// Eq 6-7: the behaviour K_i of each finger from its distance delta_i [m] to the goal plane and
/// the task behaviour K_task (> 0; any unit, a fraction in the paper): K_i / delta_i is the same
/// for every finger and 1 / K_task = sum 1 / K_i, so K_i = K_task delta_i sum_j (1 / delta_j).
/// A finger on the goal plane (|delta_i| <= 1e-12 m) takes no part (footnote 2: delta_i = 0 gives
/// K_i -> 0): K_i = 0 and it is left out of the sum of eq 7 (eq 6's "for all delta_i != 0").
/// Throws std::invalid_argument if no finger takes part or if the involved distances differ in
/// sign (the goal plane passes between the fingers: eq 6 would give negative stiffness).
Eigen::VectorXd FingerTaskBehaviours(const Eigen::VectorXd& distances, double task_behaviour);

/// Each finger's role in the task: its distance (after coupling) and behaviour.
struct FingerRoles {
  Eigen::VectorXd distance;   ///< delta_i [m] (eq 6; delta_index for a coupled pair)
  Eigen::VectorXd behaviour;  ///< K_i (eq 7), in the unit of the task behaviour
};

/// Eq 6-7 for a hand: GoalPlaneDistances, then, for `coupled` fingers (the two index fingers that
/// share one joint stiffness), CoupledFingerDistance for both, then FingerTaskBehaviours.
/// Throws std::invalid_argument for a coupled index out of range or a finger coupled to itself.
FingerRoles AssignFingerRoles(const std::vector<Eigen::Vector3d>& fingertips,
                              const Eigen::Vector3d& task_vector, double task_behaviour,
                              std::optional<std::pair<int, int>> coupled = std::nullopt);

// ---- Virtual object frame and internal stiffness (eq 8-9) ----

/// Eq 8: the virtual object position x_Vobj [m], the mean of the fingertips [m].
Eigen::Vector3d VirtualObjectPosition(const std::vector<Eigen::Vector3d>& fingertips);

/// Eq 9: each finger's internal-stiffness direction x_grasp,i = x_Vobj - x_fin,i [m] (towards
/// the virtual object: the direction of the virtual internal contact force).
std::vector<Eigen::Vector3d> GraspDirections(const std::vector<Eigen::Vector3d>& fingertips);

/// Section II-B.2: each finger's internal behaviour K_g,i = K_grasp% / N (K_grasp% >= 0, finite,
/// N >= 1 fingers).
double InternalBehaviourPerFinger(double grasp_behaviour, int num_fingers);

// ---- Optimisation over a look-up table (eq 10) ----

/// One finger's goals for eq 10.
struct FingerStiffnessGoal {
  Eigen::MatrixXd jacobian;         ///< 3 x m translational Jacobian [m/rad]
  Eigen::Vector3d task_direction;   ///< x_ref (non-zero)
  Eigen::Vector3d grasp_direction;  ///< x_grasp,i of eq 9 (non-zero)
  double desired_task_ratio = 0;    ///< sigma_t,des,i [N/m]
  double desired_grasp_ratio = 0;   ///< sigma_g,des,i [N/m]
};

/// The joint stiffness chosen for each finger and what it achieves.
struct StiffnessTableChoice {
  std::vector<int> entry;           ///< index into the table, per finger
  std::vector<double> task_ratio;   ///< sigma_task,i at that entry [N/m]
  std::vector<double> grasp_ratio;  ///< sigma_grasp,i at that entry [N/m]
  std::vector<double> cost;         ///< eq 10's cost of finger i at that entry [N/m]
};

/// Eq 10 by exhaustive search: for each finger, the table entry minimising
/// |sigma_grasp,i - sigma_g,des,i| + |sigma_task,i - sigma_t,des,i| [N/m]. `table[e][i]` is the
/// joint stiffness K_q [N m/rad] (m_i x m_i, SPD) of finger i in the feasible setting e. The two
/// `coupled` fingers share one joint stiffness, so they take one entry, the one minimising the
/// sum of their costs. Ties go to the lowest entry (the table is meant to run soft to stiff).
/// Throws std::invalid_argument for no fingers, an empty table, an entry without one K_q per
/// finger, or a bad coupling.
StiffnessTableChoice ChooseFromStiffnessTable(
    const std::vector<FingerStiffnessGoal>& fingers,
    const std::vector<std::vector<Eigen::MatrixXd>>& table,
    std::optional<std::pair<int, int>> coupled = std::nullopt);

/// A table of eq 10 from stiffness settings s in [0, 1] (the hardware's one command per finger):
/// entry e holds, for each finger i, K_q = K_min,i + s_e (K_max,i - K_min,i) [N m/rad] (a linear
/// map: CLASH's own is not given by the paper). Throws std::invalid_argument for a setting out
/// of [0, 1] or minimum and maximum lists of different lengths or sizes.
std::vector<std::vector<Eigen::MatrixXd>> StiffnessTableFromSettings(
    const std::vector<double>& settings, const std::vector<Eigen::MatrixXd>& min_joint_stiffness,
    const std::vector<Eigen::MatrixXd>& max_joint_stiffness);

}  // namespace handsim::stiffness
