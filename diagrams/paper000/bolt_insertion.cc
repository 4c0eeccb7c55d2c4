// Paper 000's closed-loop bolt insertion (section 2, Fig 6): the assembly strategy supervises,
// the stiffness subsystem switches the grasp stiffness by strategy step, and the compliant bolt
// on the holed surface (eq 17-20 with the groove) answers with its position, depth and force.
// The hole lies at polar (2 cm, pi/6) from the bolt's start: the paper prints "r = 2" without a
// unit; 2 cm is chosen (inside the default e_max of 2.5 cm, a few hole radii away).
// bolt_insertion_bullet: the same loop with the environment force from Bullet (plants/bullet's
// keyed bolt against the holed plate, default sizes: bolt radius 5 mm, hole radius 5.5 mm, key
// 2 x 1 mm, slot 2.6 mm wide), the plate's hole centre at the same place. The pressed rigid bolt
// feels F_c wherever the plate carries it and 0 once it drops through -- only when centred within
// the clearance (0.5 mm, 0.55 mm measured) with its key facing the slot: there is no eq 20 edge
// profile to detect and no chamfer to centre on. So the search squares are 1 mm apart (every
// point of the disc is within 0.5 mm of the path) and the bolt starts with its key facing the
// slot (a misaligned key rests on the plate: F_c everywhere, nothing to detect). The plant drops
// the bolt when the Bullet force falls below half the pressing force.
// Both registered diagrams keep the bolt without tilt. The study bolt_compliance_centre (issue
// 19) runs bolt_insertion with the tilting bolt (BoltOnSurfaceOptions::tilt: the whole 6 x 6
// grasp stiffness, the contact at the tip 40 mm below the grasp centre) for three compliance
// centres.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <numbers>
#include <thread>

#include "blocks/assembly/assembly_strategy.h"
#include "blocks/math/demux.h"
#include "blocks/math/sum.h"
#include "blocks/stiffness/achievable_stiffness.h"
#include "blocks/stiffness/stiffness_decoupling.h"
#include "blocks/stiffness/stiffness_subsystem.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/check.h"
#include "framework/diagram_builder.h"
#include "plants/assembly/bolt_on_surface.h"
#include "plants/assembly/three_finger_bolt_grasp.h"
#include "plants/bullet/bullet_bolt_contact.h"

namespace handsim {

namespace {

// Where the hole is, relative to the bolt's start: distance = disc_radius * sqrt(area_fraction)
// at `bearing`. With area_fraction and bearing drawn uniformly from [0, 1] and [0, 2 pi), the
// hole is uniform over the disc of radius disc_radius (the batch spec has no disc sampling).
class HolePlacement final : public LeafSystem {
 public:
  HolePlacement() {
    disc_radius_ = DeclareNumericParameter("disc_radius", 0.02, "m", 0, kInfinity,
                                           "hole distance when area_fraction = 1");
    area_fraction_ =
        DeclareNumericParameter("area_fraction", 1.0, "1", 0, 1, "(distance / disc_radius)^2");
    bearing_ = DeclareNumericParameter("bearing", std::numbers::pi / 6, "rad", -kInfinity,
                                       kInfinity, "direction of the hole from the bolt's start");
    DeclareVectorOutputPort("position", 2, &HolePlacement::Calc, DependsOn::NoInputs());
  }

 private:
  void Calc(const Context& context, VectorView y) const {
    const double r = context.get_numeric_parameter_scalar(disc_radius_) *
                     std::sqrt(context.get_numeric_parameter_scalar(area_fraction_));
    const double theta = context.get_numeric_parameter_scalar(bearing_);
    y[0] = r * std::cos(theta);
    y[1] = r * std::sin(theta);
  }
  ParameterIndex disc_radius_, area_fraction_, bearing_;
};

// Bullet's contact law for bolt_insertion_bullet: the analytic diagram's friction (mu 0.2,
// regularised below 1 mm/s); the spring rate per pair of convex pieces as plants/bullet's default
// (1e5 N/m: the flat plate's ~16 touching pieces sink the bolt by ~6 um under 10 N); no damping:
// the pressed bolt has no vertical motion to damp, and with damping the sideways normals where
// the bolt crosses the seams between the plate's pieces add c v (2 N at 4 cm/s) to the force,
// dips the strategy takes for the hole's edge.
CompliantContactParameters BulletContactLaw() {
  CompliantContactParameters law;
  law.stiffness = 1e5;
  law.damping = 0;
  law.friction = 0.2;
  law.slip_speed = 1e-3;
  return law;
}

// Which grasp stiffness the bolt feels, for bolt_compliance_centre (issue 19): the realised one
// (as registered), the realised one with its translation-rotation coupling removed (compliance
// centre at the grasp centre), or the desired one (step 3's centre at the bolt tip).
enum class GraspStiffnessSource { kRealised, kRealisedDecoupled, kDesired };

struct BoltInsertionVariant {
  bool bullet = false;
  /// BoltOnSurfaceOptions::tilt: the bolt tilts under the whole 6 x 6 grasp stiffness, and the
  /// diagram exports "tilt_x", "tilt_y" [rad]. Not with bullet.
  bool tilt = false;
  GraspStiffnessSource stiffness = GraspStiffnessSource::kRealised;  ///< ignored with bullet
};

std::unique_ptr<Diagram> BuildBoltInsertion(const BoltInsertionVariant& variant) {
  const bool bullet = variant.bullet;
  DiagramBuilder b;
  assembly::AssemblyStrategyOptions strategy_options;
  strategy_options.timeout = 38.0;  // the whole disc's square path takes about 23 s
  strategy_options.period = 2e-3;   // 500 Hz supervisor: half the integrator restarts of 1 kHz
  // Bullet: 200 Hz, since every update restarts the integrator (~15 costly evaluations each);
  // a command step is then 0.2 mm of search path, filtered by the compliant grasp.
  if (bullet) strategy_options.period = 5e-3;
  // Bullet: the 1 mm squares reach the default hole after ~28 s; the run stops soon after.
  if (bullet) strategy_options.timeout = 31.0;
  // Bullet: the bolt drops in only within the 0.5 mm clearance of the hole centre (see the top).
  if (bullet) strategy_options.square_spacing = 1e-3;
  auto* strategy = b.AddNamedSystem<assembly::AssemblyStrategy>("strategy", strategy_options);
  auto* stiffness =
      b.AddNamedSystem<StiffnessSubsystem>("stiffness", assembly::ThreeFingerBoltGrasp());
  auto* hole = b.AddNamedSystem<HolePlacement>("hole");
  assembly::BoltOnSurfaceOptions bolt_options;
  bolt_options.grasp_stiffness_input = true;
  bolt_options.hole_position_input = true;
  bolt_options.environment_force_input = bullet;
  // The bolt starts with its keys 1 rad away from the hole's grooves, so that the rotation of
  // step 3 is needed (the paper's groove "do not match" case). With Bullet the key faces the
  // slot at rotation 0, and the plant's groove lock (once in) must agree.
  bolt_options.contact.groove_angle = bullet ? 0.0 : 1.0;
  // Friction regularised below 1 mm/s (the default 0.1 mm/s makes the sliding bolt ten times
  // stiffer for the integrator, which restarts at every 1 ms strategy update, for no visible
  // difference at search speeds of centimetres per second).
  bolt_options.contact.slip_velocity = 1e-3;
  bolt_options.tilt = variant.tilt && !bullet;
  auto* bolt = b.AddNamedSystem<assembly::BoltOnSurface>("bolt", bolt_options);
  auto* split = b.AddNamedSystem<Demux>("split", std::vector<int>{1, 1});

  b.Connect(*strategy, "step", *stiffness, "step");
  // The hand holds the bolt with what its joint stiffnesses realise (eq 11), not with the
  // desired setting: step 2 reaches less contrast between Ox and Oy than asked (K_x 3178 vs
  // 5000 N/m, K_y 1264 vs 500 N/m), and step 3's compliance centre cannot be put at the bolt tip
  // (see StiffnessSubsystem's tests). Not yet with Bullet: its force dips where the bolt crosses
  // the seams between the plate's convex pieces, and with the realised (stiffer) Oy the strategy
  // took such a dip for the hole's edge at 8.6 s, centred on nothing for 20 s and timed out; it
  // keeps the desired stiffness until the edge detection is made robust to seams.
  if (bullet || variant.stiffness == GraspStiffnessSource::kRealised) {
    b.Connect(*stiffness, bullet ? "grasp_stiffness" : "realised_grasp_stiffness", *bolt,
              "grasp_stiffness");
  } else if (variant.stiffness == GraspStiffnessSource::kDesired) {
    b.Connect(*stiffness, "grasp_stiffness", *bolt, "grasp_stiffness");
  } else {
    auto* decoupling = b.AddNamedSystem<StiffnessDecoupling>("decoupling");
    b.Connect(*stiffness, "realised_grasp_stiffness", *decoupling, "u");
    b.Connect(*decoupling, "y", *bolt, "grasp_stiffness");
  }
  b.Connect(*strategy, "position_command", *bolt, "position_command");
  b.Connect(*strategy, "rotation_command", *bolt, "rotation_command");
  b.Connect(*strategy, "force_command", *bolt, "force_command");
  b.Connect(*hole, "position", *bolt, "hole_position");
  b.Connect(*bolt, "force", *strategy, "force");
  b.Connect(*bolt, "depth", *strategy, "depth");
  b.Connect(*bolt, "position", *strategy, "position");
  b.Connect(*bolt, "position", *split, "u");
  if (bullet) {
    // The plant's outputs are state-only, so the contact block's feedthrough closes no loop.
    auto* relative = b.AddNamedSystem<Sum>("relative_position", "+-", 2);
    // The surface is pressed with the strategy's force command: one parameter
    // (strategy.pressing_force) sets F_c for the strategy and for the contact.
    auto* contact = b.AddNamedSystem<BulletBoltContact>(
        "contact", BoltPlateGeometry{}, BoltContactMode::kPressingForceInput, BulletContactLaw());
    b.Connect(*strategy, "force_command", *contact, "pressing_force");
    b.Connect(*bolt, "position", *relative, "u0");
    b.Connect(*hole, "position", *relative, "u1");
    b.Connect(*relative, "y", *contact, "position");
    b.Connect(*bolt, "rotation", *contact, "rotation");
    b.Connect(*bolt, "velocity", *contact, "velocity");
    b.Connect(*contact, "force", *bolt, "environment_force");
    b.Connect(*contact, "wrench", *bolt, "environment_wrench");
  }

  b.ExportOutput(split->get_output_port("y0"), "x");
  b.ExportOutput(split->get_output_port("y1"), "y");
  b.ExportOutput(bolt->get_output_port("force"), "contact_force");
  b.ExportOutput(strategy->get_output_port("step"), "step");
  b.ExportOutput(strategy->get_output_port("status"), "status");
  b.ExportOutput(bolt->get_output_port("depth"), "depth");
  b.ExportOutput(bolt->get_output_port("rotation"), "rotation");
  b.ExportOutput(strategy->get_output_port("force_command"), "force_command");
  if (bolt_options.tilt) {
    auto* tilt = b.AddNamedSystem<Demux>("split_tilt", std::vector<int>{1, 1});
    b.Connect(*bolt, "tilt", *tilt, "u");
    b.ExportOutput(tilt->get_output_port("y0"), "tilt_x");
    b.ExportOutput(tilt->get_output_port("y1"), "tilt_y");
  }
  return b.Build(bullet ? "bolt_insertion_bullet" : "bolt_insertion");
}

std::vector<KeyFigure> InsertionKeyFigures(const SignalLog& log, const std::string& bound_note) {
  const std::vector<double> status = log.Column("status"), force = log.Column("contact_force");
  const std::vector<double> command = log.Column("force_command");
  double t_done = NAN, peak = 0, fc = 0;
  for (int r = 0; r < log.rows(); ++r) {
    if (std::isnan(t_done) && status[r] == 3) t_done = log.times[r];
    peak = std::max(peak, force[r]);
    fc = std::max(fc, command[r]);
  }
  const bool success = !std::isnan(t_done);
  std::vector<KeyFigure> figures;
  figures.push_back({"time to insertion", success ? t_done : -1, "s", "",
                     success ? "status done (step 4) first logged" : "not inserted (-1)"});
  figures.push_back(
      {"success", success ? 1.0 : 0.0, "1", "", "1: required depth reached",
       "Fig 6: the strategy finds the hole at polar (2 cm, pi/6) and inserts the bolt",
       Verdict(success)});
  figures.push_back(
      {"peak contact force", peak, "N", "", "F_c = " + std::to_string(fc) + " N; " + bound_note});
  return figures;
}

DiagramEntry BoltInsertionEntry(bool bullet) {
  DiagramEntry e;
  e.name = bullet ? "bolt_insertion_bullet" : "bolt_insertion";
  e.description =
      bullet ? "paper 000 Fig 6 with the environment force from Bullet (keyed bolt against the "
               "holed plate, GJK/EPA): the search finds and enters the hole at polar (2 cm, pi/6)"
             : "paper 000 Fig 6: strategy, stiffness subsystem and compliant grooved bolt find and "
               "enter a hole at polar (2 cm, pi/6)";
  e.duration = bullet ? 32.0 : 40.0;
  // Done or failed: nothing changes after that but the log's length.
  e.stop = {"status", static_cast<double>(assembly::StrategyStatus::kDone),
            "the strategy is done or has failed (status >= 3)"};
  e.log_period = 5e-3;
  e.simulator.integrator = "cvode-bdf";
  // Bullet: each evaluation is a height solve of a few contact queries (~100 us), so looser
  // tolerances (0.1 um on positions of centimetres; the clearance is 0.5 mm).
  e.simulator.rtol = bullet ? 1e-4 : 1e-6;
  e.simulator.atol = bullet ? 1e-7 : 1e-9;
  e.build = [bullet] {
    return BuildBoltInsertion({bullet, false, GraspStiffnessSource::kRealised});
  };
  e.units = {{"x", "m"},      {"y", "m"},     {"contact_force", "N"}, {"step", "1"},
             {"status", "1"}, {"depth", "m"}, {"rotation", "rad"},    {"force_command", "N"}};
  e.paper = "000";
  e.figures = {
      {"bolt_trajectory", "Fig 6: bolt position x, y against time", {"x", "y"}, "m"},
      {"contact_force",
       "Fig 6: contact force against time",
       {"contact_force", "force_command"},
       "N"},
  };
  const std::string bound_note =
      bullet ? "the pressed bolt carries F_c (sideways normals on an edge add their damping)"
             : "eq 20 never exceeds F_c (the groove raises it back to F_c)";
  e.key_figures = [bound_note](const SignalLog& log) {
    return InsertionKeyFigures(log, bound_note);
  };
  return e;
}

// Holes spread uniformly over a disc by a golden-angle spiral: hole i of n at r = radius
// sqrt((i + 1/2) / n), bearing i * 2.39996 rad -- deterministic and evenly covering, where random
// draws would need many more runs for the same coverage.
struct SpiralPoint {
  double area_fraction;  ///< (i + 1/2) / n: r = radius sqrt(area_fraction)
  double radius;         ///< [m]
  double bearing;        ///< [rad], in [0, 2 pi)
};
SpiralPoint SpiralHolePosition(int i, int n, double disc_radius) {
  const double golden_angle = std::numbers::pi * (3 - std::sqrt(5.0));
  const double fraction = (i + 0.5) / n;
  return {fraction, disc_radius * std::sqrt(fraction),
          std::fmod(i * golden_angle, 2 * std::numbers::pi)};
}

std::vector<ParameterAssignment> SpiralHole(int i, int n, double radius) {
  const SpiralPoint p = SpiralHolePosition(i, n, radius);
  return {{"hole.disc_radius", Matrix::Constant(1, 1, radius)},
          {"hole.area_fraction", Matrix::Constant(1, 1, p.area_fraction)},
          {"hole.bearing", Matrix::Constant(1, 1, p.bearing)}};
}

// Runs `n` requests on the machine's cores (`setup(i)` gives run i's parameters) and returns each
// run's time to insertion (step 4), NaN where the bolt was not inserted.
std::vector<double> InsertionTimes(
    const PreparedDiagram& prepared, int n, double t_final,
    const std::function<std::vector<ParameterAssignment>(int)>& setup) {
  std::vector<double> times(static_cast<std::size_t>(n), NAN);
  std::atomic<int> next{0};
  auto work = [&] {
    for (int i = next++; i < n; i = next++) {
      RunRequest request = prepared.DefaultRequest();
      request.t_final = t_final;
      request.parameters = setup(i);
      const RunResult result = prepared.Run(request);
      if (!result.ok) continue;
      const std::vector<double> step = result.log.Column("step");
      for (int r = 0; r < result.log.rows(); ++r)
        if (step[r] > 3.5) {
          times[static_cast<std::size_t>(i)] = result.log.times[r];
          break;
        }
    }
  };
  const unsigned workers = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return times;
}

int CountInserted(const std::vector<double>& times) {
  return static_cast<int>(
      std::count_if(times.begin(), times.end(), [](double t) { return !std::isnan(t); }));
}

// The Monte Carlo of the issue as a study the report can show: for each e_max, 500 holes on the
// spiral over the disc of radius e_max. Each run stops when the strategy is done (the entry's
// stop condition); the runs are shared by the machine's cores. The random 500-run batches are
// examples/batch/bolt_insertion_emax_*.yaml (handsim batch).
StudyEntry MonteCarloStudy() {
  StudyEntry study;
  study.name = "bolt_insertion_monte_carlo";
  study.paper = "000";
  study.description =
      "bolt_insertion for 500 hole positions spread uniformly over the disc of radius e_max, for "
      "e_max = 10, 25 and 40 mm: success rate and time to insertion (the strategy's timeout grows "
      "with the search path)";
  study.run = [] {
    constexpr int kHoles = 500;
    const PreparedDiagram prepared(BoltInsertionEntry(false));
    std::vector<KeyFigure> k;
    for (const auto& [e_max, timeout] : {std::pair{0.010, 12.0}, {0.025, 38.0}, {0.040, 60.0}}) {
      const std::vector<double> times =
          InsertionTimes(prepared, kHoles, timeout + 2, [e_max = e_max, timeout = timeout](int i) {
            std::vector<ParameterAssignment> set = SpiralHole(i, kHoles, e_max);
            set.push_back({"strategy.e_max", Matrix::Constant(1, 1, e_max)});
            set.push_back({"strategy.timeout", Matrix::Constant(1, 1, timeout)});
            return set;
          });
      const int inserted = CountInserted(times);
      double total_time = 0, worst_time = 0;
      for (double t : times)
        if (!std::isnan(t)) {
          total_time += t;
          worst_time = std::max(worst_time, t);
        }
      const std::string label =
          "e_max " + std::to_string(static_cast<int>(e_max * 1e3 + 0.5)) + " mm";
      k.push_back({label + ": success rate", static_cast<double>(inserted) / kHoles, "1", "",
                   std::to_string(inserted) + " of " + std::to_string(kHoles) + " holes",
                   "Section 3: the concentric-square search finds a hole anywhere within e_max (" +
                       label + ")",
                   Verdict(inserted == kHoles)});
      k.push_back({label + ": mean time to insertion", inserted ? total_time / inserted : -1, "s",
                   "", "slowest " + FormatNumber(worst_time) + " s"});
    }
    return k;
  };
  return study;
}

// Issue 19: the Monte Carlo above inserts (almost) every hole by construction -- the squares'
// 4 mm spacing is below twice the detection radius, every hole lies inside the searched disc and
// the sensors are exact. This study adds the cases where the strategy can fail, each on 100
// spiral holes with the registered e_max of 25 mm: holes beyond the searched area (a disc of
// 1.5 e_max), a smaller hole, noise on the force the strategy samples (F_c = 10 N: the edge is
// detected below 9.5 N, 0.5 N down) and noise on the sampled bolt position (it steers the
// centring). The noise draws differ per hole (the seed is the hole's index).
StudyEntry FailureModesStudy() {
  StudyEntry study;
  study.name = "bolt_insertion_failure_modes";
  study.paper = "000";
  study.description =
      "bolt_insertion where it can fail: 100 holes each, as registered, beyond the searched disc, "
      "a smaller hole, force sensor noise and position sensor noise; success rates";
  study.run = [] {
    constexpr int kHoles = 100;
    constexpr double kEmax = 0.025, kTimeout = 38.0;
    const PreparedDiagram prepared(BoltInsertionEntry(false));
    struct Case {
      std::string label, note;
      double disc_radius;
      std::vector<ParameterAssignment> extra;
    };
    auto one = [](const char* path, double v) {
      return ParameterAssignment{path, Matrix::Constant(1, 1, v)};
    };
    const std::vector<Case> cases = {
        {"as registered", "holes within e_max = 25 mm, exact sensors", kEmax, {}},
        {"holes out to 1.5 e_max", "", 1.5 * kEmax, {}},
        {"hole radius 2 mm",
         "a = 2 mm instead of 5 mm: the force dip is narrower than the "
         "squares' 4 mm spacing",
         kEmax,
         {one("bolt.hole_radius", 0.002)}},
        {"force noise 0.05 N",
         "sigma per 2 ms sample; the edge is 0.5 N (10 sigma) down",
         kEmax,
         {one("strategy.force_noise_std", 0.05)}},
        {"force noise 0.25 N",
         "sigma per 2 ms sample; the edge is 0.5 N (2 sigma) down",
         kEmax,
         {one("strategy.force_noise_std", 0.25)}},
        {"force noise 0.5 N",
         "sigma per 2 ms sample (1 sigma of the edge)",
         kEmax,
         {one("strategy.force_noise_std", 0.5)}},
        {"position noise 0.02 mm",
         "sigma per axis per sample; settled means within 0.05 mm of the command and moving "
         "less than 5 um per sample (settle_tolerance / settle_time x period)",
         kEmax,
         {one("strategy.position_noise_std", 2e-5)}},
        {"position noise 0.2 mm",
         "sigma per axis per sample, 4x the 0.05 mm settle tolerance",
         kEmax,
         {one("strategy.position_noise_std", 2e-4)}},
    };
    std::vector<KeyFigure> k;
    for (const Case& c : cases) {
      const std::vector<double> times = InsertionTimes(prepared, kHoles, kTimeout + 2, [&](int i) {
        std::vector<ParameterAssignment> set = SpiralHole(i, kHoles, c.disc_radius);
        set.insert(set.end(), c.extra.begin(), c.extra.end());
        set.push_back({"strategy.noise_seed", Matrix::Constant(1, 1, i)});
        return set;
      });
      const int inserted = CountInserted(times);
      std::string note = c.note;
      if (c.disc_radius > kEmax) {
        // Spiral holes within the searched disc, and within the outermost square (half-side
        // e_max), which reaches beyond the disc at its corners.
        int in_disc = 0, in_square = 0;
        for (int i = 0; i < kHoles; ++i) {
          const SpiralPoint p = SpiralHolePosition(i, kHoles, c.disc_radius);
          if (p.radius <= kEmax) ++in_disc;
          if (std::abs(p.radius * std::cos(p.bearing)) <= kEmax &&
              std::abs(p.radius * std::sin(p.bearing)) <= kEmax)
            ++in_square;
        }
        note = std::to_string(in_disc) + " lie within e_max, " + std::to_string(in_square) +
               " within the outermost square (half-side e_max)";
      }
      k.push_back({c.label + ": success rate", static_cast<double>(inserted) / kHoles, "1", "",
                   std::to_string(inserted) + " of " + std::to_string(kHoles) + " holes; " + note});
    }
    return k;
  };
  return study;
}

// Issue 19: the tilting bolt (BoltOnSurfaceOptions::tilt) in bolt_insertion, with the grasp
// stiffness's compliance centre at the grasp centre (the realised K without its
// translation-rotation coupling, StiffnessDecoupling), where the hand realises it (16 mm along
// the axis in step 3, StiffnessSubsystem's realised_grasp_stiffness, as registered) and at the
// bolt tip (40 mm: the desired stiffness, which also differs in steps 1 and 2). One run each at
// the default hole and at a near one (3 mm at 2 rad, as in bolt_insertion's test), and the
// success rate over 20 spiral holes on the 20 mm disc; nothing tuned. Removing the coupling keeps
// K's diagonal, so it also changes the stiffness about the compliance centre: the "tilt per tip
// force" figure says what each K does statically.
StudyEntry ComplianceCentreStudy() {
  StudyEntry study;
  study.name = "bolt_compliance_centre";
  study.paper = "000";
  study.description =
      "bolt_insertion with the tilting bolt (tip 40 mm below the grasp centre, the whole 6 x 6 "
      "grasp stiffness acting) and the compliance centre at the grasp (coupling removed), at the "
      "realised 16 mm and at the tip (desired stiffness): time to insertion, success, peak tilt";
  study.run = [] {
    struct Case {
      std::string label, note;
      GraspStiffnessSource source;
    };
    const std::vector<Case> cases = {
        {"centre at the grasp", "realised K, translation-rotation coupling removed",
         GraspStiffnessSource::kRealisedDecoupled},
        {"centre at 16 mm", "realised K (eq 11), as the registered bolt_insertion",
         GraspStiffnessSource::kRealised},
        {"centre at the tip", "desired K (step 3's centre at 40 mm; steps 1-2 as desired too)",
         GraspStiffnessSource::kDesired},
    };
    struct Hole {
      std::string label;
      double distance, bearing;  ///< [m], [rad] from the bolt's start
    };
    const std::vector<Hole> holes = {{"hole at (20 mm, pi/6)", 0.02, std::numbers::pi / 6},
                                     {"hole at (3 mm, 2 rad)", 0.003, 2.0}};
    std::vector<KeyFigure> k;
    const StiffnessSubsystem stiffness(assembly::ThreeFingerBoltGrasp());
    for (const Case& c : cases) {
      DiagramEntry entry = BoltInsertionEntry(false);
      entry.build = [source = c.source] { return BuildBoltInsertion({false, true, source}); };
      entry.units["tilt_x"] = "rad";
      entry.units["tilt_y"] = "rad";
      const PreparedDiagram prepared(entry);
      stiffness::Matrix6d k3 = stiffness.solution(3).grasp_stiffness;
      if (c.source == GraspStiffnessSource::kDesired) k3 = stiffness.desired_grasp_stiffness(3);
      if (c.source == GraspStiffnessSource::kRealisedDecoupled) {
        k3.topRightCorner<3, 3>().setZero();
        k3.bottomLeftCorner<3, 3>().setZero();
      }
      for (const Hole& h : holes) {
        const std::string label = c.label + ", " + h.label;
        RunRequest request = prepared.DefaultRequest();
        request.parameters = {
            {"hole.area_fraction", Matrix::Constant(1, 1, std::pow(h.distance / 0.02, 2))},
            {"hole.bearing", Matrix::Constant(1, 1, h.bearing)}};
        const RunResult result = prepared.Run(request);
        if (!result.ok) {
          k.push_back({label + ": run failed", 0, "1", "", result.error});
          continue;
        }
        const std::vector<double> status = result.log.Column("status");
        const std::vector<double> step = result.log.Column("step");
        const std::vector<double> tx = result.log.Column("tilt_x");
        const std::vector<double> ty = result.log.Column("tilt_y");
        double t_done = NAN, peak = 0, peak_step3 = 0;
        for (int r = 0; r < result.log.rows(); ++r) {
          if (std::isnan(t_done) && status[r] == 3) t_done = result.log.times[r];
          const double tilt = std::hypot(tx[r], ty[r]);
          peak = std::max(peak, tilt);
          if (step[r] > 2.5 && step[r] < 3.5) peak_step3 = std::max(peak_step3, tilt);
        }
        const bool success = !std::isnan(t_done);
        const double final_status = status.empty() ? -1 : status.back();
        k.push_back(
            {label + ": time to insertion", success ? t_done : -1, "s", "",
             c.note + "; " +
                 (success ? std::string("status done first logged")
                          : "not inserted (-1), final status " + FormatNumber(final_status) +
                                " at " + FormatNumber(result.log.times.back()) + " s")});
        k.push_back({label + ": success", success ? 1.0 : 0.0, "1", "", "1: required depth"});
        k.push_back({label + ": peak tilt", peak, "rad", "", "max |theta| over the run"});
        k.push_back(
            {label + ": peak tilt in step 3", peak_step3, "rad", "",
             "step 3's compliance centre " +
                 FormatNumber(std::round(1e4 * stiffness::ComplianceCentreHeight(k3)) / 10 + 0.0) +
                 " mm"});
      }
      // Robustness: the same K over 20 spiral holes on the registered 20 mm disc (one run at a
      // given hole can tip either way: see the study's notes).
      constexpr int kSpiralHoles = 20;
      const std::vector<double> times = InsertionTimes(
          prepared, kSpiralHoles, 40.0, [](int i) { return SpiralHole(i, kSpiralHoles, 0.02); });
      const int inserted = CountInserted(times);
      double total_time = 0;
      for (double t : times)
        if (!std::isnan(t)) total_time += t;
      // The claim is the registered hand's (realised K): Fig 6's insertion, once the bolt can
      // tilt, over every hole of the disc as the Monte Carlo study asks of the untilting bolt.
      const bool registered = c.source == GraspStiffnessSource::kRealised;
      k.push_back({c.label + ": success rate over 20 holes",
                   static_cast<double>(inserted) / kSpiralHoles, "1", "",
                   std::to_string(inserted) + " of " + std::to_string(kSpiralHoles) +
                       " spiral holes within 20 mm",
                   registered ? "Fig 6 with the bolt free to tilt: the hand's realised stiffness "
                                "inserts it (every hole within 20 mm)"
                              : "",
                   registered ? Verdict(inserted == kSpiralHoles) : ClaimVerdict::kNone});
      k.push_back({c.label + ": mean time to insertion over 20 holes",
                   inserted ? total_time / inserted : -1, "s", "", "of the inserted ones"});
      // The static tilt about y per newton along x at the tip (0, 0, L): (K^-1 (1, 0, 0, 0, L,
      // 0))_ry = C(ry,x) + L C(ry,ry) = C(ry,ry) (L - z_c) -- what step 3's K lets a tip force do.
      const double l = 0.04;  // BoltOnSurface's default tip_offset
      const stiffness::Matrix6d compliance = k3.inverse();
      k.push_back({c.label + ": step 3 tilt per tip force", compliance(4, 0) + l * compliance(4, 4),
                   "rad/N", "", "static, small angles, from step 3's K with the tip 40 mm below"});
    }
    return k;
  };
  return study;
}

}  // namespace

void RegisterBoltInsertionDiagrams(DiagramRegistry* registry) {
  registry->Add(BoltInsertionEntry(false));
  registry->Add(BoltInsertionEntry(true));
  registry->AddStudy(MonteCarloStudy());
  registry->AddStudy(FailureModesStudy());
  registry->AddStudy(ComplianceCentreStudy());
}

HANDSIM_REGISTER_DIAGRAMS(RegisterBoltInsertionDiagrams);

}  // namespace handsim
