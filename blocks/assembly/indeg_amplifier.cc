#include "blocks/assembly/indeg_amplifier.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace handsim::assembly {
namespace {

// A per-channel vector from a scalar (broadcast) or a full vector; throws for other sizes or
// non-finite values.
Vector PerChannel(const Vector& v, int channels, const char* field) {
  if (v.size() != 1 && v.size() != channels) {
    std::ostringstream msg;
    msg << "IndegAmplifier: '" << field << "' must have 1 or " << channels
        << " (channels) elements, not " << v.size();
    throw DiagramError(msg.str());
  }
  if (!v.allFinite())
    throw DiagramError(std::string("IndegAmplifier: '") + field + "' must be finite");
  return v.size() == 1 ? Vector::Constant(channels, v[0]) : v;
}

}  // namespace

IndegAmplifier::IndegAmplifier(const IndegAmplifierOptions& o)
    : channels_(o.channels), in_degrees_(o.signal_in_degrees) {
  if (o.channels < 1) {
    throw DiagramError("IndegAmplifier: 'channels' must be >= 1, not " +
                       std::to_string(o.channels));
  }
  if (o.signal_size != 1 && o.signal_size != o.channels) {
    throw DiagramError("IndegAmplifier: 'signal_size' must be 1 or channels (" +
                       std::to_string(o.channels) + "), not " + std::to_string(o.signal_size));
  }
  broadcast_ = o.signal_size == 1;
  const std::string per_unit = in_degrees_ ? "/rad" : "";
  torque_gain_ = DeclareNumericParameter(
      {"torque_gain", PerChannel(o.torque_gain, channels_, "torque_gain"), "N*m" + per_unit,
       -kInfinity, kInfinity, "torque command per unit of signal"});
  torque_offset_ = DeclareNumericParameter(
      {"torque_offset", PerChannel(o.torque_offset, channels_, "torque_offset"), "N*m", -kInfinity,
       kInfinity, "torque command at zero signal"});
  angle_gain_ = DeclareNumericParameter(
      {"angle_gain", PerChannel(o.angle_gain, channels_, "angle_gain"), in_degrees_ ? "1" : "rad",
       -kInfinity, kInfinity, "angle command per unit of signal"});
  angle_offset_ = DeclareNumericParameter(
      {"angle_offset", PerChannel(o.angle_offset, channels_, "angle_offset"), "rad", -kInfinity,
       kInfinity, "angle command at zero signal"});
  DeclareVectorInputPort("signal", o.signal_size);
  DeclareVectorOutputPort("torque", channels_, &IndegAmplifier::CalcTorque,
                          DependsOn::AllInputs().Sampled());
  DeclareVectorOutputPort("angle", channels_, &IndegAmplifier::CalcAngle,
                          DependsOn::AllInputs().Sampled());
}

void IndegAmplifier::Amplify(const Context& context, ParameterIndex gain, ParameterIndex offset,
                             VectorView y) const {
  const ConstVectorView u = EvalVectorInput(context, InputPortIndex{0});
  const ConstVectorView k = context.get_numeric_parameter(gain);
  const ConstVectorView c = context.get_numeric_parameter(offset);
  const double to_radians = in_degrees_ ? std::numbers::pi / 180.0 : 1.0;
  for (int j = 0; j < channels_; ++j) {
    const double signal = (broadcast_ ? u[0] : u[j]) * to_radians;
    y[j] = k[j] * signal + c[j];
  }
}

void IndegAmplifier::CalcTorque(const Context& context, VectorView y) const {
  Amplify(context, torque_gain_, torque_offset_, y);
}

void IndegAmplifier::CalcAngle(const Context& context, VectorView y) const {
  Amplify(context, angle_gain_, angle_offset_, y);
}

}  // namespace handsim::assembly
