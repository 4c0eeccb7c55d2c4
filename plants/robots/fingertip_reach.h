// Inverse kinematics for several fingertips at once: damped least squares on the stacked
// position Jacobians, clamped to the joint limits. Each fingertip must move with joints of its
// own finger only (a hand's fingers share no joint), so the stacked step splits into one small
// solve per fingertip: dq = sum_i J_i^T (J_i J_i^T + lambda^2 I)^-1 (target_i - p_i).
#pragma once

#include <vector>

#include "plants/robots/robot_model.h"

namespace handsim {

struct FingertipReachOptions {
  int iterations = 100;
  double damping_squared = 1e-6;  ///< lambda^2 [m^2]: (1 mm)^2, well-behaved near the limits
  double tolerance = 1e-4;        ///< [m] on every fingertip
};

/// Moves `q` (in: the start; out: the result) so that frame i of `evaluation` (made by
/// hand.MakeEvaluation for the fingertip frames, in the order of `targets`) reaches targets[i]
/// [m, base frame]. True when every fingertip ends within the tolerance; `evaluation` then holds
/// the kinematics at the result.
bool ReachFingertips(const RobotModel& hand, const std::vector<Eigen::Vector3d>& targets, Vector* q,
                     RobotEvaluation* evaluation, const FingertipReachOptions& options = {});

}  // namespace handsim
