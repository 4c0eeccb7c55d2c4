// URDF strings and closed forms shared by the robots tests.
#pragma once

#include <cmath>
#include <string>

#include "framework/types.h"

namespace handsim_test {

// A two-link planar arm turning about z, in the x-y plane, gravity along -y in the tests.
// Link i: length l_i, mass m_i, centre of mass at lc_i along the link, inertia I_i about z at
// the centre of mass (the x and y moments are arbitrary: they must not matter in the plane).
struct TwoLinkArm {
  double l1 = 0.5, l2 = 0.4, m1 = 1.3, m2 = 0.9, lc1 = 0.22, lc2 = 0.17, I1 = 0.031, I2 = 0.017;

  std::string Urdf(const std::string& joint_type = "continuous") const {
    auto link = [](const std::string& name, double m, double lc, double I) {
      return "<link name='" + name + "'><inertial><origin xyz='" + std::to_string(lc) +
             " 0 0'/><mass value='" + std::to_string(m) + "'/><inertia ixx='" +
             std::to_string(0.4 * I) + "' iyy='" + std::to_string(0.8 * I) + "' izz='" +
             std::to_string(I) + "' ixy='0' ixz='0' iyz='0'/></inertial></link>";
    };
    const std::string limit =
        joint_type == "revolute" ? "<limit lower='-3' upper='3' effort='1000' velocity='100'/>"
                                 : "";
    return "<robot name='two_link'><link name='base'/>" + link("link1", m1, lc1, I1) +
           link("link2", m2, lc2, I2) +
           "<link name='tip'/>"
           "<joint name='shoulder' type='" + joint_type +
           "'><parent link='base'/><child link='link1'/><axis xyz='0 0 1'/>" + limit +
           "</joint><joint name='elbow' type='" + joint_type +
           "'><parent link='link1'/><child link='link2'/><origin xyz='" + std::to_string(l1) +
           " 0 0'/><axis xyz='0 0 1'/>" + limit +
           "</joint><joint name='tip_joint' type='fixed'><parent link='link2'/><child "
           "link='tip'/><origin xyz='" + std::to_string(l2) + " 0 0'/></joint></robot>";
  }

  // Textbook closed forms (e.g. Spong, Hutchinson, Vidyasagar, Robot Modeling and Control, 7.4).
  handsim::Matrix M(double q2) const {
    const double c2 = std::cos(q2);
    handsim::Matrix m(2, 2);
    m(0, 0) = I1 + I2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2);
    m(0, 1) = m(1, 0) = I2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
    m(1, 1) = I2 + m2 * lc2 * lc2;
    return m;
  }
  handsim::Vector CoriolisTimesQd(double q2, double qd1, double qd2) const {
    const double h = m2 * l1 * lc2 * std::sin(q2);
    handsim::Vector c(2);
    c << -h * (2 * qd1 * qd2 + qd2 * qd2), h * qd1 * qd1;
    return c;
  }
  // Gravity g0 along -y.
  handsim::Vector Gravity(double q1, double q2, double g0) const {
    handsim::Vector g(2);
    g << (m1 * lc1 + m2 * l1) * g0 * std::cos(q1) + m2 * lc2 * g0 * std::cos(q1 + q2),
        m2 * lc2 * g0 * std::cos(q1 + q2);
    return g;
  }
  double Potential(double q1, double q2, double g0) const {
    return g0 * (m1 * lc1 * std::sin(q1) + m2 * (l1 * std::sin(q1) + lc2 * std::sin(q1 + q2)));
  }
};

// A one-link pendulum about z: point-like bob (mass m at distance l, small inertia I about its
// centre), gravity along -y; hangs down at q = -pi/2.
inline std::string PendulumUrdf(double m, double l, double I, const std::string& limits = "") {
  const std::string type = limits.empty() ? "continuous" : "revolute";
  return "<robot name='pendulum'><link name='base'/><link name='bob_link'><inertial><origin "
         "xyz='" + std::to_string(l) + " 0 0'/><mass value='" + std::to_string(m) +
         "'/><inertia ixx='" + std::to_string(I) + "' iyy='" + std::to_string(I) + "' izz='" +
         std::to_string(I) +
         "' ixy='0' ixz='0' iyz='0'/></inertial></link><link name='bob'/>"
         "<joint name='pivot' type='" + type +
         "'><parent link='base'/><child link='bob_link'/><axis xyz='0 0 1'/>" + limits +
         "</joint><joint name='bob_joint' type='fixed'><parent link='bob_link'/><child "
         "link='bob'/><origin xyz='" + std::to_string(l) + " 0 0'/></joint></robot>";
}

}  // namespace handsim_test
