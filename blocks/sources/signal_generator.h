// SignalGenerator: a test-signal source (sine, square, sawtooth, Gaussian noise, step, pulse train,
// linear chirp). The output is a pure function of time and parameters, without state, so an
// integrator may evaluate it at any time, in any order, from any thread. The waveforms that jump
// (square, sawtooth, random, step, pulse) declare their edges as discontinuity times, so the
// Simulator stops and restarts the integrator at each edge instead of stepping across it.
#pragma once

#include <cstdint>
#include <string>

#include "framework/leaf_system.h"

namespace handsim {

enum class Waveform {
  /// offset + amplitude * sin(2 pi frequency t + phase).
  kSine,
  /// offset + amplitude in the first half of each period (counted from the phase), offset -
  /// amplitude in the second half: the sign of the sine above, +amplitude at its zeros.
  kSquare,
  /// Simulink's sawtooth: ramps from offset - amplitude at the start of each period (counted from
  /// the phase) up to offset + amplitude at its end, then jumps back.
  kSawtooth,
  /// offset + amplitude * n_k with n_k standard normal, held for sample k = floor(t / period),
  /// t in [k period, (k + 1) period); n_k depends only on (seed, k). amplitude is the standard
  /// deviation and must be >= 0.
  kRandom,
  /// offset before step_time, offset + amplitude from step_time on.
  kStep,
  /// offset + amplitude during the first duty_cycle fraction of each period 1 / frequency,
  /// starting at delay; offset before delay and during the rest of each period.
  kPulse,
  /// offset + amplitude * sin(2 pi (f0 t + (f1 - f0) t^2 / (2 target_time)) + phase): the
  /// frequency rises linearly from f0 at t = 0 through f1 at target_time, and keeps rising.
  kChirp,
};

/// "sine", "square", ...: for messages and parameter listings.
const char* WaveformName(Waveform waveform);

/// The numbers that shape a waveform. Each waveform reads only the fields its comment in Waveform
/// names, and only those become parameters of the block. Amplitude and offset are in the output's
/// unit.
struct SignalGeneratorOptions {
  double amplitude = 1.0;         ///< output unit; the standard deviation for kRandom (>= 0)
  double offset = 0.0;            ///< output unit, added to every waveform
  double frequency = 1.0;         ///< Hz, >= 0 (sine, square, sawtooth, pulse)
  double phase = 0.0;             ///< rad (sine, square, sawtooth, chirp)
  double step_time = 1.0;         ///< s (step)
  double duty_cycle = 0.5;        ///< fraction of a period in (0, 1] (pulse)
  double delay = 0.0;             ///< s, >= 0: the first pulse starts here (pulse)
  double start_frequency = 0.1;   ///< Hz, >= 0: f0 of the chirp
  double target_frequency = 1.0;  ///< Hz, >= 0: f1 of the chirp, reached at target_time
  double target_time = 100.0;     ///< s, > 0 (chirp)
  double sample_period = 0.1;     ///< s, > 0: how long each random value is held (random)
  std::uint64_t seed = 0;         ///< in [0, 2^53], so that it is exact as a parameter (random)
};

class SignalGenerator final : public LeafSystem {
 public:
  /// Output "y" of size 1 in `unit`. The used options become numeric parameters of the same names
  /// ("amplitude", "offset", "frequency", "phase", "step_time", "duty_cycle", "delay",
  /// "start_frequency", "target_frequency", "target_time", "sample_period", "seed"), so they can
  /// change per run. Throws DiagramError naming an option outside its range.
  explicit SignalGenerator(Waveform waveform, const SignalGeneratorOptions& options = {},
                           std::string unit = "1");

  Waveform waveform() const { return waveform_; }

  /// The standard normal number of sample `index` for `seed`: a pure function (splitmix64 hash of
  /// seed and index, then Box-Muller), the same on every call and thread.
  static double StandardNormalSample(std::uint64_t seed, std::int64_t index);

 private:
  void CalcOutput(const Context& context, VectorView y) const;
  // The waveform at time t (CalcOutput at the context's time).
  double ValueAt(const Context& context, double t) const;
  // Square, sawtooth, step, pulse, random: the next edge after t (declared as discontinuities).
  double NextDiscontinuityAfter(const Context& context, double t) const;

  Waveform waveform_;
  // Parameter indices; invalid where the waveform does not use the parameter.
  ParameterIndex amplitude_;
  ParameterIndex offset_;
  ParameterIndex frequency_;
  ParameterIndex phase_;
  ParameterIndex step_time_;
  ParameterIndex duty_cycle_;
  ParameterIndex delay_;
  ParameterIndex start_frequency_;
  ParameterIndex target_frequency_;
  ParameterIndex target_time_;
  ParameterIndex sample_period_;
  ParameterIndex seed_;
};

}  // namespace handsim
