// paper 004 Fig 2-3 (diagrams/paper004/teaching_fig2): the LWR whose impedance stiffness the
// perturbation interface adapts while the simulated teacher wiggles it at 3 -> 12 -> 6 -> 1 Hz.
// What follows from the band edges (2-10 Hz) and the chosen thresholds: the wiggle's force
// variance after the filter is (A^2 / 2) |H(f)|^2 (|H|^2 the Butterworth formula, written out
// here), so by eq 8 the stiffness along the wiggle is k_min in the 3 and 6 Hz phases (50 N^2 >
// lambda_high = 40 N^2) and k_max in the 12 and 1 Hz phases (2.5 and 0.0008 N^2 < lambda_low =
// 5 N^2); across the wiggle it stays k_max throughout. In the 1 Hz phase the wiggle is
// quasi-static (m w^2 and D w small next to k_max), so the flange yields by about A / k_max.
#include "diagrams/paper004/teaching_fig2.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "framework/simulator.h"

using namespace handsim;

namespace {

double FilteredVariance(double f, const TeachingFig2Options& o) {
  const double T = o.interface_period;
  const double w = std::tan(std::numbers::pi * f * T);
  const double wl = std::tan(std::numbers::pi * o.band_low * T);
  const double wh = std::tan(std::numbers::pi * o.band_high * T);
  const int n = 2 * o.sections_per_edge;
  const double gain2 = 1 / (1 + std::pow(wl / w, 2 * n)) / (1 + std::pow(w / wh, 2 * n));
  return o.wiggle_amplitude * o.wiggle_amplitude / 2 * gain2;
}

}  // namespace

TEST_CASE("Fig 3 on the LWR: the stiffness falls along the wiggle only while it is in band") {
  const TeachingFig2Options o;  // the registered run: four phases of 3 s
  // The premises, from the band edges and the thresholds.
  REQUIRE(FilteredVariance(3, o) > o.lambda_high);
  REQUIRE(FilteredVariance(6, o) > o.lambda_high);
  REQUIRE(FilteredVariance(12, o) < o.lambda_low);
  REQUIRE(FilteredVariance(1, o) < o.lambda_low);
  auto diagram = BuildTeachingFig2(o);
  SimulatorConfig config;
  config.integrator = "rk4";
  config.fixed_step = o.controller_period;
  Simulator sim(*diagram, nullptr, config);
  const auto& stiffness = diagram->get_output_port("stiffness");
  const auto& flange = diagram->get_output_port("flange_position");
  const Eigen::Vector3d u = o.wiggle_direction;
  const Eigen::Vector3d up(0, 0, 1);
  const Eigen::Vector3d across = u.cross(up).normalized();  // horizontal, across the wiggle
  const Vector p0 = flange.Eval(sim.get_context());
  double in_band_max = 0, out_band_min = kInfinity, across_min = kInfinity, across_max = 0;
  double yield_1hz = 0;
  const double end = o.phase_duration * static_cast<double>(o.frequencies.size());
  for (double t = 0.05; t <= end + 1e-9; t += 0.05) {
    sim.AdvanceTo(t);
    const Vector k = stiffness.Eval(sim.get_context());
    const Eigen::Map<const Eigen::Matrix3d> K(k.data());
    const int phase = static_cast<int>(t / o.phase_duration - 1e-9);
    const double along = u.dot(K * u);
    across_min = std::min({across_min, across.dot(K * across), up.dot(K * up)});
    across_max = std::max({across_max, across.dot(K * across), up.dot(K * up)});
    // The steady part of each phase: after the 1 s window and 0.5 s of the filter's transient.
    if (t - phase * o.phase_duration < 1.5) continue;
    if (phase == 3) {
      yield_1hz = std::max(yield_1hz, std::abs(u.dot(flange.Eval(sim.get_context()) - p0)));
    }
    const double f = o.frequencies[phase];
    const bool in_band = f >= o.band_low && f <= o.band_high;  // 3 and 6 Hz of Fig 3
    INFO("t = " << t << " s, stiffness along the wiggle " << along << " N/m");
    if (in_band) {
      CHECK(along == Approx(70).margin(1.0));
      in_band_max = std::max(in_band_max, along);
    } else {
      CHECK(along == Approx(1000).margin(1e-6));
      out_band_min = std::min(out_band_min, along);
    }
  }
  INFO("in band at most " << in_band_max << " N/m, out of band at least " << out_band_min
                          << " N/m; across " << across_min << " - " << across_max << " N/m");
  CHECK(across_min > 1000 - 1e-6);
  CHECK(across_max < 1000 + 1e-6);
  // The 1 Hz wiggle of A = 10 N against k_max = 1000 N/m: about 1 cm.
  CHECK(yield_1hz == Approx(o.wiggle_amplitude / 1000).epsilon(0.3));
}

TEST_CASE("teaching_fig2_pressure: k_d by default, a squeeze raises the stiffness by eq 12") {
  // The registered run: default k_d = 535 N/m; in the last (1 Hz, out of band) phase the
  // teacher grips with 40 N on each side of the skin's 4e-3 m^2 palm patch: psi = 1e4 Pa, and
  // eq 12 gives 535 + (1000 - 535) (1e4 - 2500) / (12500 - 2500) = 883.75 N/m in every
  // direction (lambda < lambda_low adds nothing).
  const RunResult result = RunDefault(BuiltinDiagrams(), "teaching_fig2_pressure");
  REQUIRE(result.ok);
  const DiagramEntry& entry = BuiltinDiagrams().Find("teaching_fig2_pressure");
  CHECK(entry.paper == "004");
  const auto k_xx = result.log.Column("stiffness[0]"), k_zz = result.log.Column("stiffness[8]");
  const auto psi = result.log.Column("grasp_pressure");
  for (int r = 0; r < result.log.rows(); ++r) {
    const double t = result.log.times[r];
    INFO("t = " << t << " s");
    if (t > 4.5 && t < 6.0) CHECK(k_zz[r] == Approx(535));  // 12 Hz: the default stiffness
    if (t > 10.5 && t < 11.9) {
      CHECK(psi[r] == Approx(1e4));
      CHECK(k_xx[r] == Approx(883.75).epsilon(1e-6));
      CHECK(k_zz[r] == Approx(883.75).epsilon(1e-6));
    }
  }
  // Every key figure says whether its claim (Fig 3's per phase, eq 11-12's for the squeeze)
  // holds; here all do.
  for (const KeyFigure& figure : entry.key_figures(result.log)) {
    INFO(figure.name << ": " << figure.value << " " << figure.unit << " -- " << figure.note);
    CHECK(figure.note.rfind("holds", 0) == 0);
    CHECK(figure.verdict == ClaimVerdict::kHolds);
    CHECK((figure.claim.rfind("Fig 3: a wiggle", 0) == 0 ||
           figure.claim.rfind("Eq 11-12: squeezing", 0) == 0));
  }
}

TEST_CASE("teaching_fig2 is registered for paper 004 and its key figures say Fig 3's claim holds") {
  const RunResult result = RunDefault(BuiltinDiagrams(), "teaching_fig2");
  REQUIRE(result.ok);
  const DiagramEntry& entry = BuiltinDiagrams().Find("teaching_fig2");
  CHECK(entry.paper == "004");
  const std::vector<KeyFigure> figures = entry.key_figures(result.log);
  REQUIRE(figures.size() == 4);  // one per phase
  for (const KeyFigure& figure : figures) {
    INFO(figure.name << ": " << figure.value << " " << figure.unit << " -- " << figure.note);
    CHECK(figure.note.rfind("holds", 0) == 0);
    CHECK(figure.verdict == ClaimVerdict::kHolds);
    CHECK(figure.claim.rfind("Fig 3: a wiggle", 0) == 0);
  }
}
