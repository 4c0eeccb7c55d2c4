// paper 004's drawing task (diagrams/paper004/drawing): the pen's contact against the statics of
// two springs in series, and section 6.2's claims on which stiffness settings succeed.
#include "diagrams/paper004/drawing.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "diagrams/registry.h"
#include "diagrams/run.h"

using namespace handsim;

namespace {

RunResult RunDrawing(const std::vector<ParameterAssignment>& set, double t_final = 0) {
  const PreparedDiagram prepared(BuiltinDiagrams().Find("teaching_drawing"));
  RunRequest request = prepared.DefaultRequest();
  request.parameters = set;
  if (t_final > 0) request.t_final = t_final;
  RunResult result = prepared.Run(request);
  REQUIRE(result.ok);
  return result;
}

ParameterAssignment Set(const char* path, double value) {
  return {path, Matrix::Constant(1, 1, value)};
}

ParameterAssignment Stiffness(double kx, double ky, double kz) {
  Matrix k = Matrix::Zero(9, 1);  // K_P column-major
  k(0) = kx;
  k(4) = ky;
  k(8) = kz;
  return {"stiffness.value", k};
}

}  // namespace

TEST_CASE("the pen pressed on the board: the controller's and the board's springs in series") {
  // Independent truth: at rest, with the reference d behind the surface, the controller's k_z and
  // the board's k_b act in series, F = d k_z k_b / (k_z + k_b) (gravity is compensated, the
  // friction is 0 at rest and the tip's force has no moment about the flange). No impulses and
  // no line, so the pen only settles.
  const double kb = 1e5, depth = 0.02;
  for (const double kz : {70.0, 1000.0}) {
    const RunResult r = RunDrawing(
        {Stiffness(1000, 535, kz), Set("impulse.amplitude", 0), Set("line.end", 0)}, 4.0);
    const double force = r.log.Column("contact_force").back();
    INFO("k_z = " << kz << " N/m");
    CHECK(force == Approx(depth * kz * kb / (kz + kb)).epsilon(1e-6));
    // At rest the friction holds nothing (a chattering regularisation would show +-mu F_n).
    CHECK(std::abs(r.log.Column("board_wrench[0]").back()) < 1e-3);
    CHECK(std::abs(r.log.Column("board_wrench[1]").back()) < 1e-3);
  }
}

TEST_CASE("drawing: a high k_x and a low k_z succeed, a high k_z aborts, a low k_x wobbles") {
  // Section 6.2's argument, simulated: k_z sets the contact force (about k_z times the 2 cm
  // depth, against the 15 N abort), k_x the pen's excursions under the 0.5 N*s impulses.
  const DrawingOutcome good = EvaluateDrawing(RunDrawing({Stiffness(1000, 535, 70)}).log);
  const DrawingOutcome stiff_z = EvaluateDrawing(RunDrawing({Stiffness(1000, 535, 1000)}).log);
  const DrawingOutcome soft_x = EvaluateDrawing(RunDrawing({Stiffness(70, 535, 70)}).log);
  INFO("good: " << good.max_contact_force << " N, " << good.deviation_std << " m");
  INFO("stiff z: " << stiff_z.max_contact_force << " N, " << stiff_z.deviation_std << " m");
  INFO("soft x: " << soft_x.max_contact_force << " N, " << soft_x.deviation_std << " m");
  CHECK(good.success);
  CHECK(stiff_z.aborted);
  CHECK_FALSE(soft_x.aborted);
  CHECK_FALSE(soft_x.success);
  CHECK(soft_x.deviation_std > 2 * good.deviation_std);
}

TEST_CASE("drawing: the outcome is judged from the log, over the rows the reference moves") {
  // A hand-made log: x wobbles +-1 mm while the reference moves and by 1 m before and after it.
  SignalLog log;
  log.columns = {"contact_force", "flange_position[0]", "pose_d[1]"};
  for (int i = 0; i < 100; ++i) {
    const double t = i * 0.1;
    const bool moving = i >= 20 && i < 80;
    const double line = i < 20 ? 0.0 : (i < 80 ? (i - 19) * 0.004 : 0.3);
    const double x = moving ? (i % 2 == 0 ? 1e-3 : -1e-3) : 1.0;
    log.times.push_back(t);
    log.values.insert(log.values.end(), {i == 50 ? 16.0 : 5.0, x, line});
  }
  const DrawingOutcome o = EvaluateDrawing(log);
  CHECK(o.max_contact_force == 16.0);
  CHECK(o.aborted);
  CHECK_FALSE(o.success);
  // 60 samples alternating +-1 mm: mean 0, sample standard deviation 1 mm sqrt(60 / 59).
  CHECK(o.deviation_std == Approx(1e-3 * std::sqrt(60.0 / 59.0)));
}

TEST_CASE("the drawing's teacher: a wiggle along z and a squeeze give eq 12's K_P") {
  // Independent truth, eq 12 by hand with teaching_fig2_pressure's thresholds: a wiggle of
  // amplitude A has the in-band variance A^2 / 2 along z, so k_z = k_d - (k_d - k_min)
  // (A^2 / 2 - lambda_low) / (lambda_high - lambda_low); the grip F on the 4e-3 m^2 palm is the
  // pressure psi = F / 4e-3 Pa, raising every direction by (k_max - k_d) (psi - psi_low) /
  // (psi_high - psi_low). k_d = 535, k_min = 70, k_max = 1000 N/m; lambda 5..40 N^2; psi
  // 2500..12500 Pa.
  const PreparedDiagram teaching(BuiltinDiagrams().Find("teaching_fig2_pressure"));
  const double wiggle = 6.0, grip = 30.0;
  const double raise = (1000 - 535) * (grip / 4e-3 - 2500) / (12500 - 2500);
  const double lower = (535 - 70) * (wiggle * wiggle / 2 - 5) / (40 - 5);
  const Matrix k = TaughtDrawingStiffness(teaching, wiggle, grip);
  INFO("K_P = " << k.transpose());
  CHECK(k(0) == Approx(535 + raise).epsilon(1e-3));
  CHECK(k(4) == Approx(535 + raise).epsilon(1e-3));
  CHECK(k(8) == Approx(535 + raise - lower).epsilon(5e-3));
  for (int i : {1, 2, 3, 5, 6, 7}) CHECK(std::abs(k(i)) < 1.0);
}
