// Paper 003's Fig 4 loop in closed loop on the BERUL plants: the static grasp force against the
// equilibrium of the reference model and the object's law, the yield under a push against the
// reference model's closed form, and the G_f tuner's trends of sections 5.4-5.5 in the
// registered grasps at the paper's force levels.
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

namespace {

// A registered grasp run with its defaults, and the value of one of its parameters as used.
struct GraspRun {
  RunResult result;
  double Parameter(const std::string& path) const {
    for (std::size_t i = 0; i < result.parameters.size(); ++i)
      if (result.parameters[i].path == path) return result.parameter_values[i](0, 0);
    FAIL("no parameter " << path);
    return 0;
  }
  double Final(const std::string& signal) const { return result.log.Column(signal).back(); }
};

GraspRun RunGrasp(const std::string& name) {
  const PreparedDiagram prepared(BuiltinDiagrams().Find(name));
  GraspRun run{prepared.Run(prepared.DefaultRequest())};
  INFO(name << ": " << run.result.error);
  REQUIRE(run.result.ok);
  return run;
}

constexpr double kNewtonsPerVolt = 4.33;  // paper 003, section 5 (errata: all force levels)
const char* const kGraspDigits[] = {"thumb", "index", "ring"};

}  // namespace

// Hand computations shared by the grasp tests: the reference model's K_i 18 N/m, the demand 20 mm
// inside the surface, F_L1 = 0.005 V, and the static law F = k (1 mm) (delta / 1 mm)^n of each
// object (rubber k 1e4 N/m n 1.5, foam 1e3 n 1.5, balloon 1e2 n 1).
constexpr double kK_i = 18, kDepth = 0.020, kF_L1 = 0.005 * kNewtonsPerVolt;
double Penetration(double k, double n, double force) {
  return 1e-3 * std::pow(force / (k * 1e-3), 1 / n);
}
// Eq 19 at rest: the G_f at which the static grasp force is `force`.
double GainAtForce(double k, double n, double force) {
  return kK_i * (kDepth - Penetration(k, n, force)) / force;
}

// Issue 19: the registered grasps start from one large G_f derived from the tuner's bound and not
// from the tables -- 0.9 of the smallest G_f at which the static force still reaches F_L1, which
// is the balloon's (bounds 16.61 rubber, 16.56 foam, 16.45 balloon) -- and run section 5.4's
// protocol: tuning to 40 s, open at 40 s, re-grasp at 60 s.
TEST_CASE("the registered grasps start every finger from one large G_f and run the protocol") {
  CHECK(GainAtForce(1e4, 1.5, kF_L1) > GainAtForce(1e2, 1, kF_L1));
  CHECK(GainAtForce(1e3, 1.5, kF_L1) > GainAtForce(1e2, 1, kF_L1));
  const double start = 0.9 * GainAtForce(1e2, 1, kF_L1);  // 14.80 (64.1 in paper units)
  for (const char* name :
       {"berul_grasp", "berul_grasp_rubber_40mV", "berul_grasp_spongy", "berul_grasp_balloon"}) {
    const DiagramEntry& entry = BuiltinDiagrams().Find(name);
    CHECK(entry.duration == 80);
    const PreparedDiagram prepared(entry);
    RunRequest request = prepared.DefaultRequest();
    request.t_final = 1e-3;  // the parameters as used, without the whole run
    const GraspRun run{prepared.Run(request)};
    REQUIRE(run.result.ok);
    for (const std::string d : kGraspDigits) {
      INFO(name << ", " << d);
      CHECK(run.Parameter(d + ".tuner.initial_G_f") == Approx(start));
      CHECK(run.Parameter(d + ".tuner.F_L1") == Approx(kF_L1));
      CHECK(run.Parameter(d + ".tuner.tuning_end") == 40);
      CHECK(run.Parameter(d + ".demand_open.start_time") == 40);
      CHECK(run.Parameter(d + ".demand_reclose.start_time") == 60);
    }
  }
}

// The balloon (linear, k 100 N/m): from the large start each finger's tuner settles at eq 19's
// fixed point, where the static force is F_L2 = 0.0866 N, and the re-grasp with G_f fixed (60 to
// 80 s) presses F_L2 again -- "the suggested technique ... can be repeated" (section 5.4).
TEST_CASE("the registered balloon grasp settles at eq 19's fixed point and repeats it") {
  const double F_L2 = 0.02 * kNewtonsPerVolt;
  const GraspRun run = RunGrasp("berul_grasp_balloon");
  for (const std::string d : kGraspDigits) {
    INFO(d);
    CHECK(run.Parameter(d + ".object.stiffness") == 100);
    CHECK(run.Parameter(d + ".reference_model.K_i") == kK_i);
    CHECK(run.Parameter(d + ".tuner.F_L2") == Approx(F_L2));
    // The demand's stroke: the 4 mm gap to the surface, then the depth inside it.
    CHECK(run.Parameter(d + ".demand.start") - run.Parameter(d + ".demand.end") ==
          Approx(0.004 + kDepth));
    CHECK(run.Final(d + ".G_f") == Approx(GainAtForce(1e2, 1, F_L2)).epsilon(0.01));  // 3.977
    CHECK(run.Final(d + ".f_s") == Approx(F_L2).epsilon(0.02));
  }
}

// Section 5.5 (Tables III and IV, F_L2 = 0.02 V = 0.0866 N, the registered runs): the softer
// object tunes the lower G_f. Eq 19 at rest gives why: the balloon's larger penetration at F_L2
// (0.87 mm against the foam's 0.20 mm) leaves less of the depth to the reference model's spring.
// The foam's thumb and ring finger settle at its fixed point; its index finger chatters (contact
// lost and regained, study gf_tuner_fixed_point) and stays near its start, above either.
TEST_CASE("the registered spongy-ball and balloon grasps: the softer object gives the lower G_f") {
  const double F_L2 = 0.02 * kNewtonsPerVolt;
  const GraspRun spongy = RunGrasp("berul_grasp_spongy");
  const GraspRun balloon = RunGrasp("berul_grasp_balloon");
  const double foam_fixed_point = GainAtForce(1e3, 1.5, F_L2);  // 4.116
  REQUIRE(GainAtForce(1e2, 1, F_L2) < foam_fixed_point);
  for (const std::string d : {"thumb", "ring"}) {
    INFO(d);
    CHECK(spongy.Final(d + ".G_f") == Approx(foam_fixed_point).epsilon(0.01));
  }
  for (const std::string d : kGraspDigits) {
    INFO(d);
    CHECK(spongy.Parameter(d + ".tuner.F_L2") == Approx(F_L2));
    CHECK(balloon.Final(d + ".G_f") < spongy.Final(d + ".G_f"));
  }
}

// Section 5.4 (Tables I and II, hard rubber ball, the registered runs at the paper's levels
// 0.0433 and 0.1733 N). The ring finger keeps its contact: at 0.1733 N it tunes down towards eq
// 19's fixed point, but the "very slow" decay (0.99995 per 1 ms sample) cannot reach it within
// the 40 s of tuning, and at 0.0433 N the force passes F_L1 and F_L2 within the 5 samples the
// tuner waits, so G_f keeps its start: higher F_L2, lower G_f and more force. The thumb and index
// finger chatter on the rubber (study gf_tuner_fixed_point): there the trend is not reproduced.
// In every run G_f is frozen from 40 s on.
TEST_CASE("the registered rubber-ball grasps: the ring finger tunes lower and presses harder") {
  const GraspRun low = RunGrasp("berul_grasp"), high = RunGrasp("berul_grasp_rubber_40mV");
  const double F_L2 = 0.04 * kNewtonsPerVolt;
  CHECK(low.Parameter("ring.tuner.F_L2") == Approx(0.01 * kNewtonsPerVolt));  // 0.0433 N
  CHECK(high.Parameter("ring.tuner.F_L2") == Approx(F_L2));                   // 0.1733 N
  const double start = high.Parameter("ring.tuner.initial_G_f");
  const double g_high = high.Final("ring.G_f");
  // Below the start, above both the fixed point (2.070) and the fastest decay's 40 s (2.003).
  CHECK(g_high < 0.9 * start);
  CHECK(g_high > GainAtForce(1e4, 1.5, F_L2));
  CHECK(g_high > start * std::pow(0.99995, 40000));
  CHECK(g_high < low.Final("ring.G_f"));
  CHECK(high.Final("ring.f_s") > low.Final("ring.f_s"));
  for (const GraspRun* run : {&low, &high})
    for (const std::string d : kGraspDigits) {
      const std::vector<double> g = run->result.log.Column(d + ".G_f");
      const std::vector<double>& t = run->result.log.times;
      const auto frozen = std::lower_bound(t.begin(), t.end(), 40.0 + 1e-9) - t.begin();
      INFO(d << " from row " << frozen);
      CHECK(g.back() == g[static_cast<std::size_t>(frozen)]);
    }
}

// Case 2 (section 5.2): the registered diagram runs the paper's K_SL, K_v, weights and index
// phi; its K_dp is chosen because the paper's 2 N*m*s/rad is past the 1 kHz limit of sampled
// damping, K_dp T / M < 2 with the null-space inertia M >= the reflected 5e-4 kg*m^2 (hand
// computation: the limit lies between 1 and 2 N*m*s/rad for M in [5e-4, 1e-3] kg*m^2).
TEST_CASE("case 2 runs the paper's posture gains, and the paper's K_dp diverges at 1 kHz") {
  const PreparedDiagram prepared(BuiltinDiagrams().Find("berul_case2_posture"));
  RunRequest request = prepared.DefaultRequest();
  request.t_final = 0.1;
  const RunResult defaults = prepared.Run(request);
  REQUIRE(defaults.ok);
  auto value = [&](const std::string& path) {
    for (std::size_t i = 0; i < defaults.parameters.size(); ++i)
      if (defaults.parameters[i].path == path) return Matrix(defaults.parameter_values[i]);
    FAIL("no parameter " << path);
    return Matrix();
  };
  CHECK(value("index.posture.K_SL")(0, 0) == 16);
  CHECK(value("thumb.posture.K_SL")(0, 0) == 160);
  for (const std::string d : {"index", "thumb"}) CHECK(value(d + ".posture.K_v")(0, 0) == 4);
  CHECK(value("index.posture.weights").isApprox(Eigen::Vector2d(3, 3)));
  CHECK(value("thumb.posture.weights").isApprox(Eigen::Vector2d(2, 2)));
  CHECK(value("index.posture.nominal").isApprox(Eigen::Vector2d(0.45, 1.5)));
  for (const double k_dp : {1.0, 2.0}) {
    request.parameters = {{"thumb.posture.K_dp", Matrix::Constant(1, 1, k_dp)},
                          {"index.posture.K_dp", Matrix::Constant(1, 1, k_dp)}};
    const RunResult run = prepared.Run(request);
    INFO("K_dp " << k_dp << ": " << run.error);
    CHECK(run.ok == (k_dp < 1.5));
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

// Section 5.4's protocol demand (DemandProfile::reopen_time): closed by approach_time, open again
// (back at r(0)) approach_time after reopen_time, closed again from reclose_time, with the
// half-cosine's speed pi stroke / (2 T) at each ramp's middle.
TEST_CASE("the protocol's demand closes, opens at reopen_time and closes again at reclose_time") {
  FingerLoopOptions o = DefaultFingerLoopOptions(BerulDigit::kRing);
  o.object = BalloonParameters();
  o.demand.depth = 0.024;
  o.demand.approach_time = 8;
  o.demand.reopen_time = 40;
  o.demand.reclose_time = 60;
  const double r0 = InitialRadius(o);
  auto loop = BuildFingerLoop(o, "ring");
  SimulatorConfig config;  // as the registered loops run
  config.integrator = "rk4";
  config.fixed_step = 1e-3;
  Simulator sim(*loop, nullptr, config);
  auto r_d = [&](double t) {
    sim.AdvanceTo(t);
    return loop->get_output_port("r_d").Eval(sim.get_context())[0];
  };
  CHECK(r_d(20) == Approx(r0 - 0.024).margin(1e-12));
  CHECK(r_d(44) == Approx(r0 - 0.012).margin(1e-12));  // half way open
  CHECK(r_d(55) == Approx(r0).margin(1e-12));
  CHECK(r_d(64) == Approx(r0 - 0.012).margin(1e-12));
  CHECK(r_d(75) == Approx(r0 - 0.024).margin(1e-12));
  o.demand.reclose_time = 45;  // before the opening has ended
  CHECK_THROWS_WITH(BuildFingerLoop(o, "ring"), Catch::Contains("reclose_time must come after"));
}
