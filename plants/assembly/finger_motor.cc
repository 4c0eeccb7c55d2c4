#include "plants/assembly/finger_motor.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "framework/check.h"

namespace handsim::assembly {
namespace {

enum StateIndex { kCurrent = 0, kAngle = 1, kSpeed = 2 };

// The checks of the motor-model fields that FingerMotor and FingerJointServo share.
void CheckMotorModel(const FingerMotorParameters& p, const System& who) {
  HANDSIM_THROW_UNLESS(p.resistance > 0 && p.resistance <= 1e6, who,
                       "'resistance' must be in (0, 1e6] ohm, not " + FormatNumber(p.resistance));
  HANDSIM_THROW_UNLESS(
      p.torque_constant > 0 && p.torque_constant <= 100, who,
      "'torque_constant' must be in (0, 100] N*m/A, not " + FormatNumber(p.torque_constant));
  HANDSIM_THROW_UNLESS(
      p.back_emf_constant > 0 && p.back_emf_constant <= 100, who,
      "'back_emf_constant' must be in (0, 100] V*s/rad, not " + FormatNumber(p.back_emf_constant));
  HANDSIM_THROW_UNLESS(p.gear_ratio > 0 && p.gear_ratio <= 1e5, who,
                       "'gear_ratio' must be in (0, 1e5], not " + FormatNumber(p.gear_ratio));
  HANDSIM_THROW_UNLESS(
      p.gear_efficiency > 0 && p.gear_efficiency <= 1, who,
      "'gear_efficiency' must be in (0, 1], not " + FormatNumber(p.gear_efficiency));
}

}  // namespace

FingerMotor::FingerMotor(const FingerMotorParameters& p) : defaults_(p) {
  CheckMotorModel(p, *this);
  HANDSIM_THROW_UNLESS(p.inductance > 0 && p.inductance <= 10, *this,
                       "'inductance' must be in (0, 10] H, not " + FormatNumber(p.inductance));
  HANDSIM_THROW_UNLESS(
      p.rotor_inertia >= 0 && p.rotor_inertia <= 100, *this,
      "'rotor_inertia' must be in [0, 100] kg*m^2, not " + FormatNumber(p.rotor_inertia));
  HANDSIM_THROW_UNLESS(
      p.motor_damping >= 0 && p.motor_damping <= 1e3, *this,
      "'motor_damping' must be in [0, 1e3] N*m*s/rad, not " + FormatNumber(p.motor_damping));
  HANDSIM_THROW_UNLESS(
      p.load_inertia >= 0 && p.load_inertia <= 100, *this,
      "'load_inertia' must be in [0, 100] kg*m^2, not " + FormatNumber(p.load_inertia));
  HANDSIM_THROW_UNLESS(
      p.load_damping >= 0 && p.load_damping <= 1e6, *this,
      "'load_damping' must be in [0, 1e6] N*m*s/rad, not " + FormatNumber(p.load_damping));
  const double reflected = p.load_inertia + p.gear_ratio * p.gear_ratio * p.rotor_inertia;
  HANDSIM_THROW_UNLESS(reflected > 0, *this,
                       "'load_inertia + gear_ratio^2 rotor_inertia' must be > 0 kg*m^2, not " +
                           FormatNumber(reflected));
  HANDSIM_THROW_UNLESS(std::isfinite(p.initial_current) && std::isfinite(p.initial_angle) &&
                           std::isfinite(p.initial_speed),
                       *this, "'initial state' must be finite, not 0");

  resistance_ =
      DeclarePositiveParameter("resistance", p.resistance, "ohm", "R: armature resistance", 1e6);
  inductance_ =
      DeclarePositiveParameter("inductance", p.inductance, "H", "L: armature inductance", 10);
  torque_constant_ = DeclarePositiveParameter("torque_constant", p.torque_constant, "N*m/A",
                                              "K_t: motor torque per ampere", 100);
  back_emf_constant_ = DeclarePositiveParameter("back_emf_constant", p.back_emf_constant, "V*s/rad",
                                                "K_e: back-EMF per motor rad/s", 100);
  rotor_inertia_ = DeclareNumericParameter("rotor_inertia", p.rotor_inertia, "kg*m^2", 0, 100,
                                           "J_m: rotor inertia at the motor shaft");
  motor_damping_ = DeclareNumericParameter("motor_damping", p.motor_damping, "N*m*s/rad", 0, 1e3,
                                           "b_m: viscous friction at the motor shaft");
  gear_ratio_ = DeclarePositiveParameter("gear_ratio", p.gear_ratio, "1",
                                         "N: motor turns per joint turn", 1e5);
  gear_efficiency_ = DeclarePositiveParameter("gear_efficiency", p.gear_efficiency, "1",
                                              "eta: fraction of the motor torque transmitted", 1);
  load_inertia_ = DeclareNumericParameter("load_inertia", p.load_inertia, "kg*m^2", 0, 100,
                                          "J_load: link inertia about the joint");
  load_damping_ = DeclareNumericParameter("load_damping", p.load_damping, "N*m*s/rad", 0, 1e6,
                                          "b_load: viscous friction at the joint");

  DeclareVectorInputPort("voltage", 1);
  DeclareVectorInputPort("external_torque", 1);
  DeclareContinuousState(Eigen::Vector3d(p.initial_current, p.initial_angle, p.initial_speed));
  DeclareVectorOutputPort("angle", 1, &FingerMotor::CalcAngle, DependsOn::NoInputs());
  DeclareVectorOutputPort("speed", 1, &FingerMotor::CalcSpeed, DependsOn::NoInputs());
  DeclareVectorOutputPort("current", 1, &FingerMotor::CalcCurrent, DependsOn::NoInputs());
  DeclareVectorOutputPort("torque", 1, &FingerMotor::CalcTorque, DependsOn::NoInputs());
  DeclareTimeDerivativesJacobian(&FingerMotor::CalcJacobian);
}

FingerMotorParameters FingerMotor::GetParameters(const Context& context) const {
  const auto param = [&context](ParameterIndex index) {
    return context.get_numeric_parameter_scalar(index);
  };
  FingerMotorParameters p = defaults_;
  p.resistance = param(resistance_);
  p.inductance = param(inductance_);
  p.torque_constant = param(torque_constant_);
  p.back_emf_constant = param(back_emf_constant_);
  p.rotor_inertia = param(rotor_inertia_);
  p.motor_damping = param(motor_damping_);
  p.gear_ratio = param(gear_ratio_);
  p.gear_efficiency = param(gear_efficiency_);
  p.load_inertia = param(load_inertia_);
  p.load_damping = param(load_damping_);
  return p;
}

void FingerMotor::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  const FingerMotorParameters p = GetParameters(context);
  const ConstVectorView x = context.get_continuous_state();
  const double voltage = EvalVectorInput(context, InputPortIndex{0})[0];
  const double external_torque = EvalVectorInput(context, InputPortIndex{1})[0];
  const double n = p.gear_ratio;
  // Rotor inertia and friction seen at the joint scale with N^2 (the rotor turns N times faster).
  const double inertia = p.load_inertia + n * n * p.rotor_inertia;
  const double damping = p.load_damping + n * n * p.motor_damping;
  const double motor_speed = n * x[kSpeed];
  derivatives[kCurrent] =
      (voltage - p.resistance * x[kCurrent] - p.back_emf_constant * motor_speed) / p.inductance;
  derivatives[kAngle] = x[kSpeed];
  derivatives[kSpeed] = (p.gear_efficiency * n * p.torque_constant * x[kCurrent] -
                         damping * x[kSpeed] + external_torque) /
                        inertia;
}

void FingerMotor::CalcJacobian(const Context& context, Eigen::Ref<Matrix> jacobian) const {
  const FingerMotorParameters p = GetParameters(context);
  const double n = p.gear_ratio;
  const double inertia = p.load_inertia + n * n * p.rotor_inertia;
  const double damping = p.load_damping + n * n * p.motor_damping;
  jacobian.setZero();
  jacobian(kCurrent, kCurrent) = -p.resistance / p.inductance;
  jacobian(kCurrent, kSpeed) = -p.back_emf_constant * n / p.inductance;
  jacobian(kAngle, kSpeed) = 1.0;
  jacobian(kSpeed, kCurrent) = p.gear_efficiency * n * p.torque_constant / inertia;
  jacobian(kSpeed, kSpeed) = -damping / inertia;
}

void FingerMotor::CalcAngle(const Context& context, VectorView y) const {
  y[0] = context.get_continuous_state()[kAngle];
}

void FingerMotor::CalcSpeed(const Context& context, VectorView y) const {
  y[0] = context.get_continuous_state()[kSpeed];
}

void FingerMotor::CalcCurrent(const Context& context, VectorView y) const {
  y[0] = context.get_continuous_state()[kCurrent];
}

void FingerMotor::CalcTorque(const Context& context, VectorView y) const {
  y[0] = context.get_numeric_parameter_scalar(gear_efficiency_) *
         context.get_numeric_parameter_scalar(gear_ratio_) *
         context.get_numeric_parameter_scalar(torque_constant_) *
         context.get_continuous_state()[kCurrent];
}

FingerJointServo::FingerJointServo(const FingerMotorParameters& motor,
                                   const FingerJointServoOptions& o) {
  CheckMotorModel(motor, *this);
  HANDSIM_THROW_UNLESS(o.damping >= 0 && o.damping <= 1e6, *this,
                       "'damping' must be in [0, 1e6] N*m*s/rad, not " + FormatNumber(o.damping));
  HANDSIM_THROW_UNLESS(
      o.supply_voltage > 0 && o.supply_voltage <= 1e4, *this,
      "'supply_voltage' must be in (0, 1e4] V, not " + FormatNumber(o.supply_voltage));
  resistance_ =
      DeclarePositiveParameter("resistance", motor.resistance, "ohm", "R of the motor model", 1e6);
  torque_constant_ = DeclarePositiveParameter("torque_constant", motor.torque_constant, "N*m/A",
                                              "K_t of the motor model", 100);
  back_emf_constant_ = DeclarePositiveParameter("back_emf_constant", motor.back_emf_constant,
                                                "V*s/rad", "K_e of the motor model", 100);
  gear_ratio_ =
      DeclarePositiveParameter("gear_ratio", motor.gear_ratio, "1", "N of the motor model", 1e5);
  gear_efficiency_ = DeclarePositiveParameter("gear_efficiency", motor.gear_efficiency, "1",
                                              "eta of the motor model", 1);
  damping_ = DeclareNumericParameter("damping", o.damping, "N*m*s/rad", 0, 1e6,
                                     "D: joint damping added by the servo");
  supply_voltage_ = DeclarePositiveParameter("supply_voltage", o.supply_voltage, "V",
                                             "V_s: the voltage is clipped to [-V_s, V_s]", 1e4);
  DeclareVectorInputPort("angle_command", 1);
  DeclareVectorInputPort("torque_command", 1);
  DeclareVectorInputPort("stiffness", 1);
  DeclareVectorInputPort("angle", 1);
  DeclareVectorInputPort("speed", 1);
  DeclareVectorOutputPort("voltage", 1, &FingerJointServo::CalcVoltage);
  DeclareVectorOutputPort("torque_demand", 1, &FingerJointServo::CalcTorqueDemand);
}

double FingerJointServo::TorqueDemand(const Context& context) const {
  const double angle_command = EvalVectorInput(context, InputPortIndex{0})[0];
  const double torque_command = EvalVectorInput(context, InputPortIndex{1})[0];
  const double stiffness = std::max(EvalVectorInput(context, InputPortIndex{2})[0], 0.0);
  const double angle = EvalVectorInput(context, InputPortIndex{3})[0];
  const double speed = EvalVectorInput(context, InputPortIndex{4})[0];
  const double damping = context.get_numeric_parameter_scalar(damping_);
  return torque_command + stiffness * (angle_command - angle) - damping * speed;
}

void FingerJointServo::CalcVoltage(const Context& context, VectorView y) const {
  const auto param = [&context](ParameterIndex index) {
    return context.get_numeric_parameter_scalar(index);
  };
  const double n = param(gear_ratio_);
  // The current that makes the demanded joint torque, times R, plus the back-EMF the motor's
  // speed opposes: at steady current the motor then delivers exactly the demand.
  const double current =
      TorqueDemand(context) / (param(gear_efficiency_) * n * param(torque_constant_));
  const double speed = EvalVectorInput(context, InputPortIndex{4})[0];
  const double voltage = param(resistance_) * current + param(back_emf_constant_) * n * speed;
  const double limit = param(supply_voltage_);
  y[0] = std::clamp(voltage, -limit, limit);
}

void FingerJointServo::CalcTorqueDemand(const Context& context, VectorView y) const {
  y[0] = TorqueDemand(context);
}

}  // namespace handsim::assembly
