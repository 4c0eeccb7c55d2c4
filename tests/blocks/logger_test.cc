// Logger against hand-worked answers: the exact publish times k*T of a periodic log, the line
// 2 t logged from an integrator (through the solver's dense output), per-step logs that start
// at t = 0 and end at the final time, CSV files that read back to the same doubles and are
// written atomically, and one log per Context.
#include "blocks/sinks/logger.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "blocks/continuous/integrator.h"
#include "blocks/discrete/zero_order_hold.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
namespace fs = std::filesystem;

namespace {

// A fresh, empty directory under the system's temporary directory, removed when destroyed.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    std::random_device random;
    path_ = fs::temp_directory_path() /
            ("handsim_logger_test_" + std::to_string(random()) + std::to_string(random()));
    fs::create_directories(path_);
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

std::string ExceptionMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST_CASE("a periodic log of a constant has exactly the rows k * 0.1 s up to and including 1 s") {
  // The engine runs a publish due at the final time within AdvanceTo, and computes its times as
  // offset + k * period without accumulating: the rows are 0, 0.1, ..., 1.0 bitwise as k * 0.1.
  for (bool with_integrator : {false, true}) {
    INFO("diagram with continuous state: " << with_integrator);
    DiagramBuilder b;
    auto* source = b.AddNamedSystem<Constant>("source", 1.5);
    if (with_integrator) {
      auto* integrator = b.AddNamedSystem<Integrator>("integrator", 1);
      b.Connect(*source, *integrator);
    }
    auto* logger = LogOutputs(b, {&source->get_output_port(0)}, 0.1);
    auto d = b.Build();
    Simulator sim(*d);
    sim.AdvanceTo(1.0);
    CHECK(sim.has_integrator() == with_integrator);
    const SignalLog& log = logger->GetLog(sim.get_context());
    REQUIRE(log.columns == std::vector<std::string>{"source.y"});
    REQUIRE(log.rows() == 11);
    for (int k = 0; k <= 10; ++k) {
      CHECK(log.times[k] == k * 0.1);
      CHECK(log.value(k, 0) == 1.5);
    }
  }
}

TEST_CASE("an integrated constant 2 logged every 0.25 s reads 2 t, interpolated inside steps") {
  for (const std::string integrator : {"cvode-bdf", "arkode-erk"}) {
    INFO(integrator);
    DiagramBuilder b;
    auto* two = b.AddNamedSystem<Constant>("two", 2.0);
    auto* ramp = b.AddNamedSystem<Integrator>("ramp", 1);
    b.Connect(*two, *ramp);
    auto* logger = LogOutputs(b, {&ramp->get_output_port(0)}, 0.25);
    auto d = b.Build();
    SimulatorConfig config;
    config.integrator = integrator;
    Simulator sim(*d, nullptr, config);
    sim.AdvanceTo(10.0);
    const SignalLog& log = logger->GetLog(sim.get_context());
    REQUIRE(log.rows() == 41);
    for (int k = 0; k < log.rows(); ++k) {
      CHECK(log.times[k] == k * 0.25);
      CHECK(std::abs(log.value(k, 0) - 2 * log.times[k]) < 1e-9);
    }
    // Fewer steps than rows: most rows fell inside a step and came from the dense output.
    CHECK(sim.statistics().steps < log.rows() / 2);
  }
}

TEST_CASE("a per-step log starts at t = 0, ends at the final time and its times increase") {
  DiagramBuilder b;
  auto* two = b.AddNamedSystem<Constant>("two", 2.0);
  auto* ramp = b.AddNamedSystem<Integrator>("ramp", 1);
  b.Connect(*two, *ramp);
  auto* logger = LogOutputs(b, {&ramp->get_output_port(0)});
  auto d = b.Build();
  Simulator sim(*d);
  sim.AdvanceTo(0.7);
  sim.AdvanceTo(1.3);
  const SignalLog& log = logger->GetLog(sim.get_context());
  REQUIRE(log.rows() >= 3);
  CHECK(log.times.front() == 0.0);
  CHECK(log.times.back() == 1.3);
  // The stop at 0.7 is a step end too.
  CHECK(std::find(log.times.begin(), log.times.end(), 0.7) != log.times.end());
  for (int k = 1; k < log.rows(); ++k) CHECK(log.times[k] > log.times[k - 1]);
  for (int k = 0; k < log.rows(); ++k) CHECK(std::abs(log.value(k, 0) - 2 * log.times[k]) < 1e-9);
  // One row after Initialize and one after each integrator step.
  CHECK(log.rows() == sim.statistics().steps + 1);
}

TEST_CASE("without continuous state a per-step log has one row per event time, none twice") {
  // Event times: the hold's updates at k * 0.1 s and the other logger's publishes at k * 0.25 s.
  DiagramBuilder b;
  auto* src = b.AddNamedSystem<Constant>("src", 1.0);
  auto* hold = b.AddNamedSystem<ZeroOrderHold>("hold", 0.1);
  b.Connect(*src, *hold);
  auto* every_event = LogOutputs(b, {&hold->get_output_port(0)}, 0, "every_event");
  auto* periodic = LogOutputs(b, {&hold->get_output_port(0)}, 0.25, "periodic");
  auto d = b.Build();
  Simulator sim(*d);
  sim.AdvanceTo(1.0);
  CHECK_FALSE(sim.has_integrator());
  const std::vector<double> expected{0,   0.1, 0.2,  0.25, 0.3, 0.4, 0.5,
                                     0.6, 0.7, 0.75, 0.8,  0.9, 1.0};
  const SignalLog& log = every_event->GetLog(sim.get_context());
  REQUIRE(log.rows() == static_cast<int>(expected.size()));
  for (int k = 0; k < log.rows(); ++k) CHECK(std::abs(log.times[k] - expected[k]) < 1e-15);
  CHECK(periodic->GetLog(sim.get_context()).times == std::vector<double>{0, 0.25, 0.5, 0.75, 1.0});
}

TEST_CASE("LogOutputs names vector ports' columns name[i], or uses the names given") {
  DiagramBuilder b;
  auto* src = b.AddNamedSystem<Constant>("src", Eigen::Vector2d(3.0, -4.0));
  auto* k = b.AddNamedSystem<Constant>("k", 7.0);
  auto* by_port = LogOutputs(b, {&src->get_output_port(0), &k->get_output_port(0)}, 0.5);
  auto* by_name = LogOutputs(b, {&src->get_output_port(0), &k->get_output_port(0)}, 0.5,
                             "named_logger", {"force", "stiffness"});
  auto d = b.Build();
  CHECK(by_port->name() == "logger");
  CHECK(by_name->name() == "named_logger");
  CHECK(by_port->columns() == std::vector<std::string>{"src.y[0]", "src.y[1]", "k.y"});
  CHECK(by_name->columns() == std::vector<std::string>{"force[0]", "force[1]", "stiffness"});
  Simulator sim(*d);
  sim.AdvanceTo(1.0);
  const SignalLog& log = by_port->GetLog(sim.get_context());
  REQUIRE(log.rows() == 3);  // t = 0, 0.5, 1
  for (int row = 0; row < 3; ++row) {
    CHECK(log.value(row, log.ColumnIndex("src.y[0]")) == 3.0);
    CHECK(log.value(row, log.ColumnIndex("src.y[1]")) == -4.0);
    CHECK(log.value(row, log.ColumnIndex("k.y")) == 7.0);
  }
  CHECK(log.Column("src.y[1]") == std::vector<double>{-4.0, -4.0, -4.0});
  CHECK(by_name->GetLog(sim.get_context()).Column("stiffness") ==
        std::vector<double>{7.0, 7.0, 7.0});
}

TEST_CASE("an unknown column's error names it and lists the columns") {
  Logger logger({{"angle", 1}, {"force", 2}}, 0.1);
  auto context = logger.CreateDefaultContext();
  const SignalLog& log = logger.GetLog(*context);
  const std::string message = ExceptionMessage([&] { log.ColumnIndex("torque"); });
  CHECK_THROWS_AS(log.ColumnIndex("torque"), DiagramError);
  CHECK(message.find("'torque'") != std::string::npos);
  CHECK(message.find("'angle', 'force[0]', 'force[1]'") != std::string::npos);
  CHECK(log.ColumnIndex("force[1]") == 2);
}

TEST_CASE("the CSV file has a named header and numbers that parse to the same doubles") {
  // Values that need all 17 significant digits to round-trip.
  const Eigen::Vector3d value(1.0 / 3.0, -std::numbers::pi * 1e-7, 6.02214076e23);
  DiagramBuilder b;
  auto* src = b.AddNamedSystem<Constant>("src", value);
  auto* logger = LogOutputs(b, {&src->get_output_port(0)}, 0.1, "logger", {"q"});
  auto d = b.Build();
  Simulator sim(*d);
  sim.AdvanceTo(0.3);
  TemporaryDirectory dir;
  const std::string path = (dir.path() / "run.csv").string();
  logger->WriteCsv(sim.get_context(), path);

  std::ifstream in(path);
  std::string line;
  REQUIRE(std::getline(in, line));
  CHECK(Split(line) == std::vector<std::string>{"time", "q[0]", "q[1]", "q[2]"});
  const SignalLog& log = logger->GetLog(sim.get_context());
  int rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = Split(line);
    REQUIRE(fields.size() == 4);
    // The last row is at the final time reached, 0.3, which is within rounding of 3 * 0.1.
    CHECK(std::abs(log.times[rows] - rows * 0.1) < 1e-15);
    CHECK(std::strtod(fields[0].c_str(), nullptr) == log.times[rows]);
    for (int i = 0; i < 3; ++i) CHECK(std::strtod(fields[i + 1].c_str(), nullptr) == value[i]);
    ++rows;
  }
  CHECK(rows == 4);  // t = 0, 0.1, 0.2, 0.3
  // Only the file itself: the temporary was renamed onto it.
  CHECK(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()) == 1);
}

TEST_CASE("a CSV write that fails throws naming the file and leaves nothing behind") {
  Logger logger({{"x", 1}}, 0.1);
  auto context = logger.CreateDefaultContext();
  TemporaryDirectory dir;

  SECTION("into a directory that does not exist") {
    const std::string path = (dir.path() / "missing" / "run.csv").string();
    const std::string message = ExceptionMessage([&] { logger.WriteCsv(*context, path); });
    CHECK_THROWS_AS(logger.WriteCsv(*context, path), std::runtime_error);
    CHECK(message.find(path) != std::string::npos);
    CHECK(message.find("No such file or directory") != std::string::npos);
    CHECK_FALSE(fs::exists(path));
    CHECK_FALSE(fs::exists(dir.path() / "missing"));
  }
  SECTION("onto a path that is a non-empty directory, so the final rename fails") {
    const fs::path target = dir.path() / "taken";
    fs::create_directories(target / "inside");
    const std::string message =
        ExceptionMessage([&] { logger.WriteCsv(*context, target.string()); });
    CHECK(message.find(target.string()) != std::string::npos);
    CHECK(fs::is_directory(target / "inside"));
    // The temporary file was removed: the directory holds only `taken`.
    CHECK(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()) == 1);
  }
}

TEST_CASE("two contexts of one diagram keep separate logs") {
  DiagramBuilder b;
  auto* rate = b.AddNamedSystem<Constant>("rate", 1.0);
  auto* ramp = b.AddNamedSystem<Integrator>("ramp", 1);
  b.Connect(*rate, *ramp);
  auto* logger = LogOutputs(b, {&ramp->get_output_port(0)}, 0.1);
  auto d = b.Build();
  auto slow_context = d->CreateDefaultContext();
  auto fast_context = d->CreateDefaultContext();
  fast_context->GetMutableSubsystemContext(*rate).SetNumericParameter(ParameterIndex{0}, 3.0);
  Simulator slow(*d, std::move(slow_context));
  Simulator fast(*d, std::move(fast_context));
  // Interleaved, as two threads would.
  slow.AdvanceTo(0.25);
  fast.AdvanceTo(0.5);
  slow.AdvanceTo(1.0);
  const SignalLog& slow_log = logger->GetLog(slow.get_context());
  const SignalLog& fast_log = logger->GetLog(fast.get_context());
  REQUIRE(slow_log.rows() == 11);
  REQUIRE(fast_log.rows() == 6);
  for (int k = 0; k < slow_log.rows(); ++k)
    CHECK(std::abs(slow_log.value(k, 0) - 1.0 * k * 0.1) < 1e-9);
  for (int k = 0; k < fast_log.rows(); ++k)
    CHECK(std::abs(fast_log.value(k, 0) - 3.0 * k * 0.1) < 1e-9);
  // The logger's own context gives the same log as the root.
  const Context& own = slow.get_context().GetSubsystemContext(*logger);
  CHECK(&logger->GetLog(own) == &slow_log);
}

TEST_CASE("Reserve preallocates the log and Clear empties it") {
  DiagramBuilder b;
  auto* src = b.AddNamedSystem<Constant>("src", Eigen::Vector2d(1.0, 2.0));
  auto* logger = LogOutputs(b, {&src->get_output_port(0)}, 0.01);
  auto d = b.Build();
  Simulator sim(*d);
  logger->Reserve(&sim.get_mutable_context(), 101);
  const SignalLog& log = logger->GetLog(sim.get_context());
  const double* times = log.times.data();
  const double* values = log.values.data();
  sim.AdvanceTo(1.0);
  REQUIRE(log.rows() == 101);        // t = 0, 0.01, ..., 1
  CHECK(log.times.data() == times);  // never reallocated
  CHECK(log.values.data() == values);
  logger->Clear(&sim.get_mutable_context());
  CHECK(log.rows() == 0);
  CHECK(log.values.empty());
  CHECK(log.cols() == 2);
}

TEST_CASE("Logger and LogOutputs reject bad arguments, naming what is allowed") {
  auto message = [](const std::function<void()>& f) { return ExceptionMessage(f); };
  CHECK_THROWS_AS(Logger({}, 0.1), DiagramError);
  CHECK(message([] { Logger({{"x", 0}}); }).find("size must be >= 1") != std::string::npos);
  CHECK(message([] { Logger({{"x", 1}, {"x", 2}}); }).find("'x'") != std::string::npos);
  CHECK(message([] { Logger({{"x", 1}}, -0.1); }).find("period") != std::string::npos);
  CHECK(message([] { Logger({{"x", 1}}, std::nan("")); }).find("period") != std::string::npos);
  CHECK(message([] { Logger({{"x[0]", 1}, {"x", 2}}); }).find("'x[0]'") != std::string::npos);

  DiagramBuilder b;
  auto* src = b.AddNamedSystem<Constant>("src", 1.0);
  CHECK(message([&] {
          LogOutputs(b, {&src->get_output_port(0)}, 0, "l1", {"a", "b"});
        }).find("2 names for 1 ports") != std::string::npos);
  CHECK(message([&] {
          LogOutputs(b, {&src->get_output_port(0), &src->get_output_port(0)}, 0, "l2");
        }).find("'src.y'") != std::string::npos);
}
