// Scalar metrics of one logged signal, computed right after a run so that the run's log can be
// dropped: batches keep one row of numbers per run, never the time series.
#pragma once

#include <optional>

#include "blocks/sinks/signal_log.h"
#include "analysis/spec.h"

namespace handsim::batch {

/// The metric `kind` of column `column` of `log`; empty when it has no value (an empty log, or a
/// first-crossing that never happens). `threshold` is for first-crossing only. The definitions
/// are blocks/sinks/signal_statistics.h's (mean and rms over time by the trapezoid rule), the
/// same that the studies and the report use.
std::optional<double> ComputeMetric(const SignalLog& log, int column, MetricKind kind,
                                    double threshold = 0);

}  // namespace handsim::batch
