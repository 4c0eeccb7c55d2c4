// The bolt_insertion diagram (paper 000, Fig 6): the strategy finds and enters the hole at the
// default polar (2 cm, pi/6) and at other positions within e_max, before a time limit given by
// the search path's length, and the contact force never exceeds F_c (eq 20 is bounded by F_c).
// bolt_insertion_bullet (Bullet contact): the force on the flat plate is F_c while the search
// moves, and a hole the search path crosses early is entered (the default hole takes ~30 s of
// simulated search, too long for a test: it is left to the registered diagram's run).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/assembly/assembly_strategy.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"

using namespace handsim;

namespace {

struct Outcome {
  bool inserted = false;
  double t_done = NAN, peak_force = 0, final_depth = 0;
};

Outcome Run(const PreparedDiagram& prepared, double area_fraction, double bearing, double t_final,
            RunResult* full = nullptr) {
  RunRequest request = prepared.DefaultRequest();
  request.t_final = t_final;
  request.parameters.push_back({"hole.area_fraction", Matrix::Constant(1, 1, area_fraction)});
  request.parameters.push_back({"hole.bearing", Matrix::Constant(1, 1, bearing)});
  const RunResult result = prepared.Run(request);
  INFO(result.error);
  REQUIRE(result.ok);
  Outcome out;
  const std::vector<double> status = result.log.Column("status");
  const std::vector<double> force = result.log.Column("contact_force");
  const std::vector<double> depth = result.log.Column("depth");
  for (int r = 0; r < result.log.rows(); ++r) {
    if (!out.inserted && status[r] == 3) {
      out.inserted = true;
      out.t_done = result.log.times[r];
    }
    out.peak_force = std::max(out.peak_force, force[r]);
  }
  out.final_depth = depth.back();
  if (full) *full = result;
  return out;
}

}  // namespace

TEST_CASE("bolt_insertion inserts the bolt for the default hole and others within e_max") {
  const DiagramEntry& entry = BuiltinDiagrams().Find("bolt_insertion");
  CHECK(entry.paper == "000");
  const PreparedDiagram prepared(entry);
  const assembly::AssemblyStrategyOptions defaults;
  const double fc = defaults.pressing_force;
  struct Hole {
    double distance, bearing;
  };
  // The default (2 cm, pi/6) and a few others, near and far, on and off the axes.
  const Hole holes[] = {{0.02, M_PI / 6}, {0.003, 2.0}, {0.009, -2.5}, {0.014, M_PI / 2}};
  for (const Hole& h : holes) {
    INFO("hole at " << h.distance << " m, " << h.bearing << " rad");
    // Time limit: the search path through the square just outside the hole (half-side >= the
    // hole's larger coordinate), at the search speed, plus 2 s for centring and penetration.
    const double spacing = defaults.square_spacing;
    const double larger = std::max(std::abs(std::cos(h.bearing)), std::abs(std::sin(h.bearing)));
    const int squares = static_cast<int>(std::ceil(h.distance * larger / spacing));
    const double limit =
        (squares * spacing + 8 * spacing * squares * (squares + 1) / 2.0) / defaults.search_speed +
        2.0;
    const double fraction = std::pow(h.distance / 0.02, 2);  // disc_radius 0.02 m by default
    const Outcome out = Run(prepared, fraction, h.bearing, limit);
    CHECK(out.inserted);
    CHECK(out.t_done <= limit);
    CHECK(out.final_depth >= defaults.required_depth);
    CHECK(out.peak_force <= fc * (1 + 1e-9));
  }
}

TEST_CASE("bolt_insertion_bullet presses with F_c on the plate and enters a hole on its path") {
  const DiagramEntry& entry = BuiltinDiagrams().Find("bolt_insertion_bullet");
  CHECK(entry.paper == "000");
  const PreparedDiagram prepared(entry);  // builds: no algebraic loop through the contact block
  const assembly::AssemblyStrategyOptions defaults;
  const double fc = defaults.pressing_force;
  SECTION("the default hole: 0.3 s of search on the flat plate, the force F_c, the bolt moving") {
    RunResult result;
    const Outcome out = Run(prepared, 1.0, M_PI / 6, 0.3, &result);
    CHECK_FALSE(out.inserted);
    const std::vector<double> force = result.log.Column("contact_force");
    const std::vector<double> x = result.log.Column("x"), y = result.log.Column("y");
    const std::vector<double> status = result.log.Column("status");
    // The rigid bolt pressed on the flat plate carries F_c (the height solve's tolerance 1e-10
    // relative, the force's jumps at the pieces' seams 0.4 % at most).
    CHECK(force.front() == Approx(fc).epsilon(1e-9));
    double travelled = 0;
    for (int r = 0; r < result.log.rows(); ++r) {
      CHECK(force[r] == Approx(fc).epsilon(5e-3));
      CHECK(status[r] == 0);  // still searching: no false hole
      travelled = std::max(travelled, std::hypot(x[r], y[r]));
    }
    // 0.3 s at 4 cm/s is 12 mm of path: past the first 1 mm square (9 mm) into the second.
    CHECK(travelled > 1e-3);
  }
  SECTION("a hole 1 mm along +x, on the path's first leg: inserted within a second") {
    // The path runs from the start to (1 mm, 0) (25 ms), through the hole centre; the bolt drops
    // through the 0.5 mm clearance, then goes to the required 5 mm at F_c / 200 N*s/m = 5 cm/s
    // (0.1 s), plus the strategy's steps: a limit of 1 s.
    const double distance = 1e-3, limit = 1.0;
    const Outcome out = Run(prepared, std::pow(distance / 0.02, 2), 0.0, limit);
    CHECK(out.inserted);
    CHECK(out.t_done <= limit);
    CHECK(out.final_depth >= defaults.required_depth);
    CHECK(out.peak_force <= fc * (1 + 5e-3));
  }
}
