#include "plants/assembly/three_finger_bolt_grasp.h"

#include <cmath>
#include <numbers>

namespace handsim::assembly {

using stiffness::FingerLink;
using stiffness::FingerStiffnessModel;
using stiffness::SolidCircularSection;

HandStiffnessModel ThreeFingerBoltGrasp() {
  using D = BoltGraspDimensions;
  const double deg = std::numbers::pi / 180;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  HandStiffnessModel hand;
  for (int i = 0; i < 3; ++i) {
    const double psi = D::kFingerAzimuths[i] * deg;
    const Eigen::Vector3d e_r(std::cos(psi), std::sin(psi), 0);
    const Eigen::Vector3d e_t(-std::sin(psi), std::cos(psi), 0);
    // From the fingertip back to the palm: link k goes from root[k] to root[k] + l_k d_k.
    Eigen::Vector3d direction[3], root[3];
    for (int k = 0; k < 3; ++k) {
      const double a = D::kLinkInclinations[k] * deg;
      direction[k] = std::cos(a) * z - std::sin(a) * e_r;
    }
    const Eigen::Vector3d tip = D::kBoltRadius * e_r;
    Eigen::Vector3d end = tip;
    for (int k = 2; k >= 0; --k) {
      root[k] = end - D::kLinkLengths[k] * direction[k];
      end = root[k];
    }
    const Eigen::Vector3d axes[3] = {-e_r, e_t, e_t};

    FingerStiffnessModel finger;
    const Eigen::Vector3d c_axis = -e_r, b_axis = z, a_axis = b_axis.cross(c_axis);
    finger.fingertip_in_object.rotation.col(0) = a_axis;
    finger.fingertip_in_object.rotation.col(1) = b_axis;
    finger.fingertip_in_object.rotation.col(2) = c_axis;
    finger.fingertip_in_object.position = tip;
    const Eigen::Matrix3d R_dc = finger.fingertip_in_object.rotation.transpose();

    finger.jacobian.resize(6, 3);
    for (int k = 0; k < 3; ++k) {
      // A revolute joint at root[k] about axes[k]: the tip moves with axis x (tip - root).
      finger.jacobian.col(k).head<3>() = R_dc * axes[k].cross(tip - root[k]);
      finger.jacobian.col(k).tail<3>() = R_dc * axes[k];
    }
    for (int k = 0; k < 3; ++k) {
      FingerLink link;
      link.section = SolidCircularSection(D::kLinkLengths[k], D::kLinkDiameter,
                                          kAluminiumYoungsModulus, kAluminiumShearModulus);
      Eigen::Matrix3d r_co;
      r_co.col(0) = direction[k];
      r_co.col(2) = e_t;
      r_co.col(1) = e_t.cross(direction[k]);
      const Eigen::Vector3d distal_end = root[k] + D::kLinkLengths[k] * direction[k];
      link.pose_in_fingertip.rotation = R_dc * r_co;
      link.pose_in_fingertip.position = R_dc * (distal_end - tip);
      finger.links.push_back(link);
    }
    hand.fingers.push_back(std::move(finger));
  }
  return hand;
}

}  // namespace handsim::assembly
