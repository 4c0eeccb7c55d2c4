// AssemblyStrategy against hand-computed truths: the concentric-square path's corners, the force
// command bounded by F_c, the hole found and the bolt centred on a synthetic force field with a
// known hole centre, the task done at the required depth, and failure after the timeout.
#include "blocks/assembly/assembly_strategy.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/assembly/environment_contact_force.h"
#include "blocks/sources/signal_generator.h"
#include "framework/simulator.h"

using namespace handsim;
using namespace handsim::assembly;

namespace {

constexpr int kStepOut = 0, kPositionOut = 1, kRotationOut = 2, kForceOut = 3, kStatusOut = 4;

double Out(const Simulator& sim, const AssemblyStrategy& s, int port, int i = 0) {
  return s.get_output_port(port).Eval(sim.get_context())[i];
}

void FixInputs(Simulator* sim, double force, double depth, const Eigen::Vector2d& position) {
  Context& c = sim->get_mutable_context();
  c.FixInputPort(0, Vector::Constant(1, force));
  c.FixInputPort(1, Vector::Constant(1, depth));
  c.FixInputPort(2, Vector(position));
}

}  // namespace

TEST_CASE("the search path visits the corners of concentric squares computed by hand") {
  // Spacing 1, e_max 2: squares of half-side 1 and 2, each entered from the +x axis.
  struct Corner {
    double s, x, y;
    int step;
  };
  // At a corner the step is that of the edge starting there; the path ends at (2, 0), s = 26.
  const Corner corners[] = {{0, 0, 0, 2},   {1, 1, 0, 1},   {2, 1, 1, 2},    {4, -1, 1, 1},
                            {6, -1, -1, 2}, {8, 1, -1, 1},  {9, 1, 0, 2},    {10, 2, 0, 1},
                            {12, 2, 2, 2},  {16, -2, 2, 1}, {20, -2, -2, 2}, {24, 2, -2, 1},
                            {26, 2, 0, 1}};
  for (const Corner& c : corners) {
    INFO("s = " << c.s);
    const SearchPathSample p = SearchPathPoint(c.s, 1.0, 2.0);
    CHECK(p.point.x() == Approx(c.x).margin(1e-12));
    CHECK(p.point.y() == Approx(c.y).margin(1e-12));
    CHECK(p.step == c.step);
    CHECK_FALSE(p.finished);
  }
  // Mid-edges: moving +y on the first square's right edge (step 1), -x on its top (step 2).
  CHECK(SearchPathPoint(1.5, 1, 2).step == 1);
  CHECK(SearchPathPoint(1.5, 1, 2).direction == Eigen::Vector2d(0, 1));
  CHECK(SearchPathPoint(3, 1, 2).step == 2);
  CHECK(SearchPathPoint(3, 1, 2).direction == Eigen::Vector2d(-1, 0));
  CHECK(SearchPathLength(1, 2) == Approx(26));  // (1 + 8) + (1 + 16)
  CHECK(SearchPathPoint(26.5, 1, 2).finished);
}

TEST_CASE("the block commands the square path at the search speed and never more than F_c") {
  AssemblyStrategyOptions o;
  o.period = 1e-3;
  o.search_speed = 0.01;  // 1e-5 m per period
  o.square_spacing = 0.002;
  o.e_max = 0.004;
  o.pressing_force = 7.0;
  AssemblyStrategy strategy(o);
  Simulator sim(strategy);
  FixInputs(&sim, 7.0, 0, Eigen::Vector2d::Zero());  // flat surface everywhere
  // After AdvanceTo(k T), k updates have run: the command is the path at s = k v T.
  // Corners of the first square (half-side 2 mm): (2, 0) at s = 2 mm, (2, 2) at 4, (-2, 2) at 8.
  const double times[] = {0.2, 0.4, 0.8, 1.2, 1.6, 1.8, 2.0};
  const double xs[] = {0.002, 0.002, -0.002, -0.002, 0.002, 0.002, 0.004};
  const double ys[] = {0, 0.002, 0.002, -0.002, -0.002, 0, 0};
  double max_force = 0;
  double t = 0;
  for (int i = 0; i < 7; ++i) {
    while (t < times[i] - 1e-9) {
      t += 0.01;
      sim.AdvanceTo(t);
      max_force = std::max(max_force, Out(sim, strategy, kForceOut));
    }
    INFO("t = " << times[i]);
    CHECK(Out(sim, strategy, kPositionOut, 0) == Approx(xs[i]).margin(1e-9));
    CHECK(Out(sim, strategy, kPositionOut, 1) == Approx(ys[i]).margin(1e-9));
    CHECK(Out(sim, strategy, kStatusOut) == static_cast<double>(StrategyStatus::kSearching));
  }
  CHECK(max_force == 7.0);
  // Lowering F_c in the context lowers the command at once.
  sim.get_mutable_context().SetNumericParameter(ParameterIndex{0}, 3.0);
  CHECK(Out(sim, strategy, kForceOut) <= 3.0);
}

TEST_CASE("force noise on the samples makes a flat surface look like the hole's edge at once") {
  // A flat surface pressed with F_c everywhere: without noise the search never detects an edge;
  // with sigma = 1 N the reading at sample k is F_c + sigma N(seed, 3k) (the documented draw),
  // and the first k where it falls below 0.95 F_c starts the centring.
  AssemblyStrategyOptions o;
  o.period = 1e-3;
  o.pressing_force = 7.0;
  o.force_noise_std = 1.0;
  o.noise_seed = 5;
  int first = -1;
  for (int k = 0; k < 1000 && first < 0; ++k)
    if (7.0 + SignalGenerator::StandardNormalSample(5, 3 * k) < 0.95 * 7.0) first = k;
  REQUIRE(first > 0);  // not at the first sample, so that the test sees the switch
  AssemblyStrategy strategy(o);
  Simulator sim(strategy);
  FixInputs(&sim, 7.0, 0, Eigen::Vector2d::Zero());
  sim.AdvanceTo(first * o.period);  // the samples 0 .. first - 1
  CHECK(Out(sim, strategy, kStatusOut) == static_cast<double>(StrategyStatus::kSearching));
  sim.AdvanceTo((first + 1) * o.period);
  CHECK(Out(sim, strategy, kStatusOut) == static_cast<double>(StrategyStatus::kCentring));
  // The same with sigma = 0: still searching long after.
  o.force_noise_std = 0;
  AssemblyStrategy quiet(o);
  Simulator quiet_sim(quiet);
  FixInputs(&quiet_sim, 7.0, 0, Eigen::Vector2d::Zero());
  quiet_sim.AdvanceTo(0.5);
  CHECK(Out(quiet_sim, quiet, kStatusOut) == static_cast<double>(StrategyStatus::kSearching));
}

TEST_CASE("on a synthetic hole the strategy centres, penetrates with rotation and is done") {
  // A rigid hand (the bolt is where it is commanded), the force of eq 20 around a hole at
  // (5.3, 2.1) mm of radius a = 3 mm, and a groove that lets the bolt in only once the rotation
  // command passes 1 rad while within 0.3 mm of the centre; then depth grows at 0.05 m/s.
  AssemblyStrategyOptions o;
  o.pressing_force = 10;
  o.e_max = 0.008;
  o.square_spacing = 0.003;
  o.search_speed = 0.05;
  o.centring_speed = 0.01;
  o.required_depth = 0.004;
  o.engaged_depth = 5e-4;
  o.rotation_speed = 4;
  AssemblyStrategy strategy(o);
  Simulator sim(strategy);
  const Eigen::Vector2d hole(0.0053, 0.0021);
  const double a = 0.003, fc = 10, T = o.period;
  double depth = 0, max_force = 0;
  int last_status = 0;
  bool saw_centring = false, saw_penetrating = false;
  Eigen::Vector2d detected_at(NAN, NAN);
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d cmd(Out(sim, strategy, kPositionOut, 0),
                              Out(sim, strategy, kPositionOut, 1));
    const double f_cmd = Out(sim, strategy, kForceOut);
    max_force = std::max(max_force, f_cmd);
    const double r = (cmd - hole).norm();
    const int status = static_cast<int>(Out(sim, strategy, kStatusOut));
    if (status == 1 && !saw_centring) detected_at = cmd;
    saw_centring |= status == 1;
    saw_penetrating |= status == 2;
    if (status == 2 && r < 3e-4 && Out(sim, strategy, kRotationOut) >= 1.0) depth += 0.05 * T;
    last_status = status;
    if (status >= 3) break;
    FixInputs(&sim, EdgeContactForce(f_cmd, a, r), depth, cmd);
    sim.AdvanceTo((k + 1) * T);
  }
  CHECK(saw_centring);
  CHECK(saw_penetrating);
  REQUIRE(last_status == static_cast<int>(StrategyStatus::kDone));
  CHECK(Out(sim, strategy, kStepOut) == 4);
  CHECK(Out(sim, strategy, kForceOut) == 0);
  CHECK(max_force <= fc);
  CHECK(depth >= o.required_depth);
  // Detected on the first force sample below 0.95 F_c: within one search step (50 um) outside
  // r_detect = a (1 - sqrt(1 - 0.95^2)), where F_z(r) = 0.95 F_c.
  const double r_detect = a * (1 - std::sqrt(1 - 0.95 * 0.95));
  CHECK((detected_at - hole).norm() <= r_detect + 1e-12);
  CHECK((detected_at - hole).norm() >= r_detect - 5e-5 - 1e-12);
  // Two line minimisations of a radial force field end at its centre (to the centring steps).
  const Eigen::Vector2d final_cmd(Out(sim, strategy, kPositionOut, 0),
                                  Out(sim, strategy, kPositionOut, 1));
  CHECK((final_cmd - hole).norm() < 1e-4);
  // The rotation stopped once engaged: just past 1 rad, by at most the time to 0.5 mm depth.
  CHECK(Out(sim, strategy, kRotationOut) >= 1.0);
  CHECK(Out(sim, strategy, kRotationOut) <= 1.0 + o.rotation_speed * (5e-4 / 0.05 + 2 * T));
}

TEST_CASE(
    "the strategy fails after the timeout, or at the end of the path, and then stops pressing") {
  AssemblyStrategyOptions o;
  o.timeout = 0.05;
  o.e_max = 1.0;
  AssemblyStrategy strategy(o);
  Simulator sim(strategy);
  FixInputs(&sim, o.pressing_force, 0, Eigen::Vector2d::Zero());
  sim.AdvanceTo(0.049);
  CHECK(Out(sim, strategy, kStatusOut) == 0);
  sim.AdvanceTo(0.052);
  CHECK(Out(sim, strategy, kStatusOut) == static_cast<double>(StrategyStatus::kFailed));
  CHECK(Out(sim, strategy, kForceOut) == 0);

  AssemblyStrategyOptions small;
  small.e_max = 1e-3;
  small.square_spacing = 1e-3;
  small.search_speed = 0.1;  // one square: 1 + 8 = 9 mm of path, ends after 0.09 s
  AssemblyStrategy short_path(small);
  Simulator sim2(short_path);
  FixInputs(&sim2, small.pressing_force, 0, Eigen::Vector2d::Zero());
  sim2.AdvanceTo(0.089);
  CHECK(Out(sim2, short_path, kStatusOut) == 0);
  sim2.AdvanceTo(0.093);
  CHECK(Out(sim2, short_path, kStatusOut) == static_cast<double>(StrategyStatus::kFailed));
}

TEST_CASE("an assembly strategy option out of range is refused with its name") {
  AssemblyStrategyOptions o;
  o.detection_ratio = 1.5;
  CHECK_THROWS_WITH(AssemblyStrategy(o), Catch::Contains("detection_ratio"));
  o = {};
  o.square_spacing = 0;
  CHECK_THROWS_WITH(AssemblyStrategy(o), Catch::Contains("square_spacing"));
}

TEST_CASE("AssemblyStrategy refuses an option outside its range, naming it, its value and range") {
  AssemblyStrategyOptions o;
  o.square_spacing = -1e-7;
  CHECK_THROWS_WITH(AssemblyStrategy(o),
                    Catch::Contains("AssemblyStrategy") &&
                        Catch::Contains("option square_spacing = -1e-07 is outside its range "
                                        "(0, inf)"));
  o = {};
  o.detection_ratio = 1.5;
  CHECK_THROWS_WITH(AssemblyStrategy(o),
                    Catch::Contains("option detection_ratio = 1.5 is outside its range (0, 1]"));
}
