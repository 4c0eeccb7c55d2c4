// BulbInSocket: paper 002's bulb (section V.C) as an object that turns about its axis in a socket.
// One degree of freedom, the angle theta screwed in; the thread advances the bulb along -axis by
// pitch * theta / (2 pi). The socket resists with a regularised Coulomb torque whose size depends
// on the completion phi = theta / theta_max (the paper's phi): constant up to the break point
// phi_b = 0.8, then rising to the seating torque at phi = 1 (the paper: "the resistance torque
// between the bulb and the socket increases significantly at the last phase"),
//   tau_r(phi) = tau_run + (tau_seat - tau_run) ((phi - phi_b) / (1 - phi_b))^2,  phi > phi_b,
//   I theta'' = tau_axial - tau_r(phi) tanh(theta' / omega_s) - k_stop (theta - theta_max)^+.
// Its ports match FreeBody's, so FingertipContact can grasp it; the socket carries every force
// and every moment but the one about the axis. The paper publishes no bulb: every value below is
// chosen (an E27 household bulb), and the report says so.
#pragma once

#include <Eigen/Geometry>

#include "framework/leaf_system.h"

namespace handsim {

struct BulbInSocketOptions {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< the bulb's centre at theta = 0 [m]
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< out of the socket, unit (world axes)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< at theta = 0
  /// About the axis [kg*m^2]: a 30 g glass shell of 30 mm radius, 2/3 m r^2 (chosen).
  double inertia = 1.8e-5;
  double max_angle = 4 * 3.14159265358979323846;  ///< theta_max [rad]: two turns (chosen)
  double run_torque = 5e-3;                       ///< tau_run [N*m] while the thread runs (chosen)
  double seat_torque = 0.06;                      ///< tau_seat [N*m] at phi = 1 (chosen)
  double break_point = 0.8;                       ///< phi_b [1], (0, 1): the paper's break point
  double pitch = 3.6e-3;                          ///< [m per turn]: E27's thread
  double slip_speed = 0.01;    ///< omega_s [rad/s] of the regularised Coulomb torque (chosen)
  double stop_stiffness = 50;  ///< k_stop [N*m/rad] once seated (chosen)
};

class BulbInSocket final : public LeafSystem {
 public:
  /// Inputs "contact_wrench" (6) and "external_wrench" (6): [force; torque about the bulb's
  /// centre] [N, N*m] in world axes (only the torque about the axis turns it). Outputs "pose"
  /// (7) = [p; w, x, y, z] and "velocity" (6) = [v; w] as FreeBody's, "angle" (1) theta [rad],
  /// "completion" (1) phi [1] and "resistance" (1) tau_r(phi) [N*m]. State (theta, theta').
  /// Parameters: the options' names, with their units and ranges.
  explicit BulbInSocket(const BulbInSocketOptions& options = {});

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  double Resistance(const Context& context, double theta) const;
  void CalcPose(const Context& context, VectorView pose) const;
  void CalcVelocity(const Context& context, VectorView velocity) const;

  Eigen::Vector3d centre_, axis_;
  Eigen::Quaterniond orientation_;
  ParameterIndex inertia_, max_angle_, run_torque_, seat_torque_, break_point_, pitch_, slip_speed_,
      stop_stiffness_;
};

}  // namespace handsim
