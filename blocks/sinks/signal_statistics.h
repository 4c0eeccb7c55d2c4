// Statistics of a logged signal: the one definition of final, min, max, abs-max, mean, RMS and
// first crossing that the batch metrics, the studies and the report's key figures all use.
// Averages are over time (trapezoid rule), not over samples, so that the dense steps an adaptive
// integrator takes near an event weigh no more than the quiet stretches between them.
#pragma once

#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "blocks/sinks/signal_log.h"

namespace handsim {

/// One scalar signal: its sample times [s] (non-decreasing) and values.
struct SampledSignal {
  std::vector<double> times;
  std::vector<double> values;
  int size() const { return static_cast<int>(times.size()); }
  bool empty() const { return times.empty(); }
};

/// Column `column` of `log`, from the first sample at or after `t_from` [s].
SampledSignal LoggedSignal(const SignalLog& log, std::string_view column,
                           double t_from = -std::numeric_limits<double>::infinity());
/// Column `a` minus column `b` of `log` (a tracking error), from `t_from` [s] on.
SampledSignal LoggedDifference(const SignalLog& log, std::string_view a, std::string_view b,
                               double t_from = -std::numeric_limits<double>::infinity());
/// `a` minus `b` sample by sample, over the samples both have, at `a`'s times (two runs of one
/// diagram with the same log period, compared).
SampledSignal Difference(const SampledSignal& a, const SampledSignal& b);

// Each statistic of an empty signal is NaN.
double FinalValue(const SampledSignal& s);
double MinValue(const SampledSignal& s);
double MaxValue(const SampledSignal& s);
double MaxAbsValue(const SampledSignal& s);
/// (1 / T) * integral of v dt by the trapezoid rule over the signal's span T; with one sample,
/// or no time span, the plain average of the samples.
double TimeAverage(const SampledSignal& s);
/// sqrt((1 / T) * integral of v^2 dt), by the same rule as TimeAverage.
double Rms(const SampledSignal& s);
/// The first time the signal goes from below `threshold` to at or above it, linearly
/// interpolated between the two samples (a signal that starts above must dip first); empty when
/// it never does.
std::optional<double> FirstCrossing(const SampledSignal& s, double threshold);

}  // namespace handsim
