// IndegAmplifier: the "indeg" amplifier of paper 000's Fig 3. It turns the signal generator's
// command into the motor torque commands and the commanded angular displacements of the hand's
// joints (default 9 channels: three fingers x three joints), channel by channel:
//   torque_j = torque_gain_j * u_j + torque_offset_j,   angle_j = angle_gain_j * u_j +
//   angle_offset_j,
// where u_j is the signal (one signal shared by every channel, or one per channel), converted from
// degrees to radians first when the signal is declared to be in degrees ("indeg": in degrees).
#pragma once

#include "framework/leaf_system.h"

namespace handsim::assembly {

struct IndegAmplifierOptions {
  int channels = 9;     ///< m >= 1: the joints commanded
  int signal_size = 1;  ///< 1 (the same signal drives every channel) or `channels`
  /// false: the signal is dimensionless [1]; torque_gain is in N*m and angle_gain in rad per unit.
  /// true: the signal is an angle in degrees, converted to u = signal * pi / 180 rad before the
  /// gains; torque_gain is then in N*m/rad and angle_gain in rad/rad ("1"), so angle_gain = 1
  /// passes the commanded angle through in radians.
  bool signal_in_degrees = false;
  // Per channel: size 1 (the same for every channel) or `channels`.
  Vector torque_gain = Vector::Ones(1);
  Vector torque_offset = Vector::Zero(1);  ///< [N*m]
  Vector angle_gain = Vector::Ones(1);
  Vector angle_offset = Vector::Zero(1);  ///< [rad]
};

/// Input "signal" (signal_size) [1, or deg when signal_in_degrees]. Outputs "torque" (channels)
/// [N*m] and "angle" (channels) [rad]. Parameters (vectors of `channels` elements, any real
/// value): "torque_gain" [N*m, or N*m/rad], "torque_offset" [N*m], "angle_gain" [rad, or 1],
/// "angle_offset" [rad]. Throws DiagramError for a size other than those allowed above.
class IndegAmplifier final : public LeafSystem {
 public:
  explicit IndegAmplifier(const IndegAmplifierOptions& options = {});

  int channels() const { return channels_; }
  bool signal_in_degrees() const { return in_degrees_; }

 private:
  void CalcTorque(const Context& context, VectorView y) const;
  void CalcAngle(const Context& context, VectorView y) const;
  void Amplify(const Context& context, ParameterIndex gain, ParameterIndex offset,
               VectorView y) const;

  int channels_;
  bool broadcast_;
  bool in_degrees_;
  ParameterIndex torque_gain_, torque_offset_, angle_gain_, angle_offset_;
};

}  // namespace handsim::assembly
