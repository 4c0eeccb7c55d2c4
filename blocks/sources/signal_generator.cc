#include "blocks/sources/signal_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "framework/check.h"

namespace handsim {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
// The parameter ranges are closed intervals; this is the closest one to "> 0".
// Seeds are stored as double parameters, which hold every integer up to 2^53 exactly.
constexpr double kLargestSeed = 9007199254740992.0;

// The splitmix64 finaliser: a bijective 64-bit mix whose outputs pass statistical test suites,
// which makes hash(seed, index) a good counter-based random number generator.
std::uint64_t Mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ULL;

// Beyond this many periods an index no longer fits exactly (the random index is clamped there).
constexpr double kIndexLimit = 4.0e18;

// `t_edge` computed from the edge's index may round to either side of the edge as the waveform
// computes it: moves it, by rounding steps, to the first time after `t` at which `after(time)`
// says the waveform has its new value. So the value at a declared jump time is the new one, and
// just before it the old one (an edge that coincides with an event time is declared there).
template <class After>
double FirstTimeAfterEdge(double t, double t_edge, const After& after) {
  double step = std::nextafter(t_edge, kInfinity) - t_edge;
  for (int i = 0; i < 64 && !after(t_edge); ++i, step *= 2) t_edge += step;
  for (int i = 0; i < 64; ++i) {
    const double earlier = std::nextafter(t_edge, -kInfinity);
    if (!(earlier > t) || !after(earlier)) break;
    t_edge = earlier;
  }
  return t_edge;
}

// The fractional part in [0, 1), also for negative arguments.
double Fraction(double x) { return x - std::floor(x); }

}  // namespace

const char* WaveformName(Waveform waveform) {
  switch (waveform) {
    case Waveform::kSine:
      return "sine";
    case Waveform::kSquare:
      return "square";
    case Waveform::kSawtooth:
      return "sawtooth";
    case Waveform::kRandom:
      return "random";
    case Waveform::kStep:
      return "step";
    case Waveform::kPulse:
      return "pulse";
    case Waveform::kChirp:
      return "chirp";
  }
  return "unknown";
}

SignalGenerator::SignalGenerator(Waveform waveform, const SignalGeneratorOptions& o,
                                 std::string unit)
    : waveform_(waveform) {
  const bool periodic = waveform == Waveform::kSine || waveform == Waveform::kSquare ||
                        waveform == Waveform::kSawtooth || waveform == Waveform::kPulse;
  const bool phased = waveform == Waveform::kSine || waveform == Waveform::kSquare ||
                      waveform == Waveform::kSawtooth || waveform == Waveform::kChirp;
  const bool random = waveform == Waveform::kRandom;
  // "(sine) ", the waveform that an error's option belongs to.
  const auto kind = [waveform] { return std::string("(") + WaveformName(waveform) + ") "; };

  HANDSIM_THROW_UNLESS(
      std::isfinite(o.amplitude), *this,
      kind() + "option 'amplitude' must be finite, not " + FormatNumber(o.amplitude));
  HANDSIM_THROW_UNLESS(!random || o.amplitude >= 0, *this,
                       kind() +
                           "option 'amplitude' must be >= 0 (it is the standard deviation), not " +
                           FormatNumber(o.amplitude));
  HANDSIM_THROW_UNLESS(std::isfinite(o.offset), *this,
                       kind() + "option 'offset' must be finite, not " + FormatNumber(o.offset));
  amplitude_ = DeclareNumericParameter(
      "amplitude", o.amplitude, unit, random ? 0.0 : -kInfinity, kInfinity,
      random ? "standard deviation of the output" : "peak deviation of the output from offset");
  offset_ = DeclareNumericParameter("offset", o.offset, unit, -kInfinity, kInfinity,
                                    "constant added to the waveform");
  if (periodic) {
    HANDSIM_THROW_UNLESS(
        std::isfinite(o.frequency) && o.frequency >= 0, *this,
        kind() + "option 'frequency' must be finite and >= 0 Hz, not " + FormatNumber(o.frequency));
    frequency_ = DeclareNumericParameter("frequency", o.frequency, "Hz", 0.0, kInfinity,
                                         "cycles per second");
  }
  if (phased) {
    HANDSIM_THROW_UNLESS(
        std::isfinite(o.phase), *this,
        kind() + "option 'phase' must be finite (rad), not " + FormatNumber(o.phase));
    phase_ =
        DeclareNumericParameter("phase", o.phase, "rad", -kInfinity, kInfinity, "phase at t = 0");
  }
  switch (waveform) {
    case Waveform::kStep:
      HANDSIM_THROW_UNLESS(
          std::isfinite(o.step_time), *this,
          kind() + "option 'step_time' must be finite (s), not " + FormatNumber(o.step_time));
      step_time_ = DeclareNumericParameter("step_time", o.step_time, "s", -kInfinity, kInfinity,
                                           "time of the step");
      break;
    case Waveform::kPulse:
      HANDSIM_THROW_UNLESS(
          o.duty_cycle > 0 && o.duty_cycle <= 1, *this,
          kind() + "option 'duty_cycle' must be in (0, 1], not " + FormatNumber(o.duty_cycle));
      HANDSIM_THROW_UNLESS(
          std::isfinite(o.delay) && o.delay >= 0, *this,
          kind() + "option 'delay' must be finite and >= 0 s, not " + FormatNumber(o.delay));
      duty_cycle_ = DeclarePositiveParameter("duty_cycle", o.duty_cycle, "1",
                                             "fraction of each period the pulse is on", 1.0);
      delay_ = DeclareNumericParameter("delay", o.delay, "s", 0.0, kInfinity,
                                       "start of the first pulse");
      break;
    case Waveform::kChirp:
      HANDSIM_THROW_UNLESS(std::isfinite(o.start_frequency) && o.start_frequency >= 0, *this,
                           kind() + "option 'start_frequency' must be finite and >= 0 Hz, not " +
                               FormatNumber(o.start_frequency));
      HANDSIM_THROW_UNLESS(std::isfinite(o.target_frequency) && o.target_frequency >= 0, *this,
                           kind() + "option 'target_frequency' must be finite and >= 0 Hz, not " +
                               FormatNumber(o.target_frequency));
      HANDSIM_THROW_UNLESS(std::isfinite(o.target_time) && o.target_time > 0, *this,
                           kind() + "option 'target_time' must be finite and > 0 s, not " +
                               FormatNumber(o.target_time));
      start_frequency_ = DeclareNumericParameter("start_frequency", o.start_frequency, "Hz", 0.0,
                                                 kInfinity, "frequency at t = 0");
      target_frequency_ = DeclareNumericParameter("target_frequency", o.target_frequency, "Hz", 0.0,
                                                  kInfinity, "frequency at target_time");
      target_time_ = DeclarePositiveParameter("target_time", o.target_time, "s",
                                              "when target_frequency is reached");
      break;
    case Waveform::kRandom:
      HANDSIM_THROW_UNLESS(std::isfinite(o.sample_period) && o.sample_period > 0, *this,
                           kind() + "option 'sample_period' must be finite and > 0 s, not " +
                               FormatNumber(o.sample_period));
      HANDSIM_THROW_UNLESS(static_cast<double>(o.seed) <= kLargestSeed, *this,
                           kind() + "option 'seed' must be <= 2^53, not " +
                               FormatNumber(static_cast<double>(o.seed)));
      sample_period_ = DeclarePositiveParameter("sample_period", o.sample_period, "s",
                                                "how long each random value is held");
      seed_ = DeclareNumericParameter("seed", static_cast<double>(o.seed), "1", 0.0, kLargestSeed,
                                      "selects the random sequence; the fraction is ignored");
      break;
    default:
      break;
  }
  DeclareVectorOutputPort("y", 1, &SignalGenerator::CalcOutput, DependsOn::NoInputs());
  if (waveform == Waveform::kSquare || waveform == Waveform::kSawtooth ||
      waveform == Waveform::kRandom || waveform == Waveform::kStep || waveform == Waveform::kPulse)
    DeclareDiscontinuityTimes(&SignalGenerator::NextDiscontinuityAfter);
}

double SignalGenerator::StandardNormalSample(std::uint64_t seed, std::int64_t index) {
  // Two independent 64-bit words from (seed, index): hash the seed, step it by the index as
  // splitmix64 steps its counter, and take two consecutive outputs of that counter.
  const std::uint64_t counter =
      Mix64(seed + kGoldenGamma) + static_cast<std::uint64_t>(index) * (2 * kGoldenGamma);
  const std::uint64_t bits1 = Mix64(counter + kGoldenGamma);
  const std::uint64_t bits2 = Mix64(counter + 2 * kGoldenGamma);
  // Top 53 bits as doubles: u1 in (0, 1] so that log(u1) is finite, u2 in [0, 1).
  constexpr double kUnit = 1.0 / 9007199254740992.0;
  const double u1 = static_cast<double>((bits1 >> 11) + 1) * kUnit;
  const double u2 = static_cast<double>(bits2 >> 11) * kUnit;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

void SignalGenerator::CalcOutput(const Context& context, VectorView y) const {
  y[0] = ValueAt(context, context.get_time());
}

double SignalGenerator::ValueAt(const Context& context, double t) const {
  const double amplitude = context.get_numeric_parameter_scalar(amplitude_);
  const double offset = context.get_numeric_parameter_scalar(offset_);
  const auto param = [&context](ParameterIndex index) {
    return context.get_numeric_parameter_scalar(index);
  };
  double value = 0;
  switch (waveform_) {
    case Waveform::kSine:
      value = amplitude * std::sin(kTwoPi * param(frequency_) * t + param(phase_));
      break;
    case Waveform::kSquare: {
      const double cycle = Fraction(param(frequency_) * t + param(phase_) / kTwoPi);
      value = cycle < 0.5 ? amplitude : -amplitude;
      break;
    }
    case Waveform::kSawtooth: {
      const double cycle = Fraction(param(frequency_) * t + param(phase_) / kTwoPi);
      value = amplitude * (2 * cycle - 1);
      break;
    }
    case Waveform::kRandom: {
      // Clamped so that the conversion to an integer is defined for any time.
      const double sample =
          std::clamp(std::floor(t / param(sample_period_)), -kIndexLimit, kIndexLimit);
      const auto seed = static_cast<std::uint64_t>(param(seed_));
      value = amplitude * StandardNormalSample(seed, static_cast<std::int64_t>(sample));
      break;
    }
    case Waveform::kStep:
      value = t < param(step_time_) ? 0.0 : amplitude;
      break;
    case Waveform::kPulse: {
      const double since_start = t - param(delay_);
      const bool on =
          since_start >= 0 && Fraction(since_start * param(frequency_)) < param(duty_cycle_);
      value = on ? amplitude : 0.0;
      break;
    }
    case Waveform::kChirp: {
      const double f0 = param(start_frequency_);
      const double sweep_rate = (param(target_frequency_) - f0) / param(target_time_);  // Hz/s
      value = amplitude * std::sin(kTwoPi * (f0 * t + 0.5 * sweep_rate * t * t) + param(phase_));
      break;
    }
  }
  return offset + value;
}

double SignalGenerator::NextDiscontinuityAfter(const Context& context, double t) const {
  const auto param = [&context](ParameterIndex index) {
    return context.get_numeric_parameter_scalar(index);
  };
  if (param(amplitude_) == 0) return kInfinity;  // a constant (a perturbation turned off)
  switch (waveform_) {
    case Waveform::kSquare:
    case Waveform::kSawtooth: {
      // Edges where f t + phase / 2 pi crosses a multiple of 1 / halves.
      const double f = param(frequency_);
      if (!(f > 0) || !std::isfinite(f)) return kInfinity;
      const double shift = param(phase_) / kTwoPi;
      const double halves = waveform_ == Waveform::kSquare ? 2 : 1;
      for (double k = std::floor(halves * (f * t + shift)) + 1, tries = 0; tries < 4;
           ++k, ++tries) {
        const double t_edge = (k / halves - shift) / f;
        if (!(t_edge > t)) continue;
        // Square: an even edge starts the first (+amplitude) half; sawtooth: the ramp restarts.
        const bool first_half = waveform_ == Waveform::kSawtooth || std::fmod(k, 2.0) == 0;
        return FirstTimeAfterEdge(t, t_edge, [&](double time) {
          return (Fraction(f * time + shift) < 0.5) == first_half;
        });
      }
      return kInfinity;  // so far out that k no longer resolves one edge
    }
    case Waveform::kRandom: {
      const double period = param(sample_period_);
      for (double k = std::floor(t / period) + 1, tries = 0; tries < 4 && k < kIndexLimit;
           ++k, ++tries) {
        const double t_edge = k * period;
        if (!(t_edge > t)) continue;
        return FirstTimeAfterEdge(t, t_edge,
                                  [&](double time) { return std::floor(time / period) >= k; });
      }
      return kInfinity;
    }
    case Waveform::kStep:
      return param(step_time_) > t ? param(step_time_) : kInfinity;
    case Waveform::kPulse: {
      const double delay = param(delay_);
      if (t < delay) return delay;  // the first pulse starts exactly there (since_start = 0)
      const double f = param(frequency_);
      const double duty = param(duty_cycle_);
      // Zero frequency or a full duty cycle: on for ever from the delay.
      if (!(f > 0) || !std::isfinite(f) || duty >= 1) return kInfinity;
      const auto on = [&](double time) {
        return Fraction((time - delay) * f) < duty;  // as ValueAt, for time >= delay
      };
      for (double k = std::floor((t - delay) * f), tries = 0; tries < 4; ++k, ++tries) {
        const double t_off = delay + (k + duty) / f;
        if (t_off > t) return FirstTimeAfterEdge(t, t_off, [&](double time) { return !on(time); });
        const double t_on = delay + (k + 1) / f;
        if (t_on > t) return FirstTimeAfterEdge(t, t_on, on);
      }
      return kInfinity;
    }
    default:
      return kInfinity;  // sine, chirp: continuous (they declare no discontinuities)
  }
}

}  // namespace handsim
