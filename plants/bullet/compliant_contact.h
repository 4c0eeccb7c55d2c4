// The compliant contact law that turns ContactGeometry's contact points into forces: a linear
// spring-damper on the penetration of each contact (each pair of convex pieces), clipped at zero
// so that contacts push and never pull (no adhesion), and Coulomb friction regularised at low slip
// speed so that the force is a smooth function of the velocity (no stick-slip switching):
//   f_n = max(0, k * depth + c * depth_rate),   depth_rate = -(v_rel . n)
//   f_t = -mu * f_n * v_t / sqrt(|v_t|^2 + v_s^2),   v_t = v_rel - (v_rel . n) n
// where v_rel is the velocity of body a's material point at the contact relative to body b's, and
// n the contact normal (it moves a out of b). Below the slip speed v_s friction acts like a stiff
// viscous damper of rate mu f_n / v_s; far above it, it is Coulomb's mu f_n against the slip.
#pragma once

#include <Eigen/Core>

#include "plants/bullet/contact_geometry.h"

namespace handsim {

struct CompliantContactParameters {
  double stiffness = 1e5;    ///< k [N/m], per contact (pair of convex pieces), > 0
  double damping = 50;       ///< c [N*s/m], >= 0
  double friction = 0.3;     ///< mu [1], >= 0
  double slip_speed = 1e-4;  ///< v_s [m/s], > 0
};

struct ContactForce {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< on body a, world [N]
  double normal_force = 0;                          ///< f_n [N], >= 0
};

/// The law above for one contact; `relative_velocity` is v_rel [m/s], world frame.
ContactForce CompliantContactForce(const ContactPoint& contact,
                                   const Eigen::Vector3d& relative_velocity,
                                   const CompliantContactParameters& p);

/// Throws DiagramError naming `owner` if a parameter is outside the range documented above.
void ValidateCompliantContactParameters(const CompliantContactParameters& p,
                                        const std::string& owner);

}  // namespace handsim
