// FingerMotor: one joint of a finger of paper 000's hand (Fig 3, "finger motors"): a DC motor
// with armature inductance driving the joint through a gearbox, and FingerJointServo, the active
// stiffness servo that makes the joint behave as a spring of commanded stiffness K_theta about a
// commanded angle, plus a commanded torque.
//
// Motor, with the state x = (i, theta, omega) -- current, joint angle and speed after the gearbox:
//   L di/dt = V - R i - K_e N omega,
//   (J_load + N^2 J_m) d(omega)/dt = eta N K_t i - (b_load + N^2 b_m) omega + tau_ext,
//   d(theta)/dt = omega,
// N motor turns per joint turn, eta the gearbox efficiency (a constant factor on the transmitted
// motor torque in both directions of power flow; 1 by default, which is the ideal gearbox).
#pragma once

#include "framework/leaf_system.h"

namespace handsim::assembly {

/// Defaults: a small 12 V graphite-brush motor with a 100:1 gearhead on a finger link, of the
/// size of a Maxon RE 16 class motor. The numbers are chosen to be plausible, not taken from a
/// data sheet: stall torque at the joint eta N K_t V / R = 2.4 N*m at 12 V, no-load joint speed
/// about 15 rad/s, electrical time constant L / R = 50 us, mechanical about 6 ms.
struct FingerMotorParameters {
  double resistance = 4.0;          ///< R [ohm], > 0: armature resistance
  double inductance = 2e-4;         ///< L [H], > 0: armature inductance
  double torque_constant = 8e-3;    ///< K_t [N*m/A], > 0
  double back_emf_constant = 8e-3;  ///< K_e [V*s/rad], > 0 (equal to K_t in SI units)
  double rotor_inertia = 1e-7;      ///< J_m [kg*m^2], >= 0: rotor and first gear stage
  double motor_damping = 1e-7;      ///< b_m [N*m*s/rad], >= 0: at the motor shaft
  double gear_ratio = 100.0;        ///< N [1], > 0: motor turns per joint turn
  double gear_efficiency = 1.0;     ///< eta [1], in (0, 1]
  double load_inertia = 2e-5;       ///< J_load [kg*m^2], >= 0: the finger link about the joint
  double load_damping = 1e-3;       ///< b_load [N*m*s/rad], >= 0: at the joint
  double initial_current = 0.0;     ///< [A]
  double initial_angle = 0.0;       ///< [rad]
  double initial_speed = 0.0;       ///< [rad/s]
};

/// The joint motor. Inputs "voltage" (1) [V] and "external_torque" (1) [N*m] (on the joint, e.g.
/// the contact perturbation). Outputs (state only, so they break loops): "angle" (1) [rad],
/// "speed" (1) [rad/s], "current" (1) [A], "torque" (1) [N*m]: the joint torque eta N K_t i.
/// Parameters: "resistance" [ohm] (0, 1e6], "inductance" [H] (0, 10], "torque_constant" [N*m/A]
/// (0, 100], "back_emf_constant" [V*s/rad] (0, 100], "rotor_inertia" [kg*m^2] [0, 100],
/// "motor_damping" [N*m*s/rad] [0, 1e3], "gear_ratio" [1] (0, 1e5], "gear_efficiency" [1]
/// (0, 1], "load_inertia" [kg*m^2] [0, 100], "load_damping" [N*m*s/rad] [0, 1e6]; the
/// reflected inertia J_load + N^2 J_m must be > 0. Throws DiagramError for values outside.
class FingerMotor final : public LeafSystem {
 public:
  explicit FingerMotor(const FingerMotorParameters& p = {});
  const InputPort& get_voltage_input_port() const { return get_input_port("voltage"); }
  const OutputPort& get_angle_output_port() const { return get_output_port("angle"); }
  const OutputPort& get_speed_output_port() const { return get_output_port("speed"); }

  /// The parameters as set in `context` (the initial state fields are the block's defaults).
  FingerMotorParameters GetParameters(const Context& context) const;

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcAngle(const Context& context, VectorView y) const;
  void CalcSpeed(const Context& context, VectorView y) const;
  void CalcCurrent(const Context& context, VectorView y) const;
  void CalcTorque(const Context& context, VectorView y) const;
  void CalcJacobian(const Context& context, Eigen::Ref<Matrix> jacobian) const;

  FingerMotorParameters defaults_;
  ParameterIndex resistance_, inductance_, torque_constant_, back_emf_constant_, rotor_inertia_,
      motor_damping_, gear_ratio_, gear_efficiency_, load_inertia_, load_damping_;
};

struct FingerJointServoOptions {
  double damping = 0.05;         ///< D [N*m*s/rad], >= 0: the joint damping the servo adds
  double supply_voltage = 12.0;  ///< V_s [V], > 0: the output is clipped to [-V_s, V_s]
};

/// The active stiffness servo: a torque-controlled motor through current feedforward,
///   tau_d = tau_c + K_theta (theta_c - theta) - D omega            (the joint torque demanded),
///   V = clip(R tau_d / (eta N K_t) + K_e N omega, -V_s, V_s).
/// At steady state di/dt = 0 gives eta N K_t i = tau_d, so (without saturation and with the
/// model parameters equal to the motor's) a joint at rest under an external torque tau_ext sits
/// at theta = theta_c + (tau_c + tau_ext) / K_theta: a spring of stiffness K_theta exactly. The
/// current settles with the electrical time constant L / R, which the feedforward ignores.
/// Inputs "angle_command" (1) [rad], "torque_command" (1) [N*m], "stiffness" (1) [N*m/rad]
/// (negative values are taken as 0: the servo never makes a negative spring), "angle" (1) [rad],
/// "speed" (1) [rad/s] (the measured joint state). Outputs "voltage" (1) [V] and
/// "torque_demand" (1) [N*m] (tau_d, before saturation). Parameters: the motor model "resistance",
/// "torque_constant", "back_emf_constant", "gear_ratio", "gear_efficiency" (as FingerMotor),
/// "damping" [N*m*s/rad] [0, 1e6], "supply_voltage" [V] (0, 1e4].
class FingerJointServo final : public LeafSystem {
 public:
  explicit FingerJointServo(const FingerMotorParameters& motor = {},
                            const FingerJointServoOptions& options = {});

 private:
  double TorqueDemand(const Context& context) const;
  void CalcVoltage(const Context& context, VectorView y) const;
  void CalcTorqueDemand(const Context& context, VectorView y) const;

  ParameterIndex resistance_, torque_constant_, back_emf_constant_, gear_ratio_, gear_efficiency_,
      damping_, supply_voltage_;
};

}  // namespace handsim::assembly
