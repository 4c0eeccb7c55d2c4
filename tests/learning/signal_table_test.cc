// Reading logged signals: a signals.csv as SignalLog writes it (header, quoted names, %.17g
// numbers) gives back the chosen columns exactly; a missing column names the ones there are.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "learning/signal_table.h"

using namespace handsim::learning;
using Catch::Contains;

TEST_CASE("signals.csv columns are read back exactly, by name") {
  const std::string path = (std::filesystem::temp_directory_path() / "handsim_signals_test.csv").string();
  {
    std::ofstream out(path);
    out << "time,x[0],\"f,1\",x[1]\n0,0.10000000000000001,2,-3\n0.001,0.2,4.5,1e-3\n";
  }
  const Eigen::MatrixXd table = ReadSignalColumns(path, {"x[1]", "time", "f,1"});
  REQUIRE(table.rows() == 2);
  CHECK(table(0, 0) == -3.0);
  CHECK(table(1, 0) == 1e-3);
  CHECK(table(1, 1) == 0.001);
  CHECK(table(1, 2) == 4.5);
  CHECK_THROWS_WITH(ReadSignalColumns(path, {"y"}),
                    Contains("ReadSignalColumns") && Contains("no column \"y\"") && Contains("x[0]"));
  std::remove(path.c_str());
  CHECK_THROWS_WITH(ReadSignalColumns(path, {"x[0]"}), Contains("cannot open"));
}

TEST_CASE("a signals table saved by a spreadsheet (byte-order mark, CRLF) reads the same") {
  const std::string path =
      (std::filesystem::temp_directory_path() / "handsim_signals_bom_test.csv").string();
  {
    std::ofstream out(path, std::ios::binary);
    out << "\xEF\xBB\xBFtime,x\r\n0,1.5\r\n0.5,-2\r\n";
  }
  const Eigen::MatrixXd table = ReadSignalColumns(path, {"time", "x"});
  std::remove(path.c_str());
  REQUIRE(table.rows() == 2);
  CHECK(table(1, 0) == 0.5);
  CHECK(table(1, 1) == -2.0);
}
