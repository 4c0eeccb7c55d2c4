// Paper 003 (ISMC compliant grasping with the BERUL hand) as registered diagrams: the Fig 4 loop
// on one finger (ismc_finger), the three-finger grasp with the G_f tuner (berul_grasp and its
// variants: cases 4 and 5, Tables I-IV), the experiments of cases 1-3, and two studies that
// compare runs: the tuner's trends and ISMC against plain feedback linearisation.
//
// Units: SI throughout, f_s in N. The paper's G_f is in its own units (f_s in V; we read its r in
// metres, which makes its case-1 yield G_f f_s / K_i = 1.1 cm for a 0.108 N push, a plausible
// finger compliance); G_f[SI] = G_f[paper] / 4.33 N/V.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "blocks/sinks/signal_statistics.h"
#include "diagrams/paper003/berul_finger_loop.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/diagram_builder.h"

namespace handsim {

namespace {

constexpr double kNewtonsPerVolt = VirtualReferenceModel::kPaperSensorNewtonsPerVolt;

std::string Fixed(double x, int digits = 3) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
  return buffer;
}

// ---- the experiments' settings ----

// Case 3's reference model (K_s 8, K_i 18: omega_n 4.24 rad/s, zeta 0.94), also used for the
// grasps (the paper does not say which it used there).
const ReferenceModelGains kCase3Gains{8, 18, 0.5};

// The grasp: the finger closes on the object along an 8 s half-cosine to r_d 2 cm inside the
// object's surface (chosen: deep enough that the initial G_f gives a force near the 0.04 V level,
// slow enough that touching does not spike the force past F_L2 -- with 4 s the thumb's and the
// index finger's touch transients reached 0.19 and 0.24 N and froze their tuners at the start
// value for F_L2 = 0.04 V). The tuner lowers G_f while the finger still closes, as in the paper's
// runs, so the force passes F_L2 during the approach; after the freeze the depth, not F_L2, sets
// the final force (the report says so).
constexpr double kGraspDepth = 0.02;   // [m] below the surface
constexpr double kApproachTime = 8.0;  // [s]
// Section 5.4's protocol (Figs 11-12): tuning for 40 s, the fingers open from 40 s and close
// again from 60 s with G_f fixed, the run ends at 80 s.
constexpr double kTuningEnd = 40, kReclose = 60, kProtocolEnd = 80;  // [s]

// One finger's grasp loop; its tuner's start is set by GraspLoops (it does not enter eq 19 at
// rest, from which the start is derived).
FingerLoopOptions GraspOptions(BerulDigit digit, const GraspedObjectParameters& object,
                               double F_L2_volts) {
  FingerLoopOptions o = DefaultFingerLoopOptions(digit);
  o.gains = kCase3Gains;
  o.object = object;
  o.demand.depth = o.object_gap + kGraspDepth;
  o.demand.approach_time = kApproachTime;
  GfTunerSettings tuning;
  tuning.F_L1 = 0.005 * kNewtonsPerVolt;  // chosen: well above the sensor's noise
  tuning.F_L2 = F_L2_volts * kNewtonsPerVolt;
  tuning.samples_above_F_L1 = 5;  // "4-5 sampling instances"
  tuning.decay = 0.99995;         // "very slowly": -5 % per second of pressing
  o.tuner = tuning;
  return o;
}

const BerulDigit kDigits[] = {BerulDigit::kThumb, BerulDigit::kIndex, BerulDigit::kRing};

// Three loops side by side, each exported as "<digit>.<signal>". The object is held fixed (the
// paper's tube holder), so each fingertip's contact follows from its own r.
std::unique_ptr<Diagram> BuildHand(const std::vector<FingerLoopOptions>& loops,
                                   const std::string& name) {
  DiagramBuilder b;
  for (const FingerLoopOptions& o : loops) {
    const std::string digit = DigitName(o.digit);
    std::unique_ptr<Diagram> loop = BuildFingerLoop(o, digit);
    Diagram* added = b.AddSystem(std::move(loop));
    for (int i = 0; i < added->num_output_ports(); ++i)
      b.ExportOutput(added->get_output_port(i), digit + "." + added->get_output_port(i).name());
  }
  return b.Build(name);
}

std::map<std::string, std::string> LoopUnits(const std::string& prefix) {
  std::map<std::string, std::string> u = {
      {"r_d", "m"},         {"r_r", "m"},         {"r", "m"},           {"f_s", "N"},
      {"volts", "V"},       {"s", "m/s"},         {"F_1", "N"},         {"U", "1"},
      {"G_f", "m/(N*s^2)"}, {"torque[0]", "N*m"}, {"torque[1]", "N*m"}, {"torque", "N*m"}};
  std::map<std::string, std::string> out;
  for (const auto& [k, v] : u) out[prefix + k] = v;
  return out;
}

std::vector<FigureSpec> LoopFigures(const std::string& prefix, const std::string& label,
                                    bool posture, bool force) {
  std::vector<FigureSpec> f;
  f.push_back({prefix + "radius",
               label + "r, r_r and r_d",
               {prefix + "r", prefix + "r_r", prefix + "r_d"},
               "m"});
  if (force) f.push_back({prefix + "force", label + "sensed force f_s", {prefix + "f_s"}, "N"});
  f.push_back({prefix + "sliding", label + "sliding variable s (eq 8)", {prefix + "s"}, "m/s"});
  if (posture)
    f.push_back({prefix + "posture", label + "posture cost U (eq 12)", {prefix + "U"}, "1"});
  return f;
}

// Fixed-step rk4 at the controllers' 1 ms: with the actuator inertia of the loops the stiffest
// mode is ~800 1/s (lambda h = 0.8, inside RK4's stability region), and on ismc_finger the
// result agrees with cvode-bdf (rtol 1e-6) to 1e-10 m and 1e-10 N at 13x less work.
SimulatorConfig LoopSimulator() {
  SimulatorConfig c;
  c.integrator = "rk4";
  c.fixed_step = 1e-3;
  return c;
}

// What every paper-003 entry shares: the paper, the loops' integrator and a 2 ms log.
DiagramEntry LoopEntry(std::string name, std::string description, double duration,
                       std::function<std::unique_ptr<Diagram>()> build) {
  DiagramEntry e;
  e.name = std::move(name);
  e.paper = "003";
  e.description = std::move(description);
  e.duration = duration;
  e.simulator = LoopSimulator();
  e.log_period = 2e-3;
  e.build = std::move(build);
  return e;
}

// ---- ismc_finger: Fig 4 on the index finger pressing the rubber ball ----
FingerLoopOptions IsmcFingerOptions() {
  FingerLoopOptions o = DefaultFingerLoopOptions(BerulDigit::kIndex);
  o.gains = kCase3Gains;
  o.object = RubberBallParameters();
  o.demand.depth = o.object_gap + 0.01;
  o.demand.approach_time = 2.0;
  return o;
}

// The static grasp force the reference model predicts, solved independently of the simulation:
// at rest with s = 0, K_i (r - r_d) = G_f F and r = R + pad - delta, F = F(delta) the object's
// static law (bisection on delta).
double PredictedStaticForce(const FingerLoopOptions& o) {
  const GraspedObjectParameters& p = *o.object;
  const double surface = p.radius + p.pad_radius;
  const double r_d = InitialRadius(o) - o.demand.depth;
  double lo = 0, hi = surface - r_d;  // the penetration lies between 0 and the demand's depth
  for (int i = 0; i < 200; ++i) {
    const double delta = 0.5 * (lo + hi);
    const double mismatch =
        o.gains.K_i * (surface - delta - r_d) - o.gains.G_f * ContactForce(p, delta, 0);
    (mismatch > 0 ? lo : hi) = delta;
  }
  return ContactForce(p, 0.5 * (lo + hi), 0);
}

// The same balance solved for the gain: the G_f [m/(N*s^2), f_s in N] at which the reference
// model rests pressing with `force` [N] > 0, K_i (R + pad - delta(F) - r_d) / F. Below it the
// finger presses harder. The tuner lowers G_f only while f_s > F_L1 and freezes it when f_s
// passes F_L2, so, quasi-statically, tuning can begin only from a start below
// StaticGainAtForce(F_L1), and it ends at StaticGainAtForce(F_L2) whatever the start.
double StaticGainAtForce(const FingerLoopOptions& o, double force) {
  const GraspedObjectParameters& p = *o.object;
  const double r_d = InitialRadius(o) - o.demand.depth;
  return o.gains.K_i * (p.radius + p.pad_radius - StaticPenetration(p, force) - r_d) / force;
}

void RegisterIsmcFinger(DiagramRegistry* registry) {
  DiagramEntry e = LoopEntry(
      "ismc_finger",
      "Fig 4: the index finger under ISMC task control (eq 3-8) and posture control (eq 10-13) at "
      "1 kHz closes on the hard rubber ball; the virtual reference model (eq 19) makes it yield",
      5.0, [] { return BuildFingerLoop(IsmcFingerOptions(), "ismc_finger"); });
  e.units = LoopUnits("");
  e.figures = LoopFigures("", "", true, true);
  e.key_figures = [](const SignalLog& log) {
    const FingerLoopOptions o = IsmcFingerOptions();
    const double predicted = PredictedStaticForce(o);
    std::vector<KeyFigure> k;
    k.push_back({"final contact force f_s", FinalValue(LoggedSignal(log, "f_s")), "N", "",
                 "static prediction K_i (r - r_d) = G_f F: " + Fixed(predicted, 4) + " N"});
    k.push_back({"RMS of r - r_r after 0.5 s", Rms(LoggedDifference(log, "r", "r_r", 0.5)), "m", "",
                 "r should follow the virtual demand r_r (eq 20 with s = 0)"});
    k.push_back({"largest |s|", MaxAbsValue(LoggedSignal(log, "s")), "m/s", "",
                 "bounded by a multiple of delta (eq 7), from t = 0 (s(0) = 0)"});
    // Row 0 is logged before the posture controller's first sample (its held output starts at 0).
    k.push_back({"final posture cost U", FinalValue(LoggedSignal(log, "U")), "1", "",
                 "U after the first sample: " + Fixed(log.Column("U").at(1))});
    return k;
  };
  registry->Add(e);
}

// ---- case 1: force bursts on the ring finger, three reference models (Fig 8) ----
struct Case1Set {
  const char* suffix;
  double K_i, K_s;
  const char* note;
};

FingerLoopOptions Case1Options(const Case1Set& set) {
  FingerLoopOptions o = DefaultFingerLoopOptions(BerulDigit::kRing);
  o.gains = VirtualReferenceModel::FromPaperGains(set.K_s, set.K_i, 2.28);
  o.bursts.force = 0.025 * kNewtonsPerVolt;  // capped at 0.025 V = 0.108 N
  o.bursts.width = 1.5;
  o.bursts.period = 6.0;
  o.bursts.delay = 1.0;
  return o;
}

void RegisterCase1(DiagramRegistry* registry) {
  const Case1Set sets[] = {
      {"a", 5, 4, "omega_n 2.24 rad/s, zeta 0.894 (Fig 8 b)"},
      {"b", 5, 25, "zeta 5.59: sluggish (Fig 8 d)"},
      {"c", 25, 4, "omega_n 5 rad/s, zeta 0.4: stiff and fast (Fig 8 f)"},
  };
  for (const Case1Set& set : sets) {
    DiagramEntry e =
        LoopEntry(std::string("ismc_case1") + set.suffix,
                  std::string("case 1: 0.108 N pushes on the ring finger's pad, r_d fixed, ") +
                      "K_i " + Fixed(set.K_i, 0) + ", K_s " + Fixed(set.K_s, 0) +
                      ", G_f 2.28 (paper units): " + set.note,
                  7.0, [set] { return BuildFingerLoop(Case1Options(set), "ismc_case1"); });
    e.units = LoopUnits("");
    e.figures = LoopFigures("", "", false, true);
    e.key_figures = [set](const SignalLog& log) {
      const FingerLoopOptions o = Case1Options(set);
      const double K_s = o.gains.K_s, K_i = o.gains.K_i;
      const double push = o.bursts.force, width = o.bursts.width, t0 = o.bursts.delay;
      // The reference model's closed-form response to the first push: the difference of two
      // shifted step responses of G_f F / K_i.
      double peak = 0, peak_time = 0;
      for (double t = 0; t <= 5.0; t += 1e-3) {
        const double y = o.gains.G_f * push / K_i *
                         (VirtualReferenceModel::UnitStepResponse(K_s, K_i, t) -
                          VirtualReferenceModel::UnitStepResponse(K_s, K_i, t - width));
        if (y > peak) peak = y, peak_time = t;
      }
      const std::vector<double> r = log.Column("r"), r_d = log.Column("r_d");
      double yield = 0, yield_time = 0;
      for (int i = 0; i < log.rows(); ++i)
        if (log.times[i] < t0 + 5.0 && r[i] - r_d[i] > yield)
          yield = r[i] - r_d[i], yield_time = log.times[i] - t0;
      std::vector<KeyFigure> k;
      // 3 %: the tolerance of tests/diagrams/paper003/ismc_case1_test.cc, which a swapped
      // K_i / K_s (6 % on set c) or G_f read in V (x 4.33) fails.
      k.push_back({"largest yield r - r_d in the first push", yield, "m", "",
                   "reference model, closed form: " + Fixed(1e3 * peak, 3) + " mm",
                   std::string("Fig 8: the finger yields to the push as eq 19's reference model "
                               "with K_i ") +
                       Fixed(set.K_i, 0) + ", K_s " + Fixed(set.K_s, 0) + " (peak within 3 %)",
                   Verdict(std::abs(yield - peak) <= 0.03 * peak)});
      k.push_back({"time of the largest yield after the push starts", yield_time, "s", "",
                   "closed form: " + Fixed(peak_time, 3) + " s"});
      k.push_back({"RMS of r - r_r", Rms(LoggedDifference(log, "r", "r_r")), "m", "",
                   "r follows r_r (Fig 8: r and r_r overlap)"});
      return k;
    };
    registry->Add(e);
  }
}

// ---- cases 2 and 3: posture while enclosing a ball; tracking an opening/closing demand ----

// Case 2's posture gains (section 5.2). The paper's: K_SL = 16 (index) and 160 (thumb) 1/s^2,
// K_v = 4 rad^2/s, the weights (3, 3) and (2, 2) 1/rad^2 and the index finger's phi = (0.45,
// 1.5) rad. K_SL scales M-hat (eq 11), so it is an acceleration and carries over to any hand in
// any torque unit; it is used here. Chosen (the study berul_case2_paper_gains runs the paper's):
//  - K_dp: the loops' 0.05 N*m*s/rad. The paper's 2 N*m*s/rad is a torque per joint speed, which
//    belongs to its hand's inertia; here the null-space motion, sampled at 1 kHz, is stable only
//    for K_dp T / M < 2, M ~ 5.4e-4 kg*m^2 (reflected actuator inertia plus links), i.e.
//    K_dp < ~1.1: with 2 both fingers diverge within 20 ms (K_dp = 1 runs, but against
//    K_SL = 16 it holds the index finger near its start, U 4.19).
//  - the thumb's phi: (0.4, 0.6) rad of DefaultFingerLoopOptions. The paper's (-2.5, 1.5) rad (it
//    says rad, as for the index finger's 0.45, 1.5; degrees would be an almost straight thumb,
//    not one "in front of the object") is in its thumb's joint convention (Fig 3, lost). Read in
//    this thumb's (push-rod theta_0, abduction psi) it bends the push-rod 2.5 rad backwards: U
//    stays at 17 (from 17.5), and the lowest U with the tip on the ball is 9.9, at theta_0 =
//    -1.0 rad and psi = 3.2 rad (the thumb hyperextended and turned over).
//  - delta_SL = K_SL T, the loops' rule (the paper gives none): the boundary-layer rate
//    K_SL / delta_SL is 1 / T.
// The paper prints no unit for K_SL; read as 1/s^2 (M-hat s_hat / |s_hat| times K_SL is a
// torque), the only reading under which eq 11 is a torque in any unit system.
constexpr double kCase2IndexSlidingGain = 16;   // K_SL [1/s^2], section 5.2 (index)
constexpr double kCase2ThumbSlidingGain = 160;  // K_SL [1/s^2], section 5.2 (thumb)
constexpr double kControlPeriod = 1e-3;         // [s]: the loops' 1 kHz

std::vector<FingerLoopOptions> Case2Loops() {
  std::vector<FingerLoopOptions> loops;
  for (BerulDigit d : {BerulDigit::kThumb, BerulDigit::kIndex}) {
    FingerLoopOptions o = DefaultFingerLoopOptions(d);
    o.gains = kCase3Gains;
    o.object = SpongyBallParameters();  // "a ball with a diameter of about 6 cm"
    o.demand.depth = o.object_gap + 0.003;
    o.demand.approach_time = 2.0;
    o.posture_settings.K_SL =
        d == BerulDigit::kThumb ? kCase2ThumbSlidingGain : kCase2IndexSlidingGain;
    o.posture_settings.delta_SL = o.posture_settings.K_SL * kControlPeriod;
    loops.push_back(o);
  }
  return loops;
}

std::vector<FingerLoopOptions> Case3Loops(bool ismc = true, double mass_scale = 1.0,
                                          double friction_scale = 1.0) {
  std::vector<FingerLoopOptions> loops;
  for (BerulDigit d : kDigits) {
    FingerLoopOptions o = DefaultFingerLoopOptions(d);
    o.gains = kCase3Gains;
    o.demand.close_amplitude = 0.02;  // close by 2 cm and open again
    o.demand.close_frequency = 0.2;
    o.ismc.mass_estimate_scale = mass_scale;
    if (!ismc) o.ismc.Gamma_0 = 0;
    o.friction_scale = friction_scale;
    loops.push_back(o);
  }
  return loops;
}

void RegisterCases2And3(DiagramRegistry* registry) {
  DiagramEntry c2 = LoopEntry(
      "berul_case2_posture",
      "case 2: thumb and index finger close on a 6 cm ball while the posture controller (eq 11-13; "
      "the paper's K_SL 160 / 16, K_v, weights and index phi; chosen K_dp 0.05 and thumb phi (0.4, "
      "0.6): see berul_case2_paper_gains) pulls the redundant joints towards the nominal posture",
      15.0, [] { return BuildHand(Case2Loops(), "berul_case2_posture"); });
  for (const char* d : {"thumb.", "index."}) {
    c2.units.merge(LoopUnits(d));
    const auto f = LoopFigures(d, std::string(d) + " ", true, true);
    c2.figures.insert(c2.figures.end(), f.begin(), f.end());
  }
  c2.key_figures = [](const SignalLog& log) {
    std::vector<KeyFigure> k;
    for (const std::string d : {"thumb", "index"}) {
      // Row 0 precedes the posture controller's first sample.
      const std::vector<double> U = log.Column(d + ".U");
      double rise = 0;  // the largest increase of U between logged samples
      for (size_t i = 2; i < U.size(); ++i) rise = std::max(rise, U[i] - U[i - 1]);
      k.push_back({d + ": posture cost U at the end", U.back(), "1", "",
                   "after the first sample " + Fixed(U.at(1)) + "; largest rise between samples " +
                       Fixed(rise, 5) + " (eq 17: U decreases while the task rests)",
                   "Case 2 (eq 17): the posture controller lowers the posture cost U (" + d + ")",
                   Verdict(U.back() < U.at(1))});
      k.push_back({d + ": RMS of r - r_r", Rms(LoggedDifference(log, d + ".r", d + ".r_r")), "m",
                   "", "the task keeps priority over the posture"});
    }
    return k;
  };
  registry->Add(c2);

  DiagramEntry c3 = LoopEntry(
      "berul_case3_tracking",
      "case 3 (Fig 10): thumb, index and ring finger track a 2 cm close-and-open demand at 0.2 Hz "
      "without an object, with stiction, K_s 8, K_i 18 (omega_n 4.24 rad/s, zeta 0.94)",
      10.0, [] { return BuildHand(Case3Loops(), "berul_case3_tracking"); });
  for (BerulDigit d : kDigits) {
    const std::string p = std::string(DigitName(d)) + ".";
    c3.units.merge(LoopUnits(p));
    const auto f = LoopFigures(p, p + " ", false, false);
    c3.figures.push_back(f.front());
  }
  c3.key_figures = [](const SignalLog& log) {
    std::vector<KeyFigure> k;
    for (BerulDigit d : kDigits) {
      const std::string p = DigitName(d);
      const double rms = Rms(LoggedDifference(log, p + ".r", p + ".r_d"));
      // The threshold is chosen: a twentieth of the 20 mm stroke (the paper shows the curves).
      k.push_back({p + ": RMS tracking error r - r_d", rms, "m", "",
                   "Fig 10: r follows r_d while opening and closing (stroke 20 mm)",
                   "Fig 10: the " + p + " tracks the 2 cm close-and-open demand (RMS under 1 mm)",
                   Verdict(rms < 0.05 * 0.020)});
    }
    return k;
  };
  registry->Add(c3);
}

// ---- cases 4 and 5: the tuner on three objects (Tables I-IV) ----
struct GraspCase {
  const char* name;
  const char* object_name;
  GraspedObjectParameters (*object)();
  double F_L2_volts;
  const char* table;
  double paper_G_f[3];  // thumb, index, ring
};

const GraspCase kGraspCases[] = {
    {"berul_grasp",
     "hard rubber ball",
     RubberBallParameters,
     0.01,
     "Table I",
     {9.519, 9.959, 9.993}},
    {"berul_grasp_rubber_40mV",
     "hard rubber ball",
     RubberBallParameters,
     0.04,
     "Table II",
     {8.349, 9.851, 9.118}},
    {"berul_grasp_spongy",
     "hard spongy ball",
     SpongyBallParameters,
     0.02,
     "Table III",
     {9.810, 9.969, 9.998}},
    {"berul_grasp_balloon",
     "soft balloon",
     BalloonParameters,
     0.02,
     "Table IV",
     {9.689, 9.866, 9.401}},
};

// The three loops of grasp `c` before the tuner's start is chosen.
std::vector<FingerLoopOptions> GraspLoopsUnstarted(const GraspCase& c) {
  std::vector<FingerLoopOptions> loops;
  for (BerulDigit d : kDigits) loops.push_back(GraspOptions(d, c.object(), c.F_L2_volts));
  return loops;
}

// One "significantly large" start for every grasp case and finger (section 4.2, step 1), from
// the tuner's own bound and not from the tables: 0.9 of the smallest StaticGainAtForce(F_L1), so
// that every finger's static force exceeds F_L1 by about 10 % and the tuning can begin.
double LargeTunerStart() {
  double start = kInfinity;
  for (const GraspCase& c : kGraspCases)
    for (const FingerLoopOptions& o : GraspLoopsUnstarted(c))
      start = std::min(start, StaticGainAtForce(o, o.tuner->F_L1));
  return 0.9 * start;
}

// The registered grasp `c`: every finger from LargeTunerStart through section 5.4's protocol.
std::vector<FingerLoopOptions> GraspLoops(const GraspCase& c) {
  std::vector<FingerLoopOptions> loops = GraspLoopsUnstarted(c);
  const double start = LargeTunerStart();
  for (FingerLoopOptions& o : loops) {
    o.tuner->initial_G_f = start;
    o.tuner->tuning_end = kTuningEnd;
    o.demand.reopen_time = kTuningEnd;
    o.demand.reclose_time = kReclose;
  }
  return loops;
}

// How often a fingertip's sensed force fell from above 0 to 0 after its first touch: its
// bounces, one count per loss of contact.
int ContactLossesAfterTouch(const std::vector<double>& f_s) {
  int losses = 0;
  bool touched = false;
  for (std::size_t j = 1; j < f_s.size(); ++j) {
    touched = touched || f_s[j] > 0;
    if (touched && f_s[j - 1] > 0 && f_s[j] == 0) ++losses;
  }
  return losses;
}

// The registered grasp `c` with every finger's tuner starting at `start` [m/(N*s^2)], to t_final
// [s] (<= 0: the entry's duration). Throws SimulationError when the run fails.
RunResult RunGraspFrom(const PreparedDiagram& prepared, const GraspCase& c, double start,
                       double t_final) {
  RunRequest request = prepared.DefaultRequest();
  request.t_final = t_final;
  for (BerulDigit d : kDigits)
    request.parameters.push_back(
        {std::string(DigitName(d)) + ".tuner.initial_G_f", Matrix::Constant(1, 1, start)});
  RunResult result = prepared.Run(request);
  if (!result.ok) throw SimulationError(c.name + std::string(": ") + result.error);
  return result;
}

// The mean of `signal` over the protocol's last 5 s: the re-grasp's force with G_f fixed (a mean,
// since a chattering fingertip's force at one instant may be 0).
double RegraspForce(const SignalLog& log, const std::string& signal) {
  const std::vector<double> f = log.Column(signal);
  double sum = 0;
  int rows = 0;
  for (int r = 0; r < log.rows(); ++r)
    if (log.times[r] >= kProtocolEnd - 5) sum += f[static_cast<std::size_t>(r)], ++rows;
  return rows ? sum / rows : 0;
}

// The tuned G_f in the paper's units (f_s in V, r in m).
double PaperUnitsGf(double G_f_si) { return G_f_si * kNewtonsPerVolt; }

void RegisterGrasps(DiagramRegistry* registry) {
  for (const GraspCase& c : kGraspCases) {
    DiagramEntry e = LoopEntry(
        c.name,
        std::string("case ") + (c.object == RubberBallParameters ? "4" : "5") +
            ": thumb, index and ring finger close on the " + c.object_name +
            "; from one large G_f (64.1 paper units) the tuner (Fig 5) lowers it until f_s passes "
            "F_L2 = " +
            Fixed(c.F_L2_volts, 2) + " V (" + c.table +
            "); section 5.4's protocol: tuning to 40 s, open at 40 s, re-grasp with G_f fixed at "
            "60 s",
        kProtocolEnd, [c] { return BuildHand(GraspLoops(c), c.name); });
    e.log_period = 5e-3;
    for (BerulDigit d : kDigits) {
      const std::string p = std::string(DigitName(d)) + ".";
      e.units.merge(LoopUnits(p));
      e.figures.push_back({p + "force", p + " sensed force f_s", {p + "f_s"}, "N"});
      e.figures.push_back({p + "gain", p + " tuned G_f", {p + "G_f"}, "m/(N*s^2)"});
    }
    e.figures.push_back(
        {"radius", "ring finger: r, r_r and r_d", {"ring.r", "ring.r_r", "ring.r_d"}, "m"});
    e.key_figures = [c](const SignalLog& log) {
      const std::vector<FingerLoopOptions> loops = GraspLoops(c);
      std::vector<KeyFigure> k;
      for (int i = 0; i < 3; ++i) {
        const std::string p = DigitName(kDigits[i]);
        FingerLoopOptions fixed = loops[static_cast<std::size_t>(i)];
        const double tuned = FinalValue(LoggedSignal(log, p + ".G_f"));
        k.push_back({p + ": tuned G_f (paper units, f_s in V)", PaperUnitsGf(tuned), "m/(V*s^2)",
                     Fixed(c.paper_G_f[i]),
                     std::string(c.table) + "; eq 19's fixed point " +
                         Fixed(PaperUnitsGf(StaticGainAtForce(fixed, fixed.tuner->F_L2)))});
        fixed.gains.G_f = tuned;
        k.push_back({p + ": re-grasp force with G_f fixed (mean f_s over 75-80 s)",
                     RegraspForce(log, p + ".f_s"), "N", "",
                     "eq 19 at rest for the tuned G_f: " + Fixed(PredictedStaticForce(fixed), 4) +
                         " N; F_L2 = " + Fixed(c.F_L2_volts * kNewtonsPerVolt, 4) + " N"});
      }
      return k;
    };
    registry->Add(e);
  }
}

// ---- studies ----
void RegisterStudies(DiagramRegistry* registry) {
  StudyEntry trends;
  trends.name = "gf_tuning_trends";
  trends.paper = "003";
  trends.description =
      "The tuner's trends stated in sections 5.4-5.5 and 6: on the same object a higher F_L2 gives "
      "a lower G_f (Tables I, II) and a higher force; at the same F_L2 the softer object gives the "
      "lower G_f (Tables III, IV). Runs the four berul_grasp diagrams (tested in "
      "tests/diagrams/paper003/berul_finger_loop_test.cc).";
  trends.run = [] {
    // Looked up when the study runs: the registry being filled here is copied into place.
    std::map<std::string, SignalLog> logs;
    for (const GraspCase& c : kGraspCases) logs[c.name] = RunDefault(BuiltinDiagrams(), c.name).log;
    std::vector<KeyFigure> k;
    for (BerulDigit d : kDigits) {
      const std::string p = std::string(DigitName(d)) + ".G_f";
      const double low = PaperUnitsGf(FinalValue(LoggedSignal(logs["berul_grasp"], p)));
      const double high =
          PaperUnitsGf(FinalValue(LoggedSignal(logs["berul_grasp_rubber_40mV"], p)));
      const double spongy = PaperUnitsGf(FinalValue(LoggedSignal(logs["berul_grasp_spongy"], p)));
      const double balloon = PaperUnitsGf(FinalValue(LoggedSignal(logs["berul_grasp_balloon"], p)));
      // A run whose tuner never lowered G_f ends at its start value: say so beside the trend.
      const std::vector<double> low_log = logs["berul_grasp"].Column(p);
      const bool low_tuned = low_log.back() < low_log.front();
      k.push_back({std::string(DigitName(d)) + ": G_f(0.04 V) - G_f(0.01 V), rubber", high - low,
                   "m/(V*s^2)", "< 0",
                   std::string(high < low ? "holds" : "does NOT hold") +
                       (low_tuned ? "" : "; at 0.01 V G_f is the start value, never lowered"),
                   "Tables I-II: on the same object a higher F_L2 tunes a lower G_f (" +
                       std::string(DigitName(d)) + ")",
                   // Untuned at 0.01 V, the difference compares a tuned value with the start.
                   low_tuned ? Verdict(high < low) : ClaimVerdict::kNotReproducible});
      const std::string f = std::string(DigitName(d)) + ".f_s";
      const double force_low = RegraspForce(logs["berul_grasp"], f);
      const double force_high = RegraspForce(logs["berul_grasp_rubber_40mV"], f);
      // A rise counts when it exceeds 5 % of the lower force: two untuned fingers with the same
      // G_f press alike by eq 19, and their means then differ only by the chatter's scatter.
      const bool rises = force_high > 1.05 * force_low;
      k.push_back({std::string(DigitName(d)) + ": re-grasp f_s(0.04 V) - f_s(0.01 V), rubber",
                   force_high - force_low, "N", "> 5 % of f_s(0.01 V)",
                   std::string(rises ? "holds" : "does NOT hold") + " (f_s(0.01 V) " +
                       Fixed(force_low, 4) + " N)",
                   "Section 5.4: a higher F_L2 grasps with a higher force (" +
                       std::string(DigitName(d)) + ")",
                   Verdict(rises)});
      k.push_back({std::string(DigitName(d)) + ": G_f(balloon) - G_f(spongy), 0.02 V",
                   balloon - spongy, "m/(V*s^2)", "< 0",
                   balloon < spongy ? "holds" : "does NOT hold",
                   "Tables III-IV: at the same F_L2 the softer object tunes the lower G_f (" +
                       std::string(DigitName(d)) + ")",
                   Verdict(balloon < spongy)});
    }
    return k;
  };
  registry->AddStudy(trends);

  // Issue 19 asks the tuner to start from one "significantly large" G_f (step 1 of section 4.2)
  // rather than from Table I's 10. This study measures what each start does on this model: the
  // static force at the start must exceed F_L1 for the tuning to begin (G_f below
  // StaticGainAtForce(F_L1)) and stay below F_L2 not to be frozen at once (G_f above
  // StaticGainAtForce(F_L2)), while a sensitive reference model -- virtual mass 1 / G_f -- that
  // touches a lively object bounces off it. Contact losses after the first touch count the
  // bounces.
  // The tuner block's default G_f, 20 m/(N*s^2), in the paper's units (f_s in V).
  constexpr double kBlockDefaultStart = 86.6;
  StudyEntry starts;
  starts.name = "gf_tuner_start";
  starts.paper = "003";
  starts.description =
      "The four tuned grasps' 40 s of tuning from initial G_f 10 (Table I's value), 20, 43.3 and "
      "86.6 (the block's default, 20 in SI) in the paper's units: per finger the tuned G_f, "
      "whether tuning began, and how often the fingertip lost contact after its first touch.";
  starts.run = [] {
    std::vector<KeyFigure> k;
    for (const GraspCase& c : kGraspCases) {
      const PreparedDiagram prepared(BuiltinDiagrams().Find(c.name));
      for (double start_paper : {10.0, 20.0, 43.3, kBlockDefaultStart}) {
        const RunResult result =
            RunGraspFrom(prepared, c, start_paper / kNewtonsPerVolt, kTuningEnd);
        int steady = 0;  // fingers tuned that kept their contact
        for (int i = 0; i < 3; ++i) {
          const std::string p = DigitName(kDigits[i]);
          const std::vector<double> g = result.log.Column(p + ".G_f");
          const std::vector<double> f = result.log.Column(p + ".f_s");
          const int losses = ContactLossesAfterTouch(f);
          const bool tuned = g.back() < g.front();
          k.push_back({std::string(c.name) + ", " + p + ", start " + Fixed(start_paper, 1) +
                           ": tuned G_f (paper units)",
                       PaperUnitsGf(g.back()), "m/(V*s^2)", Fixed(c.paper_G_f[i]),
                       std::string(tuned ? "tuning began" : "G_f never lowered") + "; " +
                           std::to_string(losses) + " contact losses after the first touch"});
          if (tuned && losses == 0) ++steady;
        }
        if (start_paper == kBlockDefaultStart)
          k.push_back({std::string(c.name) + ", start " + Fixed(start_paper, 1) +
                           ": fingers tuned without losing contact",
                       static_cast<double>(steady), "1", "3", "of thumb, index and ring finger",
                       "Section 4.2: from a significantly large G_f the tuner lowers it to a "
                       "steady grasp (" +
                           std::string(c.name) + ")",
                       Verdict(steady == 3)});
      }
    }
    return k;
  };
  registry->AddStudy(starts);

  // Issue 19: what the tuner converges to. Quasi-statically (s = 0, the finger at rest on the
  // object) the force at a given G_f is eq 19's balance, so tuning starts only from below
  // G_f(F_L1) and freezes at G_f(F_L2) (StaticGainAtForce): the tuned value is set by K_i, the
  // demand's depth in the object, the object's compliance and F_L2, not by the start. One start
  // for every case and finger, derived from that bound and not from the tables: 0.9 of the
  // smallest G_f(F_L1) (so that every finger's static force exceeds F_L1 by about 10 %), run for
  // the paper's 40 s of tuning (section 5.4).
  StudyEntry fixed_point;
  fixed_point.name = "gf_tuner_fixed_point";
  fixed_point.paper = "003";
  fixed_point.description =
      "The four tuned grasps from one start, 0.9 of the largest G_f at which every finger's "
      "static force still reaches F_L1, for 40 s: the tuned G_f per finger against the "
      "quasi-static fixed point K_i (d - delta(F_L2)) / F_L2 (eq 19 at rest) and the tables";
  fixed_point.run = [] {
    const double start = LargeTunerStart();
    std::vector<KeyFigure> k;
    k.push_back({"start G_f (paper units), every case and finger", PaperUnitsGf(start), "m/(V*s^2)",
                 "not given (\"significantly large\")",
                 "0.9 x the smallest K_i (d - delta(F_L1)) / F_L1 over the cases and fingers"});
    for (const GraspCase& c : kGraspCases) {
      const std::vector<FingerLoopOptions> loops = GraspLoops(c);
      const PreparedDiagram prepared(BuiltinDiagrams().Find(c.name));
      const RunResult result = RunGraspFrom(prepared, c, start, kTuningEnd);
      // The reference model resting on the object is a mass 1 / G_f on the springs K_i / G_f and
      // the contact's k_c = n F / delta(F) (the static law's slope), damped by K_s / G_f: it rings
      // at sqrt(K_i + G_f k_c) with damping ratio K_s / (2 sqrt(K_i + G_f k_c)), and the finger
      // must follow that to keep its contact closed.
      {
        const FingerLoopOptions& o = loops.front();
        const double f1 = o.tuner->F_L1;
        const double k_c = o.object->exponent * f1 / StaticPenetration(*o.object, f1);
        const double omega = std::sqrt(o.gains.K_i + start * k_c);
        k.push_back({std::string(c.name) + ": the reference model's contact frequency at the start",
                     omega / (2 * std::numbers::pi), "Hz", "",
                     "sqrt(K_i + G_f k_c) / 2 pi at F_L1 (k_c " + Fixed(k_c, 0) +
                         " N/m), damping ratio " + Fixed(o.gains.K_s / (2 * omega), 3)});
      }
      int at_fixed_point = 0;
      for (int i = 0; i < 3; ++i) {
        const std::string p = DigitName(kDigits[i]);
        const FingerLoopOptions& o = loops[static_cast<std::size_t>(i)];
        const double expected = StaticGainAtForce(o, o.tuner->F_L2);
        const double tuned = FinalValue(LoggedSignal(result.log, p + ".G_f"));
        const std::vector<double> f = result.log.Column(p + ".f_s");
        const int losses = ContactLossesAfterTouch(f);
        if (std::abs(tuned / expected - 1) <= 0.1) ++at_fixed_point;
        k.push_back({std::string(c.name) + ", " + p + ": tuned G_f (paper units)",
                     PaperUnitsGf(tuned), "m/(V*s^2)", Fixed(c.paper_G_f[i]) + " (" + c.table + ")",
                     "fixed point " + Fixed(PaperUnitsGf(expected)) + " (tuned / fixed point " +
                         Fixed(tuned / expected) + "); " + std::to_string(losses) +
                         " contact losses after the first touch"});
      }
      k.push_back({std::string(c.name) + ": fingers within 10 % of the fixed point",
                   static_cast<double>(at_fixed_point), "1", "3", "",
                   "Section 4.2: from a large G_f the tuner settles where the force reaches F_L2 "
                   "(" +
                       std::string(c.name) + ")",
                   Verdict(at_fixed_point == 3)});
    }
    return k;
  };
  registry->AddStudy(fixed_point);

  // Issue 19: section 5.4's whole protocol (Figs 11-12) from the large start: tuning for 40 s,
  // the fingers open from 40 s and close again from 60 s with G_f fixed at its tuned value. With
  // a fixed G_f the re-grasp must press with what eq 19 at rest gives for that G_f
  // (PredictedStaticForce, solved independently of the run): "the suggested technique to capture
  // an appropriate G_f is reliable since it can be repeated".
  StudyEntry protocol;
  protocol.name = "berul_tuning_protocol";
  protocol.paper = "003";
  protocol.description =
      "Section 5.4's protocol (Figs 11-12) for the four grasps from the large start of "
      "gf_tuner_fixed_point: tuning for 40 s, the fingers open at 40 s and close again at 60 s "
      "with G_f fixed; per finger the tuned G_f and the re-grasp's force against eq 19 at rest";
  protocol.run = [] {
    constexpr double kEnd = kProtocolEnd;
    std::vector<KeyFigure> k;
    for (const GraspCase& c : kGraspCases) {
      // The registered grasps run the protocol from the large start.
      const std::vector<FingerLoopOptions> loops = GraspLoops(c);
      const RunResult result = RunDefault(BuiltinDiagrams(), c.name);
      int repeated = 0;
      for (int i = 0; i < 3; ++i) {
        const std::string p = DigitName(kDigits[i]);
        const double tuned = FinalValue(LoggedSignal(result.log, p + ".G_f"));
        FingerLoopOptions fixed = loops[static_cast<std::size_t>(i)];
        fixed.gains.G_f = tuned;
        const double predicted = PredictedStaticForce(fixed);
        // The re-grasp: the mean and the least force over its last 5 s, and its losses of
        // contact after 60 s.
        const std::vector<double> f = result.log.Column(p + ".f_s");
        double least = kInfinity;
        std::vector<double> after;
        for (int r = 0; r < result.log.rows(); ++r) {
          const double value = f[static_cast<std::size_t>(r)];
          if (result.log.times[r] >= kEnd - 5) least = std::min(least, value);
          if (result.log.times[r] >= kReclose) after.push_back(value);
        }
        const double regrasp = RegraspForce(result.log, p + ".f_s");
        const int losses = ContactLossesAfterTouch(after);
        // Repeated: settled in contact at eq 19's force (a bounce at the touch is allowed).
        if (std::abs(regrasp / predicted - 1) <= 0.1 && least > 0) ++repeated;
        k.push_back({std::string(c.name) + ", " + p + ": tuned G_f (paper units)",
                     PaperUnitsGf(tuned), "m/(V*s^2)", Fixed(c.paper_G_f[i]) + " (" + c.table + ")",
                     "frozen at 40 s"});
        k.push_back({std::string(c.name) + ", " + p + ": re-grasp force with G_f fixed (75-80 s)",
                     regrasp, "N", "",
                     "eq 19 at rest for the tuned G_f: " + Fixed(predicted, 4) + " N; F_L2 " +
                         Fixed(c.F_L2_volts * kNewtonsPerVolt, 4) + " N; " +
                         std::to_string(losses) + " contact losses after 60 s"});
      }
      k.push_back({std::string(c.name) + ": fingers whose re-grasp repeats the tuned grasp",
                   static_cast<double>(repeated), "1", "3",
                   "mean force over 75-80 s within 10 % of eq 19's for the fixed G_f, in contact "
                   "throughout",
                   "Section 5.4: the tuned G_f gives the same grasp again after the fingers "
                   "open (" +
                       std::string(c.name) + ")",
                   Verdict(repeated == 3)});
    }
    return k;
  };
  registry->AddStudy(protocol);

  // Issue 19: case 2 with the paper's values that berul_case2_posture does not use (its K_dp and
  // the thumb's phi; the comment at Case2Loops says why), one at a time and together. A run that
  // diverges is reported with the time it failed, not hidden.
  StudyEntry case2;
  case2.name = "berul_case2_paper_gains";
  case2.paper = "003";
  case2.description =
      "berul_case2_posture with the paper's posture values it does not use (section 5.2): K_dp = "
      "2 N*m*s/rad on both fingers, the thumb's phi = (-2.5, 1.5) rad read in this thumb's "
      "coordinates, and both; K_dp = 1 shows the 1 kHz sampling limit K_dp T / M < 2.";
  case2.run = [] {
    const PreparedDiagram prepared(BuiltinDiagrams().Find("berul_case2_posture"));
    Matrix paper_thumb_phi(2, 1);
    paper_thumb_phi << -2.5, 1.5;  // [rad], section 5.2
    auto k_dp = [](double value) {
      return std::vector<ParameterAssignment>{
          {"thumb.posture.K_dp", Matrix::Constant(1, 1, value)},
          {"index.posture.K_dp", Matrix::Constant(1, 1, value)}};
    };
    struct Variant {
      std::string label;
      std::vector<ParameterAssignment> set;
    };
    std::vector<Variant> variants = {
        {"the paper's K_dp = 2", k_dp(2.0)},
        {"K_dp = 1", k_dp(1.0)},
        {"the paper's thumb phi", {{"thumb.posture.nominal", paper_thumb_phi}}},
        {"the paper's K_dp and thumb phi", k_dp(2.0)}};
    variants.back().set.push_back({"thumb.posture.nominal", paper_thumb_phi});
    std::vector<KeyFigure> k;
    for (const Variant& v : variants) {
      RunRequest request = prepared.DefaultRequest();
      request.parameters = v.set;
      const RunResult result = prepared.Run(request);
      k.push_back({v.label + ": simulated time reached", result.t_reached, "s", "",
                   result.ok ? "completed" : "diverged: " + result.error});
      if (!result.ok) continue;
      for (const std::string d : {"thumb", "index"}) {
        const std::vector<double> U = result.log.Column(d + ".U");
        k.push_back({v.label + ", " + d + ": posture cost U at the end", U.back(), "1", "",
                     "after the first sample " + Fixed(U.at(1))});
      }
    }
    return k;
  };
  registry->AddStudy(case2);

  StudyEntry robust;
  robust.name = "ismc_vs_feedback_linearisation";
  robust.paper = "003";
  robust.description =
      "The comparison the paper argues (section 3.1.2) but does not plot: case 3's tracking task "
      "with a 30 % mass underestimate and the plants' stiction, once with ISMC and once with "
      "F_1 = 0 (plain feedback linearisation, Gamma_0 = 0).";
  robust.run = [] {
    std::vector<KeyFigure> k;
    double rms[2][3];
    for (int with_ismc = 0; with_ismc < 2; ++with_ismc) {
      const DiagramEntry e = LoopEntry(
          with_ismc ? "case3_ismc" : "case3_feedback_linearisation", "", 10.0,
          [with_ismc] { return BuildHand(Case3Loops(with_ismc == 1, 0.7, 1.0), "case3"); });
      const PreparedDiagram prepared(e);
      const RunResult result = prepared.Run(prepared.DefaultRequest());
      if (!result.ok) throw SimulationError(e.name + ": " + result.error);
      for (int i = 0; i < 3; ++i) {
        const std::string p = DigitName(kDigits[i]);
        rms[with_ismc][i] = Rms(LoggedDifference(result.log, p + ".r", p + ".r_d"));
      }
    }
    for (int i = 0; i < 3; ++i) {
      const std::string p = DigitName(kDigits[i]);
      k.push_back({p + ": RMS r - r_d, feedback linearisation only", rms[0][i], "m", "", ""});
      k.push_back({p + ": RMS r - r_d, ISMC", rms[1][i], "m", "",
                   rms[1][i] < rms[0][i]
                       ? "ISMC " + Fixed(rms[0][i] / rms[1][i], 1) + " x smaller: the claim holds"
                       : "ISMC is not better here: the claim does NOT hold",
                   "Section 3.1.2: the integral sliding term tracks better than feedback "
                   "linearisation alone under a 30 % mass error and stiction (" +
                       p + ")",
                   Verdict(rms[1][i] < rms[0][i])});
    }
    return k;
  };
  registry->AddStudy(robust);
}

}  // namespace

void RegisterPaper003Diagrams(DiagramRegistry* registry) {
  RegisterIsmcFinger(registry);
  RegisterCase1(registry);
  RegisterCases2And3(registry);
  RegisterGrasps(registry);
  RegisterStudies(registry);
}

HANDSIM_REGISTER_DIAGRAMS(RegisterPaper003Diagrams);

}  // namespace handsim
