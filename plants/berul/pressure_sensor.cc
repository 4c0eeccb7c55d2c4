#include "plants/berul/pressure_sensor.h"

#include <cmath>
#include <string>

#include "blocks/sources/signal_generator.h"
#include "framework/check.h"

namespace handsim {
namespace {

// Seeds are double parameters, which hold every integer up to 2^53 exactly.
constexpr double kLargestSeed = 9007199254740992.0;

}  // namespace

PressureSensor::PressureSensor(const PressureSensorParameters& p)
    : sample_period_(p.sample_period) {
  HANDSIM_THROW_UNLESS(
      std::isfinite(p.sample_period) && p.sample_period > 0, *this,
      "parameter 'sample_period' must be finite and > 0 s, not " + FormatNumber(p.sample_period));
  HANDSIM_THROW_UNLESS(std::isfinite(p.gain) && p.gain > 0, *this,
                       "parameter 'gain' must be finite and > 0 N/V, not " + FormatNumber(p.gain));
  HANDSIM_THROW_UNLESS(
      std::isfinite(p.noise_std) && p.noise_std >= 0, *this,
      "parameter 'noise_std' must be finite and >= 0 V, not " + FormatNumber(p.noise_std));
  HANDSIM_THROW_UNLESS(
      static_cast<double>(p.seed) <= kLargestSeed, *this,
      "parameter 'seed' must be <= 2^53, not " + FormatNumber(static_cast<double>(p.seed)));
  gain_ = DeclarePositiveParameter("gain", p.gain, "N/V", "force per output volt");
  noise_std_ = DeclareNumericParameter("noise_std", p.noise_std, "V", 0.0, kInfinity,
                                       "standard deviation of the output noise");
  seed_ = DeclareNumericParameter("seed", static_cast<double>(p.seed), "1", 0.0, kLargestSeed,
                                  "selects the noise sequence; the fraction is ignored");
  DeclareVectorInputPort("force", 1);
  DeclareDiscreteState(1);
  DeclareVectorOutputPort("volts", 1, &PressureSensor::CalcVolts, DependsOn::NoInputs().Sampled());
  DeclarePeriodicDiscreteUpdateEvent(sample_period_, 0.0, &PressureSensor::Sample);
}

void PressureSensor::Sample(const Context& context, DiscreteValues* next) const {
  const double force = EvalVectorInput(context, InputPortIndex{0})[0];
  const double gain = context.get_numeric_parameter_scalar(gain_);
  const double noise_std = context.get_numeric_parameter_scalar(noise_std_);
  // Samples fall at k * period, so rounding recovers k exactly despite floating-point time.
  const auto index = static_cast<std::int64_t>(std::llround(context.get_time() / sample_period_));
  double volts = force / gain;
  if (noise_std > 0) {
    const auto seed = static_cast<std::uint64_t>(context.get_numeric_parameter_scalar(seed_));
    volts += noise_std * SignalGenerator::StandardNormalSample(seed, index);
  }
  next->get_mutable_vector()[0] = volts;
}

void PressureSensor::CalcVolts(const Context& context, VectorView y) const {
  y[0] = context.get_discrete_state()[0];
}

}  // namespace handsim
