// What a hand can realise within its joint-stiffness box [k_min, k_max]: the extremes of the
// grasp stiffness (paper 000, eq 5-11) that the strategy of its section 2 asks for -- how much
// stiffer along Ox than along Oy the grasp can be (step 2) and how far along the bolt axis its
// compliance centre can be put (step 3) -- each maximised over the box by a global search
// (solvers::MinimiseOverBox in u = log k, with exact gradients). They tell the hand's limits
// apart from the inverse model's (SolveJointStiffness): no joint stiffness does better.
#pragma once

#include "blocks/stiffness/grasp_stiffness.h"
#include "solvers/global_box_search.h"

namespace handsim::stiffness {

/// K_x / K_y = K(0, 0) / K(1, 1) of a grasp stiffness about C: the ratio of the translational
/// stiffnesses along Ox and Oy (step 2 asks for k_high / k_low = 10). K(1, 1) must be > 0.
double LateralStiffnessRatio(const Matrix6d& grasp_stiffness);

/// The compliance centre's height along Oz: the point (0, 0, z) of the bolt axis where a force
/// along Ox does not turn the object about Oy, z = -C(ry, x) / C(ry, ry) with C = K^-1 (a force
/// f_x through (0, 0, z) is the wrench (f_x, 0, 0, 0, z f_x, 0) about C, which turns it about Oy
/// by (C(ry, x) + z C(ry, ry)) f_x). Step 3 asks for the bolt tip, 40 mm. K must be positive
/// definite.
double ComplianceCentreHeight(const Matrix6d& grasp_stiffness);

/// The joint stiffness at which a quantity is largest over the box, and what it realises.
struct AchievableExtreme {
  double value = 0;                 ///< the largest value found
  Eigen::VectorXd joint_stiffness;  ///< k [N m/rad] realising it, within [k_min, k_max]
  Matrix6d grasp_stiffness;         ///< K_C there (eq 11)
  int evaluations = 0;              ///< forward models evaluated
};

/// The largest LateralStiffnessRatio of GraspStiffness(hand, k) over k_min <= k_j <= k_max (every
/// joint), searched globally in u = log k (solvers::MinimiseOverBox). With
/// `min_rotational_stiffness` > 0 [N m/rad], only among the k whose grasp keeps K(rx, rx) and
/// K(ry, ry) at least that high (steps 1 and 2 hold the bolt's orientation with k_rot_high):
/// solvers::MinimiseOverBoxSubjectTo, a seeded multistart of SLSQP searches. Throws
/// std::invalid_argument for bad bounds or a hand that GraspStiffness refuses, std::runtime_error
/// when no k in the box meets the rotational requirement.
AchievableExtreme MaximiseLateralStiffnessRatio(const HandStiffnessModel& hand, double k_min,
                                                double k_max,
                                                const solvers::GlobalBoxSearchOptions& search = {},
                                                double min_rotational_stiffness = 0);

/// The largest ComplianceCentreHeight of GraspStiffness(hand, k) over the box, likewise.
AchievableExtreme MaximiseComplianceCentreHeight(
    const HandStiffnessModel& hand, double k_min, double k_max,
    const solvers::GlobalBoxSearchOptions& search = {});

}  // namespace handsim::stiffness
