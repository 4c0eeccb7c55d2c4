#include "blocks/sinks/signal_statistics.h"

#include <algorithm>
#include <cmath>

namespace handsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int FirstRowAtOrAfter(const SignalLog& log, double t_from) {
  const auto it = std::lower_bound(log.times.begin(), log.times.end(), t_from);
  return static_cast<int>(it - log.times.begin());
}

// (1 / T) integral f(v) dt by the trapezoid rule (the sample average without a time span).
template <class F>
double Average(const SampledSignal& s, F f) {
  const int n = s.size();
  if (n == 0) return kNaN;
  const double span = s.times[n - 1] - s.times[0];
  double sum = 0;
  if (n == 1 || !(span > 0)) {
    for (int i = 0; i < n; ++i) sum += f(s.values[i]);
    return sum / n;
  }
  for (int i = 1; i < n; ++i)
    sum += 0.5 * (f(s.values[i - 1]) + f(s.values[i])) * (s.times[i] - s.times[i - 1]);
  return sum / span;
}

}  // namespace

SampledSignal LoggedSignal(const SignalLog& log, std::string_view column, double t_from) {
  const int col = log.ColumnIndex(column);
  SampledSignal s;
  for (int r = FirstRowAtOrAfter(log, t_from); r < log.rows(); ++r) {
    s.times.push_back(log.times[r]);
    s.values.push_back(log.value(r, col));
  }
  return s;
}

SampledSignal LoggedDifference(const SignalLog& log, std::string_view a, std::string_view b,
                               double t_from) {
  const int ca = log.ColumnIndex(a), cb = log.ColumnIndex(b);
  SampledSignal s;
  for (int r = FirstRowAtOrAfter(log, t_from); r < log.rows(); ++r) {
    s.times.push_back(log.times[r]);
    s.values.push_back(log.value(r, ca) - log.value(r, cb));
  }
  return s;
}

SampledSignal Difference(const SampledSignal& a, const SampledSignal& b) {
  const int n = std::min(a.size(), b.size());
  SampledSignal d;
  d.times.assign(a.times.begin(), a.times.begin() + n);
  d.values.resize(n);
  for (int i = 0; i < n; ++i) d.values[i] = a.values[i] - b.values[i];
  return d;
}

double FinalValue(const SampledSignal& s) { return s.empty() ? kNaN : s.values.back(); }

double MinValue(const SampledSignal& s) {
  return s.empty() ? kNaN : *std::min_element(s.values.begin(), s.values.end());
}

double MaxValue(const SampledSignal& s) {
  return s.empty() ? kNaN : *std::max_element(s.values.begin(), s.values.end());
}

double MaxAbsValue(const SampledSignal& s) {
  if (s.empty()) return kNaN;
  double m = 0;
  for (double v : s.values) m = std::max(m, std::abs(v));
  return m;
}

double TimeAverage(const SampledSignal& s) {
  return Average(s, [](double v) { return v; });
}

double Rms(const SampledSignal& s) {
  return std::sqrt(Average(s, [](double v) { return v * v; }));
}

std::optional<double> FirstCrossing(const SampledSignal& s, double threshold) {
  for (int i = 1; i < s.size(); ++i) {
    const double v0 = s.values[i - 1], v1 = s.values[i];
    if (v0 < threshold && v1 >= threshold) {
      const double fraction = (threshold - v0) / (v1 - v0);
      return s.times[i - 1] + fraction * (s.times[i] - s.times[i - 1]);
    }
  }
  return std::nullopt;
}

}  // namespace handsim
