#include "analysis/metrics.h"

#include "blocks/sinks/signal_statistics.h"

namespace handsim::batch {

std::optional<double> ComputeMetric(const SignalLog& log, int column, MetricKind kind,
                                    double threshold) {
  if (log.rows() == 0) return std::nullopt;
  const SampledSignal s = LoggedSignal(log, log.columns.at(column));
  switch (kind) {
    case MetricKind::kFinal:
      return FinalValue(s);
    case MetricKind::kMin:
      return MinValue(s);
    case MetricKind::kMax:
      return MaxValue(s);
    case MetricKind::kAbsMax:
      return MaxAbsValue(s);
    case MetricKind::kMean:
      return TimeAverage(s);
    case MetricKind::kRms:
      return Rms(s);
    case MetricKind::kFirstCrossing:
      return FirstCrossing(s, threshold);
  }
  return std::nullopt;
}

}  // namespace handsim::batch
