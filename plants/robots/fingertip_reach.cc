#include "plants/robots/fingertip_reach.h"

#include <Eigen/LU>
#include <algorithm>

namespace handsim {

bool ReachFingertips(const RobotModel& hand, const std::vector<Eigen::Vector3d>& targets, Vector* q,
                     RobotEvaluation* e, const FingertipReachOptions& o) {
  const Vector qd = Vector::Zero(hand.num_joints());
  const Vector& lower = hand.lower_limits();
  const Vector& upper = hand.upper_limits();
  for (int it = 0; it <= o.iterations; ++it) {
    hand.Evaluate(q->data(), qd.data(), Eigen::Vector3d::Zero(), false, e);
    double worst = 0;
    for (std::size_t i = 0; i < targets.size(); ++i)
      worst = std::max(worst, (targets[i] - e->frames[i].position).norm());
    if (worst <= o.tolerance) return true;
    if (it == o.iterations) break;
    Vector dq = Vector::Zero(hand.num_joints());
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const Matrix jv = e->frames[i].jacobian.topRows(3);
      const Eigen::Matrix3d jjt =
          jv * jv.transpose() + o.damping_squared * Eigen::Matrix3d::Identity();
      dq += jv.transpose() * jjt.inverse() * (targets[i] - e->frames[i].position);
    }
    *q = (*q + dq).cwiseMax(lower).cwiseMin(upper);
  }
  return false;
}

}  // namespace handsim
