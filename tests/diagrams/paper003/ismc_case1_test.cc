// Paper 003, case 1 (Fig 8): the registered ismc_case1a/b/c runs -- a 0.025 V (0.108 N) push of
// 1.5 s on the ring finger's pad at t = 1 s, r_d fixed, G_f 2.28 (paper units) -- against the
// closed form of eq 19 for each of the three (K_i, K_s) sets: the fingertip yields as the
// reference model, r - r_d = G_f F / K_i (y(t - 1) - y(t - 2.5)) with y the unit step response
// of p^2 + K_s p + K_i. The closed form is written out here, for the under- and the overdamped
// set, independently of the blocks.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/types.h"

using namespace handsim;

namespace {

// Unit step response of y'' + K_s y' + K_i y = K_i u (K_s, K_i > 0, zeta != 1).
double UnitStep(double K_s, double K_i, double t) {
  if (t <= 0) return 0;
  const double w = std::sqrt(K_i), zeta = K_s / (2 * w);
  if (zeta < 1) {
    const double root = std::sqrt(1 - zeta * zeta), wd = w * root;
    return 1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta / root * std::sin(wd * t));
  }
  // Two real poles p1 > p2: y = 1 - (p2 e^{p1 t} - p1 e^{p2 t}) / (p2 - p1).
  const double root = std::sqrt(zeta * zeta - 1);
  const double p1 = -w * (zeta - root), p2 = -w * (zeta + root);
  return 1 - (p2 * std::exp(p1 * t) - p1 * std::exp(p2 * t)) / (p2 - p1);
}

// The L1 norm [s] of the impulse response of p / (p^2 + K_s p + K_i), the filter from the sliding
// variable s to r - r_r (eq 20): y'' / K_i with y the unit step response above, by central
// differences, over 30 s (every set has decayed by then).
double SlidingToTrackingL1(double K_s, double K_i) {
  const double h = 1e-4;
  double sum = 0;
  for (double t = h; t < 30.0; t += h) {
    const double y2 =
        (UnitStep(K_s, K_i, t + h) - 2 * UnitStep(K_s, K_i, t) + UnitStep(K_s, K_i, t - h)) /
        (h * h);
    sum += std::abs(y2 / K_i) * h;
  }
  return sum;
}

struct Case1 {
  const char* name;
  double K_i, K_s;
};

constexpr double kNewtonsPerVolt = 4.33;  // the SPTS's 2 psi/V over its 1 cm pad (section 5)
constexpr double kPush = 0.025 * kNewtonsPerVolt;  // [N]
constexpr double kGf = 2.28 / kNewtonsPerVolt;     // [m/(N*s^2)]: f_s in N
constexpr double kStart = 1.0, kWidth = 1.5;       // [s]

}  // namespace

TEST_CASE("case 1: each reference model's yield under the 0.108 N push is eq 19's closed form") {
  const Case1 cases[] = {{"ismc_case1a", 5, 4}, {"ismc_case1b", 5, 25}, {"ismc_case1c", 25, 4}};
  for (const Case1& c : cases) {
    INFO(c.name);
    const RunResult result = RunDefault(BuiltinDiagrams(), c.name);
    REQUIRE(result.ok);
    const SignalLog& log = result.log;
    const std::vector<double> r = log.Column("r"), r_d = log.Column("r_d");
    const std::vector<double> r_r = log.Column("r_r");
    const double static_yield = kGf * kPush / c.K_i;  // 11.4 mm for K_i 5, 2.3 mm for 25
    const std::vector<double> sliding = log.Column("s");
    double peak = 0, model_peak = 0, reference_error = 0, tracking = 0, s_max = 0;
    std::vector<double> times, yields, models;
    for (int i = 0; i < log.rows(); ++i) {
      const double t = log.times[i];
      if (t > kStart + 5.0) break;  // the first push and its decay; the next starts at 7 s
      const double model = static_yield * (UnitStep(c.K_s, c.K_i, t - kStart) -
                                           UnitStep(c.K_s, c.K_i, t - kStart - kWidth));
      times.push_back(t);
      yields.push_back(r[i] - r_d[i]);
      models.push_back(model);
      peak = std::max(peak, r[i] - r_d[i]);
      model_peak = std::max(model_peak, model);
      reference_error = std::max(reference_error, std::abs(r_r[i] - r_d[i] - model));
      tracking = std::max(tracking, std::abs(r[i] - r_r[i]));
      s_max = std::max(s_max, std::abs(sliding[i]));
    }
    // The time the rise first passes half the closed form's peak: well defined where the peak
    // itself is flat (set b's peak is at the push's end).
    const auto half_rise = [&](const std::vector<double>& y) {
      for (std::size_t i = 0; i < y.size(); ++i)
        if (y[i] >= 0.5 * model_peak) return times[i];
      return kInfinity;
    };
    const double l1 = SlidingToTrackingL1(c.K_s, c.K_i);
    INFO("peak " << peak << " m, closed form " << model_peak << " m; half rise at "
                 << half_rise(yields) << " s, closed form " << half_rise(models)
                 << " s; reference model off by " << reference_error << " m; max |r - r_r| "
                 << tracking << " m, max |s| " << s_max << " m/s, L1 " << l1 << " s");
    // The virtual demand r_r is eq 19 itself: its yield is the closed form to rounding.
    CHECK(reference_error < 1e-6 * static_yield);
    // The fingertip follows r_r: r - r_r is s through p / (p^2 + K_s p + K_i) (eq 20), and the
    // sliding term keeps |s| in its boundary layer delta (the push and the stiction are below
    // Gamma_0). The push acts on the finger directly, so r leads r_r within that bound.
    CHECK(s_max < 0.01);  // delta of the ring finger's controller [m/s]
    CHECK(tracking <= 1.02 * l1 * s_max);
    // Against the closed form: a wrong sign gives a negative yield; K_i and K_s swapped moves
    // the half rise by 57 ms (set a), 410 ms (b) or 400 ms (c) and set c's peak by 6 %; G_f read
    // in V instead of N scales the peak by 4.33. The lead above is ~40 ms at the half rise.
    CHECK(peak == Approx(model_peak).epsilon(0.03));
    CHECK(std::abs(half_rise(yields) - half_rise(models)) < 0.05);
  }
}

TEST_CASE("case 1: the claims table's verdict follows the yield, and fails a wrong one") {
  // The registered run's verdict agrees with the closed-form check above; the same run with its
  // yield scaled by 4.33 (G_f read in V instead of N) must be judged as not holding.
  const RunResult result = RunDefault(BuiltinDiagrams(), "ismc_case1c");
  REQUIRE(result.ok);
  const DiagramEntry& entry = BuiltinDiagrams().Find("ismc_case1c");
  auto verdict = [&](const SignalLog& log) {
    for (const KeyFigure& k : entry.key_figures(log))
      if (!k.claim.empty()) return k.verdict;
    return ClaimVerdict::kNone;
  };
  CHECK(verdict(result.log) == ClaimVerdict::kHolds);
  SignalLog scaled = result.log;
  const int r = scaled.ColumnIndex("r"), r_d = scaled.ColumnIndex("r_d");
  for (int i = 0; i < scaled.rows(); ++i) {
    double& value = scaled.values[static_cast<std::size_t>(i * scaled.cols() + r)];
    const double rest = scaled.value(i, r_d);
    value = rest + kNewtonsPerVolt * (value - rest);
  }
  CHECK(verdict(scaled) == ClaimVerdict::kDoesNotHold);
}
