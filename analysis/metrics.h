// Scalar metrics of one logged signal, computed right after a run so that the run's log can be
// dropped: batches keep one row of numbers per run, never the time series.
#pragma once

#include <optional>

#include "blocks/sinks/signal_log.h"
#include "analysis/spec.h"

namespace handsim::batch {

/// The metric `kind` of column `column` of `log`; empty when it has no value (an empty log, or a
/// first-crossing that never happens). `threshold` is for first-crossing only.
///  final: the last sample; min, max, abs-max: over the samples;
///  mean: trapezoid integral / time span; rms: sqrt(trapezoid integral of v^2 / time span)
///  (with a single sample, or no time span, both are taken over the samples alone);
///  first-crossing: the first time the signal goes from below `threshold` to at or above it,
///  linearly interpolated between the two samples (a signal starting above must dip first).
std::optional<double> ComputeMetric(const SignalLog& log, int column, MetricKind kind,
                                    double threshold = 0);

}  // namespace handsim::batch
