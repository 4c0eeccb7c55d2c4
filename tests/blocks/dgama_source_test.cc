// DGamaSource against hand-computed tables: linear interpolation at sample times and midpoints,
// zero-order hold, the end values held beyond the table, repeated times as jumps, columns chosen
// by name, CSV files read with their quirks, every malformed file rejected with its line, and the
// integral of the played-back signal against the trapezoid areas.
#include "blocks/sources/dgama_source.h"

#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "blocks/continuous/integrator.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
using Catch::Contains;

namespace {

// Two columns against t = 0, 1, 3: a = 1, 3, -1 and b = 0, 10, 40.
TimeTable SmallTable() {
  TimeTable table;
  table.time = Eigen::Vector3d(0, 1, 3);
  table.values.resize(3, 2);
  table.values << 1, 0, 3, 10, -1, 40;
  table.names = {"a", "b"};
  return table;
}

Vector At(const DGamaSource& source, Context& context, double t) {
  context.SetTime(t);
  return source.get_output_port("dGama").Eval(context);
}

// A fresh directory under the system's temporary directory, removed with its files at the end.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("handsim_dgama_test_" + std::to_string(::getpid()) + "_" + std::to_string(++counter));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::filesystem::path Write(const std::string& name, const std::string& text) const {
    const auto file = path_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace

TEST_CASE("linear interpolation matches hand computation at sample times and midpoints") {
  DGamaSource source(SmallTable());
  auto context = source.CreateDefaultContext();
  REQUIRE(source.get_output_port("dGama").size() == 2);
  CHECK(At(source, *context, 0.0) == Eigen::Vector2d(1, 0));
  CHECK(At(source, *context, 1.0) == Eigen::Vector2d(3, 10));
  CHECK(At(source, *context, 3.0) == Eigen::Vector2d(-1, 40));
  // Midpoints: (1 + 3) / 2, (0 + 10) / 2; and between 1 and 3: (3 - 1) / 2, (10 + 40) / 2.
  CHECK(At(source, *context, 0.5) == Eigen::Vector2d(2, 5));
  CHECK(At(source, *context, 2.0) == Eigen::Vector2d(1, 25));
  // A quarter of the way from t = 1 to t = 3: 3 + (-4) / 4 = 2, 10 + 30 / 4 = 17.5.
  const Vector quarter = At(source, *context, 1.5);
  CHECK(quarter[0] == Approx(2.0).epsilon(1e-15));
  CHECK(quarter[1] == Approx(17.5).epsilon(1e-15));
}

TEST_CASE("beyond the ends of the table the first and last rows are held") {
  DGamaSource source(SmallTable());
  auto context = source.CreateDefaultContext();
  CHECK(At(source, *context, -5.0) == Eigen::Vector2d(1, 0));
  CHECK(At(source, *context, 3.0 + 1e-9) == Eigen::Vector2d(-1, 40));
  CHECK(At(source, *context, 1e6) == Eigen::Vector2d(-1, 40));
}

TEST_CASE("hold mode outputs the row of the last sample time at or before t") {
  DGamaSourceOptions options;
  options.interpolation = TableInterpolation::kHold;
  DGamaSource source(SmallTable(), {}, options);
  auto context = source.CreateDefaultContext();
  CHECK(At(source, *context, -1.0) == Eigen::Vector2d(1, 0));
  CHECK(At(source, *context, 0.0) == Eigen::Vector2d(1, 0));
  CHECK(At(source, *context, 0.999) == Eigen::Vector2d(1, 0));
  CHECK(At(source, *context, 1.0) == Eigen::Vector2d(3, 10));
  CHECK(At(source, *context, 2.999) == Eigen::Vector2d(3, 10));
  CHECK(At(source, *context, 3.0) == Eigen::Vector2d(-1, 40));
  CHECK(At(source, *context, 50.0) == Eigen::Vector2d(-1, 40));
}

TEST_CASE("a time given twice is a jump to the later row") {
  TimeTable table;
  table.time = Eigen::Vector4d(0, 1, 1, 2);
  table.values = Eigen::Vector4d(0, 1, 5, 7);
  table.names = {"dG"};
  DGamaSource source(table);
  auto context = source.CreateDefaultContext();
  CHECK(At(source, *context, 0.5)[0] == 0.5);
  CHECK(At(source, *context, 1.0)[0] == 5.0);
  CHECK(At(source, *context, 1.5)[0] == 6.0);
}

TEST_CASE("columns are selected by name, in the order asked for") {
  DGamaSource only_b(SmallTable(), {"b"});
  auto context = only_b.CreateDefaultContext();
  REQUIRE(only_b.get_output_port("dGama").size() == 1);
  CHECK(At(only_b, *context, 2.0)[0] == 25.0);
  DGamaSource swapped(SmallTable(), {"b", "a"});
  auto swapped_context = swapped.CreateDefaultContext();
  CHECK(swapped.column_names() == std::vector<std::string>{"b", "a"});
  CHECK(At(swapped, *swapped_context, 0.5) == Eigen::Vector2d(5, 2));
  CHECK_THROWS_WITH(DGamaSource(SmallTable(), {"a", "c"}),
                    Contains("no column 'c'") && Contains("a, b"));
}

TEST_CASE("contexts at different times do not disturb each other") {
  DGamaSource source(SmallTable(), {"b"});
  auto early = source.CreateDefaultContext();
  auto late = source.CreateDefaultContext();
  for (int k = 0; k < 5; ++k) {
    CHECK(At(source, *early, 0.5)[0] == 5.0);
    CHECK(At(source, *late, 2.0)[0] == 25.0);
  }
}

TEST_CASE("an inconsistent table in memory is rejected with what is wrong") {
  TimeTable table = SmallTable();
  table.time[2] = 0.5;
  CHECK_THROWS_WITH(DGamaSource(table),
                    Contains("backwards") && Contains("time[2] = 0.5") && Contains("time[1] = 1"));
  table = SmallTable();
  table.names = {"a"};
  CHECK_THROWS_WITH(DGamaSource(table), Contains("column names"));
  table = SmallTable();
  table.names = {"a", "a"};
  CHECK_THROWS_WITH(DGamaSource(table), Contains("'a' appears twice"));
  table = SmallTable();
  table.values(1, 1) = std::nan("");
  CHECK_THROWS_WITH(DGamaSource(table), Contains("not finite"));
  CHECK_THROWS_WITH(DGamaSource(TimeTable{}), Contains("empty"));
}

TEST_CASE("a CSV file is read by column names, with blanks, spaces and CRLF line ends") {
  TempDir dir;
  const auto file = dir.Write("strateg.csv",
                              "dG2, time ,dG1\r\n"
                              "\r\n"
                              "10, 0, 1\r\n"
                              "  20,1.0,  +3\r\n"
                              "40 ,3, -1e0\r\n");
  DGamaSourceOptions options;
  options.time_column = "time";
  DGamaSource source(file, {"dG1", "dG2"}, options);
  REQUIRE(source.num_samples() == 3);
  auto context = source.CreateDefaultContext();
  CHECK(At(source, *context, 0.5) == Eigen::Vector2d(2, 15));
  CHECK(At(source, *context, 2.0) == Eigen::Vector2d(1, 30));
  // Without a selection, every column but the time, in the file's order.
  DGamaSource all(file, {}, options);
  CHECK(all.column_names() == std::vector<std::string>{"dG2", "dG1"});

  const TimeTable table = ReadTimeTableCsv(file, "time");
  CHECK(table.time == Eigen::Vector3d(0, 1, 3));
  CHECK(table.values.col(1) == Eigen::Vector3d(1, 3, -1));
}

TEST_CASE("a spreadsheet's byte-order mark and quoted names do not change the column names") {
  TempDir dir;
  // Excel's "CSV UTF-8" starts with EF BB BF; a name may be quoted (RFC 4180).
  const auto file = dir.Write("bom.csv", "\xEF\xBB\xBFtime,\"dG1\"\n0,1\n2,5\n");
  const TimeTable table = ReadTimeTableCsv(file, "time");
  CHECK(table.names == std::vector<std::string>{"dG1"});
  CHECK(table.time == Eigen::Vector2d(0, 2));
  CHECK(table.values.col(0) == Eigen::Vector2d(1, 5));
}

TEST_CASE("every malformed CSV file is rejected with the file, the line and what is wrong") {
  TempDir dir;
  SECTION("a missing file names its path") {
    const auto missing = std::filesystem::path("/nonexistent_dir_handsim/none.csv");
    CHECK_THROWS_WITH(DGamaSource(missing), Contains("cannot open") && Contains(missing.string()));
  }
  SECTION("a missing column is named, with the columns there are") {
    const auto file = dir.Write("f.csv", "t,dG1,dG2\n0,1,2\n");
    CHECK_THROWS_WITH(DGamaSource(file, {"dG3"}),
                      Contains("no column 'dG3'") && Contains("dG1, dG2"));
    DGamaSourceOptions options;
    options.time_column = "time";
    CHECK_THROWS_WITH(DGamaSource(file, {}, options), Contains(file.string() + ":1") &&
                                                          Contains("no time column 'time'") &&
                                                          Contains("t, dG1, dG2"));
  }
  SECTION("a time that goes backwards gives its line and both times") {
    const auto file = dir.Write("f.csv", "t,dG\n0,1\n0.7,2\n\n0.5,3\n");
    CHECK_THROWS_WITH(DGamaSource(file), Contains(file.string() + ":5:") &&
                                             Contains("0.5 after 0.7") && Contains("line 3"));
  }
  SECTION("a field that is not a number gives its line, column and text") {
    const auto file = dir.Write("f.csv", "t,dG1,dG2\n0,1,2\n1,3,abc\n");
    CHECK_THROWS_WITH(DGamaSource(file), Contains(file.string() + ":3:") &&
                                             Contains("column 'dG2'") && Contains("'abc'"));
    const auto partly = dir.Write("g.csv", "t,dG1\n0,1.5x\n");
    CHECK_THROWS_WITH(DGamaSource(partly), Contains(":2:") && Contains("'1.5x'"));
    const auto empty_field = dir.Write("h.csv", "t,dG1\n0,\n");
    CHECK_THROWS_WITH(DGamaSource(empty_field), Contains(":2:") && Contains("column 'dG1'"));
    const auto infinite = dir.Write("i.csv", "t,dG1\n0,inf\n");
    CHECK_THROWS_WITH(DGamaSource(infinite), Contains(":2:") && Contains("'inf'"));
  }
  SECTION("a ragged row gives its line and the field counts") {
    const auto file = dir.Write("f.csv", "t,dG1,dG2\n0,1,2\n1,3\n");
    CHECK_THROWS_WITH(DGamaSource(file), Contains(file.string() + ":3:") &&
                                             Contains("expected 3 fields") && Contains("found 2"));
    const auto longer = dir.Write("g.csv", "t,dG1\n0,1,2\n");
    CHECK_THROWS_WITH(DGamaSource(longer), Contains(":2:") && Contains("found 3"));
  }
  SECTION("an empty file or a header without rows is an empty table") {
    const auto empty = dir.Write("e.csv", "\n  \n");
    CHECK_THROWS_WITH(DGamaSource(empty), Contains(empty.string()) && Contains("empty"));
    const auto header_only = dir.Write("h.csv", "t,dG1\n\n");
    CHECK_THROWS_WITH(DGamaSource(header_only),
                      Contains(header_only.string()) && Contains("no data rows"));
  }
}

TEST_CASE("integrating the played-back signal gives the trapezoid areas and the held end value") {
  // Column a: area 0..1 = (1 + 3) / 2 = 2, 1..3 = (3 - 1) / 2 * 2 = 2, 3..4 held at -1: -1.
  DiagramBuilder builder;
  auto* source =
      builder.AddNamedSystem<DGamaSource>("dGama", SmallTable(), std::vector<std::string>{"a"});
  auto* integrator = builder.AddNamedSystem<Integrator>("area", 1);
  builder.Connect(*source, *integrator);
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator simulator(*diagram, nullptr, config);
  const auto area = [&] {
    return simulator.get_context().GetSubsystemContext(*integrator).get_continuous_state()[0];
  };
  simulator.AdvanceTo(1.0);
  CHECK(area() == Approx(2.0).epsilon(1e-8));
  simulator.AdvanceTo(3.0);
  CHECK(area() == Approx(4.0).epsilon(1e-8));
  simulator.AdvanceTo(4.0);
  CHECK(area() == Approx(3.0).epsilon(1e-8));
}
