// The one definition of a logged signal's statistics (blocks/sinks/signal_statistics.h), checked
// against integrals done by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "blocks/sinks/signal_statistics.h"

namespace handsim {
namespace {

SignalLog TwoColumnLog(const std::vector<double>& t, const std::vector<double>& a,
                       const std::vector<double>& b) {
  SignalLog log;
  log.columns = {"a", "b"};
  for (size_t i = 0; i < t.size(); ++i) {
    log.times.push_back(t[i]);
    log.values.push_back(a[i]);
    log.values.push_back(b[i]);
  }
  return log;
}

}  // namespace

TEST_CASE("averages are over time, not over samples: dense samples weigh no more") {
  // v = 0 on [0, 1] sampled densely, v = 2 on (1, 3] sampled once at 3 after a jump at 1 + 1e-9:
  // the trapezoid integral is ~0 + 2 * 2 = 4 over T = 3, whatever the number of samples before 1.
  std::vector<double> t, v;
  for (int i = 0; i <= 100; ++i) t.push_back(i / 100.0), v.push_back(0);
  t.push_back(1 + 1e-9), v.push_back(2);
  t.push_back(3), v.push_back(2);
  const SampledSignal s{t, v};
  CHECK(TimeAverage(s) == Approx(4.0 / 3).epsilon(1e-8));
  CHECK(Rms(s) == Approx(std::sqrt(8.0 / 3)).epsilon(1e-8));
  CHECK(MaxAbsValue(s) == 2);
  CHECK(FinalValue(s) == 2);
}

TEST_CASE("the RMS of a sine over whole periods is amplitude / sqrt 2") {
  std::vector<double> t, v;
  for (int i = 0; i <= 2000; ++i) {
    t.push_back(i * 1e-3);
    v.push_back(3 * std::sin(2 * std::numbers::pi * t.back()));
  }
  CHECK(Rms({t, v}) == Approx(3 / std::sqrt(2.0)).epsilon(1e-5));
  CHECK(std::abs(TimeAverage({t, v})) < 1e-12);
  // A rising crossing of 1.5 = 3 sin(2 pi t) is at t = 1/12 s, interpolated between samples.
  CHECK(*FirstCrossing({t, v}, 1.5) == Approx(1.0 / 12).margin(2e-6));
  CHECK_FALSE(FirstCrossing({t, v}, 3.5).has_value());
}

TEST_CASE("a logged difference from t_from on, and two runs compared sample by sample") {
  const SignalLog log = TwoColumnLog({0, 1, 2, 3}, {1, 2, 4, 8}, {0, 1, 1, 1});
  const SampledSignal d = LoggedDifference(log, "a", "b", 1.0);  // rows at t = 1, 2, 3
  REQUIRE(d.size() == 3);
  CHECK(d.values == std::vector<double>{1, 3, 7});
  // Trapezoid over [1, 3]: (1 + 3) / 2 + (3 + 7) / 2 = 7, over T = 2.
  CHECK(TimeAverage(d) == Approx(3.5));
  const SampledSignal shorter{{0, 1}, {5, 5}};
  const SampledSignal diff = Difference(LoggedSignal(log, "a"), shorter);
  CHECK(diff.times == std::vector<double>{0, 1});
  CHECK(diff.values == std::vector<double>{-4, -3});
  CHECK(std::isnan(Rms(SampledSignal{})));
  CHECK_THROWS_WITH(LoggedSignal(log, "c"), Catch::Contains("c"));
}

}  // namespace handsim
