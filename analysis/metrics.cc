#include "analysis/metrics.h"

#include <algorithm>
#include <cmath>

namespace handsim::batch {

std::optional<double> ComputeMetric(const SignalLog& log, int column, MetricKind kind,
                                    double threshold) {
  const int n = log.rows();
  if (n == 0) return std::nullopt;
  const int cols = log.cols();
  auto v = [&](int row) { return log.values[static_cast<std::size_t>(row) * cols + column]; };
  auto t = [&](int row) { return log.times[row]; };
  switch (kind) {
    case MetricKind::kFinal:
      return v(n - 1);
    case MetricKind::kMin:
    case MetricKind::kMax:
    case MetricKind::kAbsMax: {
      double lo = v(0), hi = v(0), abs_hi = std::abs(v(0));
      for (int i = 1; i < n; ++i) {
        lo = std::min(lo, v(i));
        hi = std::max(hi, v(i));
        abs_hi = std::max(abs_hi, std::abs(v(i)));
      }
      return kind == MetricKind::kMin ? lo : kind == MetricKind::kMax ? hi : abs_hi;
    }
    case MetricKind::kMean:
    case MetricKind::kRms: {
      const bool squared = kind == MetricKind::kRms;
      auto f = [&](int row) { return squared ? v(row) * v(row) : v(row); };
      const double span = t(n - 1) - t(0);
      double average = 0;
      if (n == 1 || !(span > 0)) {
        for (int i = 0; i < n; ++i) average += f(i);
        average /= n;
      } else {
        double integral = 0;
        for (int i = 1; i < n; ++i) integral += 0.5 * (f(i - 1) + f(i)) * (t(i) - t(i - 1));
        average = integral / span;
      }
      return squared ? std::sqrt(average) : average;
    }
    case MetricKind::kFirstCrossing:
      for (int i = 1; i < n; ++i) {
        if (v(i - 1) < threshold && v(i) >= threshold) {
          const double fraction = (threshold - v(i - 1)) / (v(i) - v(i - 1));
          return t(i - 1) + fraction * (t(i) - t(i - 1));
        }
      }
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace handsim::batch
