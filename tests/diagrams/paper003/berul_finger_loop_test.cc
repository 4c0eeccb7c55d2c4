// Paper 003's Fig 4 loop in closed loop on the BERUL plants: the static grasp force against the
// equilibrium of the reference model and the object's law, the yield under a push against the
// reference model's closed form, and the G_f tuner's trends with F_L2 and with the object.
#include "diagrams/paper003/berul_finger_loop.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/sinks/logger.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;

namespace {

SimulatorConfig LoopConfig() {
  SimulatorConfig c;
  c.rtol = 1e-6;
  c.atol = 1e-9;
  c.max_step = 1e-3;
  return c;
}

// Runs a loop for `t` seconds and returns its log (every 2 ms).
SignalLog RunLoop(const FingerLoopOptions& o, double t) {
  DiagramEntry e;
  e.name = "loop";
  e.duration = t;
  e.simulator = LoopConfig();
  e.log_period = 2e-3;
  e.build = [o] { return BuildFingerLoop(o, "loop"); };
  const PreparedDiagram prepared(e);
  const RunResult result = prepared.Run(prepared.DefaultRequest());
  REQUIRE(result.ok);
  return result.log;
}

// Static equilibrium with s = 0 at rest: K_i (r - r_d) = G_f F(delta), r = R + pad - delta,
// solved by bisection on the object's static law (independent of the simulation).
double StaticForce(const FingerLoopOptions& o) {
  const GraspedObjectParameters& p = *o.object;
  const double surface = p.radius + p.pad_radius;
  const double r_d = InitialRadius(o) - o.demand.depth;
  double lo = 0, hi = surface - r_d;
  for (int i = 0; i < 200; ++i) {
    const double delta = 0.5 * (lo + hi);
    (o.gains.K_i * (surface - delta - r_d) > o.gains.G_f * ContactForce(p, delta, 0) ? lo : hi) =
        delta;
  }
  return ContactForce(p, 0.5 * (lo + hi), 0);
}

double Step(double K_s, double K_i, double t) {
  if (t <= 0) return 0;
  const double w = std::sqrt(K_i), zeta = K_s / (2 * w), wd = w * std::sqrt(1 - zeta * zeta);
  return 1 - std::exp(-zeta * w * t) *
                 (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
}

FingerLoopOptions RingOn(const GraspedObjectParameters& object, double F_L2) {
  FingerLoopOptions o = DefaultFingerLoopOptions(BerulDigit::kRing);
  o.gains = ReferenceModelGains{8, 18, 0.5};
  o.object = object;
  o.demand.depth = o.object_gap + 0.02;
  o.demand.approach_time = 2.0;
  GfTunerSettings t;
  t.initial_G_f = 2.3;
  t.F_L1 = 0.02;
  t.F_L2 = F_L2;
  t.decay = 0.9995;  // faster than the diagrams' so the test stays short
  o.tuner = t;
  return o;
}

}  // namespace

TEST_CASE("pressing the rubber ball, the index finger settles at the reference model's force") {
  FingerLoopOptions o = DefaultFingerLoopOptions(BerulDigit::kIndex);
  o.gains = ReferenceModelGains{8, 18, 0.5};
  o.object = RubberBallParameters();
  o.demand.depth = o.object_gap + 0.01;
  o.demand.approach_time = 1.5;
  const SignalLog log = RunLoop(o, 4.0);
  const double expected = StaticForce(o);  // ~ K_i * 1 cm / G_f = 0.36 N
  CHECK(expected > 0.3);
  // The sensor adds no noise here; the residual is the stiction the sliding term leaves within
  // its boundary layer (|s| ~ delta), a few per cent of the force.
  CHECK(log.Column("f_s").back() == Approx(expected).epsilon(0.05));
  // Once at rest the fingertip sits at the virtual demand r_r (eq 20 with s constant), to well
  // under the 1 cm yield. (While the force builds up r_r dips into the ball, which r cannot:
  // the rigid surface stops it.)
  const std::vector<double> r = log.Column("r"), r_r = log.Column("r_r");
  for (int i = 0; i < log.rows(); ++i)
    if (log.times[i] > 3.0) CHECK(std::abs(r[i] - r_r[i]) < 1e-4);
}

TEST_CASE("a 0.108 N push makes the ring finger yield as the reference model's closed form") {
  FingerLoopOptions o = DefaultFingerLoopOptions(BerulDigit::kRing);
  o.gains = VirtualReferenceModel::FromPaperGains(4, 25, 2.28);  // case 1 (c): stiff and fast
  o.bursts.force = 0.108;
  o.bursts.delay = 0.5;
  o.bursts.width = 1.0;
  o.bursts.period = 10;
  const SignalLog log = RunLoop(o, 2.5);
  const std::vector<double> r = log.Column("r"), r_d = log.Column("r_d");
  const double scale = o.gains.G_f * o.bursts.force / o.gains.K_i;  // static yield, 2.3 mm
  double worst = 0;
  for (int i = 0; i < log.rows(); ++i) {
    const double t = log.times[i] - o.bursts.delay;
    const double model =
        scale * (Step(o.gains.K_s, o.gains.K_i, t) - Step(o.gains.K_s, o.gains.K_i, t - 1.0));
    worst = std::max(worst, std::abs((r[i] - r_d[i]) - model));
  }
  // r - r_r is s filtered by p / (p^2 + K_s p + K_i) (eq 20), whose L1 norm for K_s 4, K_i 25
  // is below 0.2 s: |r - r_r| <= 0.2 s * max|s|. And |s| stays in the boundary layer delta
  // (stiction and the push are below Gamma_0). The 1 ms sensing lag adds 5 % of the yield.
  const double s_max = [&] {
    double m = 0;
    for (double v : log.Column("s")) m = std::max(m, std::abs(v));
    return m;
  }();
  CHECK(s_max < o.ismc.delta);
  const std::vector<double> r_r = log.Column("r_r");
  double worst_r_r = 0;
  for (int i = 0; i < log.rows(); ++i) worst_r_r = std::max(worst_r_r, std::abs(r[i] - r_r[i]));
  CHECK(worst_r_r < 0.2 * s_max);
  CHECK(worst < 0.2 * s_max + 0.05 * scale);
  CHECK(worst < 0.5 * scale);  // and the yield is the reference model's, not noise
}

TEST_CASE("the tuner freezes a lower G_f for a higher F_L2, and for the softer object") {
  // At the initial G_f the static force would be K_i * 2 cm / 2.3 = 0.157 N: both levels need
  // the tuner to lower G_f (to about 1.8 and 1.2).
  const FingerLoopOptions low = RingOn(RubberBallParameters(), 0.2);
  const FingerLoopOptions high = RingOn(RubberBallParameters(), 0.3);
  const FingerLoopOptions soft = RingOn(BalloonParameters(), 0.2);
  const SignalLog a = RunLoop(low, 6.0), b = RunLoop(high, 6.0), c = RunLoop(soft, 6.0);
  const double g_low = a.Column("G_f").back(), g_high = b.Column("G_f").back();
  const double g_soft = c.Column("G_f").back();
  CHECK(g_high < g_low);
  CHECK(g_soft < g_low);
  CHECK(g_low < 2.3);  // each really tuned
  // Frozen: the last G_f was reached when f_s first passed F_L2, and stays.
  for (const auto* log : {&a, &b, &c}) {
    const std::vector<double> g = log->Column("G_f");
    CHECK(g[g.size() - 1] == g[g.size() - 200]);
  }
}

TEST_CASE("every paper-003 diagram builds and its figures name logged signals") {
  int count = 0;
  for (const DiagramEntry& e : BuiltinDiagrams().entries()) {
    if (e.paper != "003") continue;
    ++count;
    const PreparedDiagram prepared(e);
    const auto& names = prepared.signal_names();
    for (const FigureSpec& f : e.figures)
      for (const std::string& s : f.signals) {
        INFO(e.name << ": figure " << f.name << " signal " << s);
        CHECK(std::find(names.begin(), names.end(), s) != names.end());
      }
  }
  CHECK(count >= 9);
  CHECK(BuiltinDiagrams().studies().size() >= 2);
}
