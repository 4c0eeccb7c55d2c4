// The handsim command, run as a real process: exit codes (0 success, 1 simulation failure, 2 bad
// usage or input), the messages that tell a user what to fix, and the files a run writes, checked
// against hand-known truths (the set-point's closed form, the number of log rows at 1 kHz, the PNG
// signature). Also the value parser of --set directly.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run_config.h"

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `handsim <args>` through the shell with stderr folded into stdout; `environment` is
// prefixed as variable assignments ("PATH=/nonexistent").
Outcome Handsim(const std::string& args, const std::string& environment = "") {
  const std::string command =
      environment + " '" + std::string(HANDSIM_EXECUTABLE) + "' " + args + " 2>&1";
  Outcome outcome;
  std::FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[4096];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) outcome.output.append(buffer, n);
  const int status = pclose(pipe);
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return outcome;
}

// A fresh folder per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    char name[] = "/tmp/handsim-cli-test-XXXXXX";
    REQUIRE(mkdtemp(name) != nullptr);
    path_ = name;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream s(text);
  std::string line;
  while (std::getline(s, line)) lines.push_back(line);
  return lines;
}

std::vector<double> ParseCsvRow(const std::string& line) {
  std::vector<double> values;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) {
    size_t used = 0;
    values.push_back(std::stod(cell, &used));
    REQUIRE(used == cell.size());
  }
  return values;
}

bool ProgramInstalled(const char* name) {
  return std::system((std::string("command -v ") + name + " >/dev/null 2>&1").c_str()) == 0;
}

const std::string kFast = " --t-final 0.5 --no-plots";

}  // namespace

TEST_CASE("handsim list names both example diagrams with their duration and integrator") {
  const Outcome r = Handsim("list");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("mass_spring_pid ") != std::string::npos);
  CHECK(r.output.find("mass_spring_pid_discrete") != std::string::npos);
  CHECK(r.output.find("4 s") != std::string::npos);
  CHECK(r.output.find("cvode-bdf") != std::string::npos);
}

TEST_CASE("handsim params lists each parameter with its value, unit and range") {
  const Outcome r = Handsim("params mass_spring_pid");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  bool found_mass = false;
  for (const std::string& line : Lines(r.output)) {
    if (line.rfind("plant.mass ", 0) != 0) continue;
    found_mass = true;
    CHECK(line.find(" 1 ") != std::string::npos);  // the default mass is 1 kg
    CHECK(line.find("kg") != std::string::npos);
    CHECK(line.find("[1e-09, 1e+09]") != std::string::npos);
  }
  CHECK(found_mass);
  CHECK(r.output.find("controller.Tf") != std::string::npos);
}

TEST_CASE("handsim run writes one CSV row per millisecond of the default 4 s, set-point exact") {
  TempDir dir;
  const Outcome r = Handsim("run mass_spring_pid --no-plots --out '" + dir.path().string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::vector<std::string> lines = Lines(ReadFile(dir / "signals.csv"));
  REQUIRE(lines.size() == 4002);
  CHECK(lines[0] == "time,setpoint,position,velocity,force");
  for (size_t i = 1; i < lines.size(); i += 250) {
    const std::vector<double> row = ParseCsvRow(lines[i]);
    REQUIRE(row.size() == 5);
    const double t = row[0];
    CHECK(t == Approx(static_cast<double>(i - 1) * 1e-3).margin(1e-12));
    // The set-point is 0.05 - 0.05 cos(2 pi 0.5 t) by construction of the example.
    CHECK(row[1] == Approx(0.05 - 0.05 * std::cos(M_PI * t)).margin(1e-12));
    for (double v : row) CHECK(std::isfinite(v));
  }
  CHECK(ParseCsvRow(lines.back())[0] == Approx(4.0));
  CHECK(r.output.find("4001 rows") != std::string::npos);
}

TEST_CASE("handsim run records in run.json the parameter values and settings it used") {
  TempDir dir;
  const Outcome r = Handsim(
      "run mass_spring_pid --set plant.mass=2 --set 'controller.Kp = 1500'"
      " --integrator rk4 --fixed-step 5e-4 --out '" +
      dir.path().string() + "'" + kFast);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(ReadFile(dir / "run.json"));
  CHECK(j["diagram"] == "mass_spring_pid");
  CHECK(j["parameters"]["plant.mass"]["value"] == 2.0);
  CHECK(j["parameters"]["plant.mass"]["unit"] == "kg");
  CHECK(j["parameters"]["controller.Kp"]["value"] == 1500.0);
  CHECK(j["parameters"]["plant.stiffness"]["value"] == 100.0);  // untouched default
  CHECK(j["integrator"] == "rk4");
  CHECK(j["fixed_step"] == 5e-4);
  CHECK(j["t_final"] == 0.5);
  CHECK(j["t_reached"].get<double>() == Approx(0.5));
  CHECK(j["ok"] == true);
  CHECK(j["error"] == "");
  // rk4 at 0.5 ms over 0.5 s takes exactly 1000 steps.
  CHECK(j["statistics"]["steps"] == 1000);
  CHECK(j["statistics"].contains("rhs_evaluations"));
  CHECK(j["rows"] == 501);
  CHECK(j["signals"]["force"] == "N");
  CHECK(j["handsim_version"].get<std::string>().find('.') != std::string::npos);
}

TEST_CASE("handsim run takes a YAML run config that --set overrides") {
  TempDir dir;
  WriteFile(dir / "run.yaml",
            "t_final: 0.25\n"
            "integrator: cvode-adams\n"
            "rtol: 1e-7\n"
            "parameters:\n"
            "  plant.mass: 3\n"
            "  plant.damping: 4.5\n");
  const Outcome r = Handsim("run mass_spring_pid --no-plots --config '" + dir / "run.yaml" +
                            "' --set plant.damping=7 --out '" + dir / "out" + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(ReadFile(dir / "out/run.json"));
  CHECK(j["parameters"]["plant.mass"]["value"] == 3.0);
  CHECK(j["parameters"]["plant.damping"]["value"] == 7.0);
  CHECK(j["integrator"] == "cvode-adams");
  CHECK(j["rtol"] == 1e-7);
  CHECK(j["t_final"] == 0.25);
  CHECK(j["statistics"]["steps"].get<long>() > 0);
  CHECK(Lines(ReadFile(dir / "out/signals.csv")).size() == 252);  // header + 0..250 ms
}

TEST_CASE("an unknown parameter path is refused with the closest names and nothing runs") {
  TempDir dir;
  const Outcome r =
      Handsim("run mass_spring_pid --set plant.mas=2 --out '" + dir / "out" + "'" + kFast);
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("closest") != std::string::npos);
  CHECK(r.output.find("plant.mass") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("an out-of-range value is refused naming the unit and the range") {
  TempDir dir;
  const Outcome r =
      Handsim("run mass_spring_pid --set plant.mass=-1 --out '" + dir / "out" + "'" + kFast);
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("kg") != std::string::npos);
  CHECK(r.output.find("[1e-09, 1e+09]") != std::string::npos);
}

TEST_CASE("a value that is not a number, vector or matrix is refused naming the parameter") {
  TempDir dir;
  for (const std::string value : {"abc", "2x", "[1, 2", "[[1, 2], [3]]", "nan", ""}) {
    const Outcome r = Handsim("run mass_spring_pid --set 'plant.mass=" + value + "' --out '" +
                              dir / "out" + "'" + kFast);
    INFO(value << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find("plant.mass") != std::string::npos);
  }
  // A vector where a scalar is declared: the shape is refused.
  const Outcome r =
      Handsim("run mass_spring_pid --set 'plant.mass=[1, 2]' --out '" + dir / "out" + "'" + kFast);
  CHECK(r.exit_code == 2);
  CHECK(r.output.find("1x1") != std::string::npos);
}

TEST_CASE("a run config with an unknown key or malformed YAML is refused naming file and line") {
  TempDir dir;
  WriteFile(dir / "unknown.yaml", "t_final: 0.5\nparameters:\n  plant.mass: 2\nrtoll: 1e-6\n");
  WriteFile(dir / "unknown3.yaml", "t_final: 0.5\nrtol: 1e-6\nmax_stepp: 0.1\n");
  WriteFile(dir / "malformed.yaml", "t_final: 0.5\nintegrator: rk4\n  bad: indent\n");
  WriteFile(dir / "badvalue.yaml", "t_final: 0.5\nparameters:\n  plant.mass: heavy\n");
  // The '{' of line 2 is never closed: yaml-cpp notices at the end, the message names line 2.
  WriteFile(dir / "unclosed.yaml",
            "t_final: 0.5\nparameters: {plant.mass: 2,\n  plant.damping: 1\nintegrator: rk4\n"
            "rtol: 1e-6\natol: 1e-8\n");
  const struct {
    const char* file;
    const char* line;
  } cases[] = {{"unknown.yaml", "line 4"},
               {"unknown3.yaml", "line 3"},
               {"malformed.yaml", "line 3"},
               {"badvalue.yaml", "line 3"},
               {"unclosed.yaml", "line 2, column 13: '{' is never closed"}};
  for (const auto& c : cases) {
    const Outcome r = Handsim("run mass_spring_pid --config '" + dir / c.file + "' --out '" +
                              dir / "out" + "'" + kFast);
    INFO(c.file << ": " << r.output);
    CHECK(r.exit_code == 2);
    CHECK(r.output.find(c.file) != std::string::npos);
    CHECK(r.output.find(c.line) != std::string::npos);
  }
  const Outcome missing = Handsim("run mass_spring_pid --config '" + dir / "none.yaml" +
                                  "' --out '" + dir / "out" + "'" + kFast);
  CHECK(missing.exit_code == 2);
  CHECK(missing.output.find("none.yaml") != std::string::npos);
}

TEST_CASE("an unknown diagram or integrator is refused with what exists") {
  TempDir dir;
  const Outcome diagram = Handsim("run mass_spring --out '" + dir / "out" + "'" + kFast);
  INFO(diagram.output);
  CHECK(diagram.exit_code == 2);
  CHECK(diagram.output.find("mass_spring_pid") != std::string::npos);
  CHECK(Handsim("params nothing").exit_code == 2);
  const Outcome integrator =
      Handsim("run mass_spring_pid --integrator rk5 --out '" + dir / "out" + "'" + kFast);
  INFO(integrator.output);
  CHECK(integrator.exit_code == 2);
  CHECK(integrator.output.find("cvode-bdf") != std::string::npos);
  CHECK(integrator.output.find("euler") != std::string::npos);
  const Outcome tolerance =
      Handsim("run mass_spring_pid --rtol -1 --out '" + dir / "out" + "'" + kFast);
  CHECK(tolerance.exit_code == 2);
  CHECK(tolerance.output.find("rtol") != std::string::npos);
}

TEST_CASE("command-line mistakes exit with 2") {
  CHECK(Handsim("").exit_code == 2);  // no subcommand
  CHECK(Handsim("frobnicate").exit_code == 2);
  CHECK(Handsim("run mass_spring_pid").exit_code == 2);  // no --out
  CHECK(Handsim("run mass_spring_pid --out /tmp/x --no-such-flag").exit_code == 2);
  CHECK(Handsim("run mass_spring_pid --out /tmp/x --t-final soon").exit_code == 2);
  CHECK(Handsim("graph mass_spring_pid").exit_code == 2);  // no -o
  CHECK(Handsim("params").exit_code == 2);
}

TEST_CASE("--help of the program and of each subcommand exits 0 and shows the options") {
  const struct {
    const char* args;
    std::vector<const char*> mentions;
  } cases[] = {
      {"--help", {"list", "params", "graph", "run"}},
      {"list --help", {"--help"}},
      {"params --help", {"diagram"}},
      {"graph --help", {"--output", ".svg"}},
      {"run --help",
       {"--set", "--config", "--t-final", "--integrator", "--rtol", "--atol", "--max-step",
        "--fixed-step", "--out", "--no-plots"}},
  };
  for (const auto& c : cases) {
    const Outcome r = Handsim(c.args);
    INFO(c.args << ": " << r.output);
    CHECK(r.exit_code == 0);
    for (const char* m : c.mentions) CHECK(r.output.find(m) != std::string::npos);
  }
}

TEST_CASE("handsim graph writes DOT, and SVG through Graphviz when it is installed") {
  TempDir dir;
  const Outcome dot = Handsim("graph mass_spring_pid -o '" + dir / "g.dot" + "'");
  INFO(dot.output);
  CHECK(dot.exit_code == 0);
  const std::string text = ReadFile(dir / "g.dot");
  CHECK(text.rfind("digraph", 0) == 0);
  CHECK(text.find("plant") != std::string::npos);
  CHECK(Handsim("graph mass_spring_pid -o '" + dir / "g.png" + "'").exit_code == 2);
  if (ProgramInstalled("dot")) {
    const Outcome svg = Handsim("graph mass_spring_pid -o '" + dir / "g.svg" + "'");
    INFO(svg.output);
    CHECK(svg.exit_code == 0);
    CHECK(ReadFile(dir / "g.svg").find("<svg") != std::string::npos);
  }
  // Only the requested files are left: no temporaries.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    (void)entry;
    ++files;
  }
  CHECK(files == (ProgramInstalled("dot") ? 2 : 1));
}

TEST_CASE("a diverging simulation exits 1 and still writes the rows so far and run.json") {
  TempDir dir;
  // Explicit Euler at 1 ms on a 1 ug mass with Kd = 100 N*s/m is far outside its stability
  // region (|1 - dt Kd / m| >> 1): the state blows up to infinity within a few steps.
  const Outcome r = Handsim(
      "run mass_spring_pid --set plant.mass=1e-9 --integrator euler"
      " --fixed-step 1e-3 --out '" +
      dir.path().string() + "'" + kFast);
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK(r.output.find("simulation failed") != std::string::npos);
  REQUIRE(fs::exists(dir / "signals.csv"));
  const std::vector<std::string> lines = Lines(ReadFile(dir / "signals.csv"));
  CHECK(lines[0] == "time,setpoint,position,velocity,force");
  CHECK(lines.size() < 502);
  const auto j = nlohmann::json::parse(ReadFile(dir / "run.json"));
  CHECK(j["ok"] == false);
  CHECK_FALSE(j["error"].get<std::string>().empty());
  CHECK(j["t_reached"].get<double>() < 0.5);
}

TEST_CASE("without gnuplot a run warns, skips the plots and still succeeds with CSV and JSON") {
  TempDir dir;
  const Outcome r = Handsim("run mass_spring_pid --t-final 0.1 --out '" + dir.path().string() + "'",
                            "PATH=/nonexistent");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(r.output.find("warning") != std::string::npos);
  CHECK(r.output.find("gnuplot") != std::string::npos);
  CHECK(fs::exists(dir / "signals.csv"));
  CHECK(fs::exists(dir / "run.json"));
  CHECK_FALSE(fs::exists(dir / "position.png"));
}

TEST_CASE("without Graphviz an SVG drawing fails with exit 1 and says dot is missing") {
  TempDir dir;
  const Outcome r =
      Handsim("graph mass_spring_pid -o '" + dir / "g.svg" + "'", "PATH=/nonexistent");
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK(r.output.find("dot") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "g.svg"));
}

TEST_CASE("handsim run draws one PNG per signal when gnuplot is installed") {
  if (!ProgramInstalled("gnuplot")) {
    WARN("gnuplot is not installed: plots not tested");
    return;
  }
  TempDir dir;
  const Outcome r =
      Handsim("run mass_spring_pid --t-final 0.5 --out '" + dir.path().string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string png_signature = "\x89PNG\r\n\x1a\n";
  for (const char* signal : {"setpoint", "position", "velocity", "force"}) {
    INFO(signal);
    const std::string png = ReadFile(dir / (std::string(signal) + ".png"));
    CHECK(png.compare(0, png_signature.size(), png_signature) == 0);
  }
}

TEST_CASE("values parse as numbers, columns and row-major matrices, anything else is refused") {
  using handsim::cli::ParseValue;
  auto scalar = ParseValue(" 1e-3 ");
  REQUIRE(scalar);
  CHECK(scalar->rows() == 1);
  CHECK((*scalar)(0, 0) == 1e-3);
  auto column = ParseValue("[1, 2.5, -3]");
  REQUIRE(column);
  CHECK(column->rows() == 3);
  CHECK(column->cols() == 1);
  CHECK((*column)(1, 0) == 2.5);
  auto matrix = ParseValue("[[1,2,3],[4,5,6]]");
  REQUIRE(matrix);
  CHECK(matrix->rows() == 2);
  CHECK(matrix->cols() == 3);
  CHECK((*matrix)(0, 2) == 3);
  CHECK((*matrix)(1, 0) == 4);
  for (const char* bad :
       {"", "abc", "1 2", "[]", "[1,]", "[[1],[2,3]]", "[1, [2]]", "inf", "[1, 2] x", "--1"})
    CHECK_FALSE(ParseValue(bad));
  // FormatValue writes what ParseValue reads, digit for digit.
  const handsim::Matrix m = *ParseValue("[[0.1, -2], [3e-09, 4]]");
  CHECK(handsim::cli::FormatValue(m) == "[[0.1, -2], [3e-09, 4]]");
  CHECK(handsim::cli::ParseValue(handsim::cli::FormatValue(m))->isApprox(m, 0));
}

TEST_CASE("handsim reproduce writes an HTML report with the drawing, plots and key figures") {
  TempDir dir;
  const Outcome r = Handsim("reproduce --only mass_spring_pid --out '" + dir.path().string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string html = ReadFile(dir / "index.html");
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(html.find("</html>") != std::string::npos);
  CHECK(html.find("<h3 id=\"mass_spring_pid\">") != std::string::npos);
  CHECK(html.find("tracking error amplitude after 2 s") != std::string::npos);
  CHECK(fs::exists(dir / "mass_spring_pid/signals.csv"));
  if (ProgramInstalled("dot")) {
    CHECK(html.find("mass_spring_pid/diagram.svg") != std::string::npos);
    CHECK(ReadFile(dir / "mass_spring_pid/diagram.svg").find("<svg") != std::string::npos);
  }
  if (ProgramInstalled("gnuplot")) CHECK(fs::exists(dir / "mass_spring_pid/position.png"));
  const Outcome unknown = Handsim("reproduce --only nope --out '" + dir.path().string() + "'");
  CHECK(unknown.exit_code == 2);
  CHECK(unknown.output.find("unknown diagram 'nope'") != std::string::npos);
}

TEST_CASE("handsim reproduce lists a paper's claims with the verdicts its runs computed") {
  // teaching_fig2's four wiggle phases each check Fig 3's claim for their frequency: in the
  // 2-10 Hz band the stiffness falls, outside it does not (3 and 6 Hz in, 12 and 1 Hz out).
  TempDir dir;
  const Outcome r = Handsim("reproduce --only teaching_fig2 --out '" + dir.path().string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string html = ReadFile(dir / "index.html");
  const size_t claims = html.find("<h3>Claims</h3>");
  REQUIRE(claims != std::string::npos);
  CHECK(claims < html.find("<h3 id=\"teaching_fig2\">"));  // before the runs it summarises
  const std::string table = html.substr(claims, html.find("</table>", claims) - claims);
  auto count = [&](const std::string& what) {
    int n = 0;
    for (size_t at = table.find(what); at != std::string::npos; at = table.find(what, at + 1)) ++n;
    return n;
  };
  CHECK(count("inside the 2-10 Hz band softens") == 2);
  CHECK(count("outside the 2-10 Hz band leaves") == 2);
  CHECK(count("<a href=\"#teaching_fig2\">") == 4);
  CHECK(count(">holds<") == 4);  // the verdicts the run computed (teaching_fig2_test)
  // At a glance: the paper's counts, on the page (ahead of the paper's section) and printed.
  CHECK(html.find("<td>004</td><td>4 hold, 0 do not hold, 0 not reproducible</td>") < claims);
  CHECK(r.output.find("paper 004: 4 hold, 0 do not hold, 0 not reproducible") != std::string::npos);
  // An example makes no claims: no claims table.
  TempDir example;
  REQUIRE(Handsim("reproduce --only mass_spring_pid --out '" + example.path().string() + "'")
              .exit_code == 0);
  CHECK(ReadFile(example / "index.html").find("Claims") == std::string::npos);
}

TEST_CASE("handsim batch runs an example spec and its summary has one row per run") {
  TempDir dir;
  const Outcome r = Handsim("batch " + std::string(HANDSIM_SOURCE_DIR) +
                            "/examples/batch/mass_spring_grid.yaml --threads 2 --no-progress "
                            "--out '" +
                            dir.path().string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::vector<std::string> lines = Lines(ReadFile(dir / "summary.csv"));
  REQUIRE(lines.size() == 7);  // header + 3 masses x 2 gains
  CHECK(lines[0].rfind("run,plant.mass,controller.Kp,", 0) == 0);
  for (size_t i = 1; i < lines.size(); ++i) CHECK(lines[i].find(",ok,") != std::string::npos);
}

namespace {

// A fake gnuplot ahead of the real one on PATH: it draws as gnuplot does, then cuts every plot it
// wrote to 100 bytes, as a disk that filled up while gnuplot wrote would (gnuplot still exits 0).
std::string TruncatingGnuplot(const TempDir& bin, const std::string& plots_dir) {
  const std::string script = bin / "gnuplot";
  WriteFile(script,
            "#!/bin/sh\n"
            "PATH=" +
                std::string(std::getenv("PATH")) +
                " gnuplot \"$@\" || exit $?\n"
                "for f in '" +
                plots_dir +
                "'/.tmp-*.png; do truncate -s 100 \"$f\"; done\n"
                "exit 0\n");
  fs::permissions(script, fs::perms::owner_all);
  return "PATH='" + bin.path().string() + "':\"$PATH\"";
}

}  // namespace

TEST_CASE("a plot cut short by a full disk is an error naming the file, and no plot is left") {
  if (!ProgramInstalled("gnuplot") || !ProgramInstalled("truncate")) {
    WARN("gnuplot or truncate is not installed: not tested");
    return;
  }
  TempDir dir, bin;
  const Outcome r = Handsim("run mass_spring_pid --t-final 0.1 --out '" + dir.path().string() + "'",
                            TruncatingGnuplot(bin, dir.path().string()));
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("setpoint.png") && Catch::Contains("incomplete"));
  for (const auto& entry : fs::directory_iterator(dir.path()))
    CHECK(entry.path().extension() != ".png");  // neither a truncated plot nor a temporary
  // The data are kept.
  CHECK(Lines(ReadFile(dir / "signals.csv")).size() == 102);
  CHECK(nlohmann::json::parse(ReadFile(dir / "run.json"))["end"] == "completed");
}

TEST_CASE("a rerun into a run's folder removes what the previous run wrote and this one did not") {
  if (!ProgramInstalled("gnuplot")) {
    WARN("gnuplot is not installed: not tested");
    return;
  }
  TempDir dir;
  REQUIRE(
      Handsim("run mass_spring_pid --t-final 0.1 --out '" + dir.path().string() + "'").exit_code ==
      0);
  REQUIRE(fs::exists(dir / "position.png"));
  WriteFile(dir / "notes.txt", "mine");
  const Outcome r =
      Handsim("run mass_spring_pid --t-final 0.1 --no-plots --out '" + dir.path().string() + "'");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(fs::exists(dir / "position.png"));
  CHECK_FALSE(fs::exists(dir / "plots.gp"));
  CHECK(fs::exists(dir / "signals.csv"));
  CHECK(ReadFile(dir / "notes.txt") == "mine");  // not written by a run: left alone
  const auto files = nlohmann::json::parse(ReadFile(dir / "run.json"))["files"];
  CHECK(files == nlohmann::json::array({"signals.csv", "run.json"}));
}

TEST_CASE("an output folder that cannot be written is refused with 2 before anything runs") {
  // /proc/self is a folder in which nobody, root included, can create a file.
  const Outcome r = Handsim("run mass_spring_pid --out /proc/self --no-plots");
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("cannot write in the output folder '/proc/self'"));
  CHECK(r.output.find("steps") == std::string::npos);  // no run summary: nothing simulated
}

TEST_CASE("durations the clock cannot step through are refused with 2") {
  for (const char* t : {"1e-14", "1e300", "0", "-1", "inf"}) {
    INFO(t);
    const Outcome r = Handsim(std::string("run mass_spring_pid --out /tmp/x --t-final ") + t);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Catch::Contains("t_final must be between 1e-09 s and 1e+09 s"));
  }
}

TEST_CASE("messages stay short and name the closest command") {
  const Outcome threads = Handsim("batch spec.yaml --threads -1");
  CHECK(threads.exit_code == 2);
  CHECK(threads.output.size() < 300);  // no 309-digit range
  CHECK_THAT(threads.output, Catch::Contains("4096"));
  const Outcome typo = Handsim("runn mass_spring_pid");
  CHECK(typo.exit_code == 2);
  CHECK_THAT(typo.output, Catch::Contains("unknown command 'runn'; did you mean 'run'?"));
  const Outcome long_name = Handsim("params " + std::string(100000, 'x'));
  CHECK(long_name.exit_code == 2);
  CHECK(long_name.output.size() < 1000);
  CHECK_THAT(long_name.output, Catch::Contains("(100000 characters)"));
}

TEST_CASE("Ctrl-C during a run keeps the rows so far, says so in run.json and exits 130") {
  TempDir dir;
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    const std::string out = dir.path().string();
    execl(HANDSIM_EXECUTABLE, "handsim", "run", "mass_spring_pid", "--t-final", "1e5", "--no-plots",
          "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const auto j = nlohmann::json::parse(ReadFile(dir / "run.json"));
  CHECK(j["end"] == "interrupted");
  CHECK(j["ok"] == false);
  const double t = j["t_reached"].get<double>();
  CHECK(t > 0);
  CHECK(t < 1e5);
  // One row per millisecond up to where it stopped, plus the state it stopped in.
  const auto rows = static_cast<double>(Lines(ReadFile(dir / "signals.csv")).size() - 1);
  CHECK(rows == Approx(std::floor(t / 1e-3) + 2).margin(1));
}

TEST_CASE("a run past its wall-time limit ends as a failure that keeps its log") {
  TempDir dir;
  const Outcome r = Handsim("run mass_spring_pid --t-final 1e5 --timeout 0.5 --no-plots --out '" +
                            dir.path().string() + "'");
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("timed out: the wall-time limit of 0.5 s"));
  const auto j = nlohmann::json::parse(ReadFile(dir / "run.json"));
  CHECK(j["end"] == "timed out");
  CHECK(j["ok"] == false);
  CHECK(j["wall_time"].get<double>() < 5);
  CHECK(Lines(ReadFile(dir / "signals.csv")).size() > 2);
}

TEST_CASE("the command gives a run a step budget unless one is set") {
  TempDir dir;
  REQUIRE(Handsim("run mass_spring_pid --out '" + dir.path().string() + "'" + kFast).exit_code ==
          0);
  CHECK(nlohmann::json::parse(ReadFile(dir / "run.json"))["max_steps"] == 100000000);
  REQUIRE(Handsim("run mass_spring_pid --max-steps 0 --out '" + dir.path().string() + "'" + kFast)
              .exit_code == 0);
  CHECK(nlohmann::json::parse(ReadFile(dir / "run.json"))["max_steps"] == 0);
  // A step budget too small for the run: a failure naming the limit, with the rows so far.
  const Outcome r = Handsim(
      "run mass_spring_pid --integrator rk4 --fixed-step 1e-4 --max-steps "
      "100 --out '" +
      dir.path().string() + "'" + kFast);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("max_steps = 100"));
}

TEST_CASE("a log that cannot fit in memory is refused before anything runs") {
  // mass_spring_pid logs 4 signals every 1 ms: 1e9 s is 1e12 rows of 40 bytes, 40 TB.
  const Outcome r = Handsim("run mass_spring_pid --t-final 1e9 --no-plots --out /tmp/x");
  INFO(r.output);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("would take 40000 GB") && Catch::Contains("--t-final"));
}

TEST_CASE("run configs: a key twice, a second document, a folder, a bad parameter's line") {
  TempDir dir;
  auto run_with = [&](const std::string& config_text) {
    WriteFile(dir / "run.yaml", config_text);
    return Handsim("run mass_spring_pid --config '" + dir / "run.yaml" + "' --out '" + dir / "out" +
                   "'" + kFast);
  };
  Outcome r = run_with("t_final: 0.1\nrtol: 1e-6\nt_final: 0.2\n");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("run.yaml, line 3: 't_final' is given twice"));
  r = run_with("parameters:\n  plant.mass: 2\n  plant.mass: 3\n");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("line 3: 'plant.mass' is given twice in 'parameters'"));
  r = run_with("t_final: 0.1\n---\nt_final: 0.2\n");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("a second YAML document"));
  r = run_with("parameters:\n  plant.mass: 2\n  plant.masss: 3\n");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("run.yaml, line 3: unknown parameter 'plant.masss'"));
  r = run_with("parameters:\n  plant.mass: -2\n");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("run.yaml, line 2: parameter 'plant.mass'"));
  r = Handsim("run mass_spring_pid --config '" + dir.path().string() + "' --out '" + dir / "out" +
              "'" + kFast);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("is a folder, not a YAML file"));
  r = Handsim("batch '" + dir.path().string() + "' --no-progress");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Catch::Contains("a folder, not a batch spec"));
}
