// The bolt_insertion diagram (paper 000, Fig 6): the strategy finds and enters the hole at the
// default polar (2 cm, pi/6) and at other positions within e_max, before a time limit given by
// the search path's length, and the contact force never exceeds F_c (eq 20 is bounded by F_c).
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

Outcome Run(const PreparedDiagram& prepared, double area_fraction, double bearing, double t_final) {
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
