// The test-data generator ("Strateg", paper 000 section 3.3) against geometric truths: from any
// start within e_max it ends at the hole centre (the origin of its frame), rotates until the groove
// matches (GrooveMisalignment small) and finishes at the required depth with zero force; dGama is
// the given map times the contact torsor [0, 0, F, 0, 0, 0] while the bolt does not slide; the CSV
// reads back through ReadTimeTableCsv with the same numbers.
#include "blocks/assembly/test_data_generator.h"

#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "blocks/sources/dgama_source.h"

using namespace handsim;
using namespace handsim::assembly;

namespace {

TestDataOptions Options() {
  TestDataOptions o;
  o.contact.pressing_force = 10;
  o.contact.hole_radius = 5e-3;
  o.contact.groove_angle = 0;
  o.force_to_torque = Eigen::MatrixXd::Zero(9, 6);
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 6; ++j) o.force_to_torque(i, j) = 0.01 * (i + 1) - 0.003 * j;
  return o;
}

}  // namespace

TEST_CASE("the test-data generator reaches the centre from starts within e_max and goes in") {
  const TestDataOptions o = Options();
  // Starts: the bolt relative to the hole; the Fig 6 case is the hole at (2 cm, pi/6) from it.
  const Eigen::Vector2d starts[] = {-0.02 * Eigen::Vector2d(std::cos(M_PI / 6), std::sin(M_PI / 6)),
                                    Eigen::Vector2d(0.01, -0.015), Eigen::Vector2d(0.003, 0.001),
                                    Eigen::Vector2d(-0.0235, 0.004), Eigen::Vector2d(0.0, 0.0248)};
  for (const Eigen::Vector2d& start : starts) {
    INFO("start " << start.transpose());
    const TestDataTable t = GenerateTestData(o, start, 1.0);  // keys 1 rad off the grooves
    REQUIRE(t.centred);
    REQUIRE(t.inserted);
    const int last = t.rows() - 1;
    CHECK(std::hypot(t.x[last], t.y[last]) < 1e-6);
    CHECK(t.depth[last] == Approx(o.required_depth));
    CHECK(t.force[last] <= o.zero_force_ratio * o.contact.pressing_force);
    CHECK(std::abs(GrooveMisalignment(t.rotation[last], 0, 1)) <
          0.1 * o.contact.alignment_tolerance);
    // The rotation was needed: the force rose once the bolt tried to enter misaligned.
    double peak_after_centre = 0;
    bool rotated = false;
    for (int r = 0; r < t.rows(); ++r) {
      if (t.phase[r] == static_cast<int>(TestDataPhase::kRotating)) rotated = true;
      if (t.phase[r] >= 2) peak_after_centre = std::max(peak_after_centre, t.force[r]);
    }
    CHECK(rotated);
    CHECK(peak_after_centre > 0.9 * o.contact.pressing_force);
    // The force never exceeds F_C (eq 20 and the groove are bounded by it).
    CHECK(*std::max_element(t.force.begin(), t.force.end()) <=
          o.contact.pressing_force * (1 + 1e-12));
  }
}

TEST_CASE("dGama is the force-to-torque map times the contact torsor") {
  const TestDataOptions o = Options();
  const TestDataTable t = GenerateTestData(o, Eigen::Vector2d(0.004, 0.003), 0.5);
  REQUIRE(t.inserted);
  int checked = 0;
  for (int r = 0; r < t.rows(); ++r) {
    if (t.phase[r] != static_cast<int>(TestDataPhase::kRotating)) continue;
    // Not sliding: the torsor is [0, 0, F, 0, 0, 0], so dGama = F * (column 2 of the map).
    for (int i = 0; i < 9; ++i)
      CHECK(t.dgama[r][i] == Approx(t.force[r] * (0.01 * (i + 1) - 0.006)).margin(1e-15));
    ++checked;
  }
  CHECK(checked > 0);
  // A coarse step along +x (first edge of the path from the start) at 5e-4 m per 0.01 s slides
  // at 0.05 m/s > slip_velocity: friction -mu F along x.
  REQUIRE(t.phase[1] == 0);
  const double f = t.force[1], mu = o.contact.friction_coefficient;
  for (int i = 0; i < 9; ++i)
    CHECK(t.dgama[1][i] ==
          Approx(o.force_to_torque(i, 0) * (-mu * f) + o.force_to_torque(i, 2) * f));
}

TEST_CASE("the test-data CSV round-trips through ReadTimeTableCsv, written atomically") {
  const TestDataOptions o = Options();
  const TestDataTable t = GenerateTestData(o, Eigen::Vector2d(-0.006, 0.002), 2.0);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("handsim_tdg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "strateg.csv";
  WriteTestDataCsv(t, file);
  CHECK_FALSE(std::filesystem::exists(dir / "strateg.csv.tmp"));
  const TimeTable read = ReadTimeTableCsv(file, "t");
  const std::vector<std::string> columns = TestDataColumns();
  REQUIRE(read.names == std::vector<std::string>(columns.begin() + 1, columns.end()));
  REQUIRE(read.time.size() == t.rows());
  for (int r = 0; r < t.rows(); r += 7) {
    CHECK(read.time[r] == t.t[r]);
    CHECK(read.values(r, 0) == t.x[r]);
    CHECK(read.values(r, 4) == t.force[r]);
    CHECK(read.values(r, 6 + 8) == t.dgama[r][8]);
  }
  // DGamaSource selects the dGama columns by name.
  DGamaSource source(file, {"dGama_1", "dGama_9"});
  CHECK(source.num_samples() == t.rows());
  std::filesystem::remove_all(dir);
}
