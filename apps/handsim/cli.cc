#include "cli.h"

#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "artifacts.h"
#include "analysis/batch.h"
#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "external_tools.h"
#include "framework/parameter_paths.h"
#include "framework/simulator.h"
#include "framework/simulator_config.h"
#include "reproduce.h"
#include "run_config.h"

#ifndef HANDSIM_VERSION
#define HANDSIM_VERSION "unknown"
#endif

namespace handsim::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The handsim command's step budget when nothing else sets one: about 1e8 steps is minutes to
// hours of wall time for the registered diagrams, far beyond any of their runs (the longest,
// bolt_insertion_bullet, takes ~4e4).
constexpr long kDefaultMaxSteps = 100'000'000;

// The index of max_steps in SimulatorConfigFields().
std::size_t MaxStepsField() {
  const auto& fields = SimulatorConfigFields();
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (std::string(fields[i].key) == "max_steps") return i;
  throw std::logic_error("SimulatorConfigFields() has no max_steps");
}

// The memory this machine has free [bytes] (MemAvailable), or 0 if unknown.
double AvailableMemory() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024;
  return 0;
}

// More worker threads than this is a typo, not a machine.
constexpr int kMostThreads = 4096;

// Bad input found after the command line parsed (a value, a file, a name): exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string ShortNumber(double x) { return FormatValue(Matrix::Constant(1, 1, x)); }

// For messages: 6 significant digits ("0.049", not "0.04900000000000004").
std::string Display(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

// Columns padded to their widest cell; the last column is not padded.
std::string FormatTable(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> widths;
  for (const auto& row : rows) {
    if (widths.size() < row.size()) widths.resize(row.size(), 0);
    for (size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  std::string text;
  for (const auto& row : rows) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(widths[c] - row[c].size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    text += line + '\n';
  }
  return text;
}

// ---- list, params, graph ----------------------------------------------------------------------

int ListCommand(std::ostream& out) {
  std::vector<std::vector<std::string>> rows{{"DIAGRAM", "DURATION", "INTEGRATOR", "DESCRIPTION"}};
  for (const DiagramEntry& e : BuiltinDiagrams().entries())
    rows.push_back({e.name, ShortNumber(e.duration) + " s", e.simulator.integrator, e.description});
  out << FormatTable(rows);
  const auto& studies = BuiltinDiagrams().studies();
  if (!studies.empty()) {
    std::vector<std::vector<std::string>> study_rows{
        {"STUDY (handsim reproduce --only)", "PAPER", "DESCRIPTION"}};
    for (const StudyEntry& s : studies) study_rows.push_back({s.name, s.paper, s.description});
    out << '\n' << FormatTable(study_rows);
  }
  return kExitOk;
}

int ParamsCommand(const std::string& diagram, std::ostream& out) {
  const PreparedDiagram prepared(BuiltinDiagrams().Find(diagram));
  std::vector<std::vector<std::string>> rows{
      {"PARAMETER", "VALUE", "UNIT", "RANGE", "DESCRIPTION"}};
  for (const ParameterInfo& p : prepared.parameters())
    rows.push_back({p.path, FormatValue(p.spec->default_value), p.spec->unit, p.spec->RangeText(),
                    p.spec->description});
  out << FormatTable(rows);
  return kExitOk;
}

int GraphCommand(const std::string& diagram, const std::string& output, std::ostream& out) {
  const std::string extension = fs::path(output).extension().string();
  if (extension != ".dot" && extension != ".svg")
    throw UsageError("graph: the output file must end in .dot or .svg, not '" + output + "'");
  const PreparedDiagram prepared(BuiltinDiagrams().Find(diagram));
  WriteDrawing(prepared.model(), output);
  out << "wrote " << output << '\n';
  return kExitOk;
}

// ---- run --------------------------------------------------------------------------------------

struct RunOptions {
  std::string diagram;
  std::vector<std::string> sets;
  std::string config;
  double t_final = 0;
  /// One text per SimulatorConfigFields() entry, with the option that sets it.
  std::vector<std::string> simulator_texts = std::vector<std::string>(SimulatorConfigFields().size());
  std::vector<CLI::Option*> simulator_options;
  std::string out_dir;
  bool no_plots = false;
  bool full_duration = false;
  double timeout = 0;
  // The options given on the command line, which override the run config.
  CLI::Option* t_final_option = nullptr;
};

bool Given(const CLI::Option* option) { return option != nullptr && option->count() > 0; }

// The durations a run may have. Below 1 ns a run ends before its first step (the simulator
// treats event times that close as reached); above 1e9 s (31.7 years) the clock's resolution,
// 2.2e-16 t, exceeds 1e-4 of a 1 kHz controller's period, so sampled blocks no longer run at
// their times.
constexpr double kShortestDuration = 1e-9, kLongestDuration = 1e9;

void CheckDuration(double t_final) {
  if (!(t_final >= kShortestDuration && t_final <= kLongestDuration))
    throw UsageError("t_final must be between " + ShortNumber(kShortestDuration) + " s and " +
                     ShortNumber(kLongestDuration) + " s, not " + ShortNumber(t_final) +
                     " s (the simulator's clock cannot represent steps of that run)");
}

// The request a run is made with: the diagram's defaults, then the run config, then the command
// line. Everything is checked here so that nothing runs (and nothing is written) on bad input.
RunRequest BuildRequest(const RunOptions& o, const PreparedDiagram& prepared) {
  RunSettings settings;
  if (!o.config.empty()) settings = LoadRunConfig(o.config);
  // The config's parameters are checked here, where a message can still name its file and line.
  for (std::size_t i = 0; i < settings.parameters.size(); ++i) {
    try {
      CheckParameterValue(FindParameter(prepared.parameters(), settings.parameters[i].path),
                          settings.parameters[i].value);
    } catch (const DiagramError& e) {
      throw UsageError(settings.parameter_places[i] + ": " + e.what());
    }
  }
  std::vector<ParameterAssignment> sets;
  for (const std::string& s : o.sets) sets.push_back(ParseAssignment(s));

  RunRequest request = prepared.DefaultRequest();
  request.parameters = MergeAssignments(std::move(settings.parameters), sets);
  SimulatorConfig& sim = request.simulator;
  if (settings.t_final) request.t_final = *settings.t_final;
  for (const auto& [field, text] : settings.simulator) field->Set(&sim, text);
  if (Given(o.t_final_option)) request.t_final = o.t_final;
  const auto& fields = SimulatorConfigFields();
  for (size_t i = 0; i < fields.size(); ++i) {
    if (!Given(o.simulator_options[i])) continue;
    try {
      fields[i].Set(&sim, o.simulator_texts[i]);
    } catch (const DiagramError& e) {
      throw UsageError(e.what());
    }
  }
  request.use_stop_condition = !o.full_duration;
  CheckDuration(request.t_final);
  // A budget, so that a run that would take hours stops with a message: the default step limit
  // unless the diagram, the config or the command line gives one (0 there means none).
  const bool steps_given =
      sim.max_steps > 0 ||
      std::any_of(settings.simulator.begin(), settings.simulator.end(),
                  [](const auto& setting) { return std::string(setting.first->key) == "max_steps"; }) ||
      Given(o.simulator_options[MaxStepsField()]);
  if (!steps_given) sim.max_steps = kDefaultMaxSteps;
  if (!(o.timeout >= 0) || !std::isfinite(o.timeout))
    throw UsageError("--timeout must be a wall time >= 0 s (0: no limit), not " +
                     ShortNumber(o.timeout));
  request.timeout = o.timeout;
  for (const ParameterAssignment& a : request.parameters)
    CheckParameterValue(FindParameter(prepared.parameters(), a.path), a.value);
  return request;
}

nlohmann::ordered_json ValueJson(const Matrix& value) {
  if (value.size() == 1) return value(0, 0);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < value.rows(); ++r) {
    if (value.cols() == 1) {
      rows.push_back(value(r, 0));
      continue;
    }
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index c = 0; c < value.cols(); ++c) row.push_back(value(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

// Why a run ended, for run.json and the summary line.
std::string EndOf(const RunResult& result) {
  if (result.interrupted) return "interrupted";
  if (result.timed_out) return "timed out";
  if (!result.ok) return "failed";
  return result.stopped ? "stopped" : "completed";
}

std::string RunJson(const PreparedDiagram& prepared, const RunRequest& request,
                    const RunResult& result, double wall_time,
                    const std::vector<std::string>& files) {
  nlohmann::ordered_json j;
  j["handsim_version"] = HANDSIM_VERSION;
  j["diagram"] = prepared.entry().name;
  nlohmann::ordered_json parameters = nlohmann::ordered_json::object();
  for (size_t i = 0; i < result.parameters.size(); ++i) {
    const ParameterInfo& p = result.parameters[i];
    parameters[p.path] = {{"value", ValueJson(result.parameter_values[i])}, {"unit", p.spec->unit}};
  }
  j["parameters"] = std::move(parameters);
  const SimulatorConfig& sim = request.simulator;
  for (const SimulatorConfigField& f : SimulatorConfigFields()) {
    switch (f.kind) {
      case SimulatorConfigField::Kind::kName:
        j[std::string(f.key)] = sim.*f.name;
        break;
      case SimulatorConfigField::Kind::kReal:
        j[std::string(f.key)] = sim.*f.real;
        break;
      case SimulatorConfigField::Kind::kCount:
        j[std::string(f.key)] = sim.*f.count;
        break;
    }
  }
  j["t_final"] = request.t_final;
  j["t_reached"] = result.t_reached;
  j["stopped"] = result.stopped;
  j["stop_condition"] = result.stopped ? prepared.entry().stop.description : "";
  j["end"] = EndOf(result);
  j["ok"] = result.ok && !result.interrupted;
  j["error"] = result.error;
  const SimulatorStatistics& s = result.statistics;
  j["statistics"] = {{"steps", s.steps},
                     {"rhs_evaluations", s.rhs_evaluations},
                     {"jacobian_rhs_evaluations", s.jacobian_rhs_evaluations},
                     {"jacobian_evaluations", s.jacobian_evaluations},
                     {"root_evaluations", s.root_evaluations},
                     {"discrete_updates", s.discrete_updates},
                     {"unrestricted_updates", s.unrestricted_updates},
                     {"publishes", s.publishes},
                     {"witness_triggers", s.witness_triggers},
                     {"integrator_restarts", s.integrator_restarts},
                     {"wall_time", s.wall_time}};
  nlohmann::ordered_json signals = nlohmann::ordered_json::object();
  for (const std::string& name : result.log.columns) signals[name] = UnitOf(prepared.entry(), name);
  j["signals"] = std::move(signals);
  j["rows"] = result.log.rows();
  j["wall_time"] = wall_time;
  j["files"] = files;  // what this run wrote; the next run into the folder removes the rest
  return j.dump(2) + '\n';
}

// Set by SIGINT while a run simulates: the run ends at its next step and keeps its log.
std::atomic<bool> g_interrupted{false};
void OnRunInterrupt(int) { g_interrupted.store(true); }

// SIGINT (and SIGTERM) set g_interrupted while this lives; the previous handlers come back after.
class InterruptHandler {
 public:
  InterruptHandler() {
    g_interrupted.store(false);
    struct sigaction action {};
    action.sa_handler = OnRunInterrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &previous_int_);
    sigaction(SIGTERM, &action, &previous_term_);
  }
  ~InterruptHandler() {
    sigaction(SIGINT, &previous_int_, nullptr);
    sigaction(SIGTERM, &previous_term_, nullptr);
  }
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

 private:
  struct sigaction previous_int_ {}, previous_term_ {};
};

// The output folder, created and known writable before anything is simulated.
void PrepareOutputFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw UsageError("cannot create the output folder '" + dir.string() +
                     "': " + (ec ? ec.message() : std::string("not a folder")));
  const fs::path probe = dir / (".handsim-write-test-" + std::to_string(::getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr)
    throw UsageError("cannot write in the output folder '" + dir.string() +
                     "': " + std::strerror(errno) + "; choose another --out");
  std::fclose(f);
  fs::remove(probe, ec);
}

// The files the previous run into `dir` wrote (run.json's "files"); none when it is not a run's.
std::vector<std::string> PreviousRunFiles(const fs::path& dir) {
  std::ifstream in(dir / "run.json");
  if (!in) return {};
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    std::vector<std::string> files;
    if (j.contains("files"))
      for (const auto& f : j.at("files")) files.push_back(f.get<std::string>());
    return files;
  } catch (const std::exception&) {
    return {};
  }
}

int RunCommand(const RunOptions& o, std::ostream& out, std::ostream& err) {
  const Clock::time_point start = Clock::now();
  const PreparedDiagram prepared(BuiltinDiagrams().Find(o.diagram));
  RunRequest request = BuildRequest(o, prepared);

  // A log that cannot fit is refused before it is simulated (it is held, then copied once).
  const double log_bytes = EstimatedLogBytes(request.t_final, prepared.entry().log_period,
                                             prepared.signal_names().size());
  const double available = AvailableMemory();
  if (available > 0 && 2 * log_bytes > available)
    throw UsageError("the log of " + ShortNumber(request.t_final) + " s would take " +
                     Display(log_bytes / 1e9) + " GB (" +
                     std::to_string(prepared.signal_names().size()) + " signals every " +
                     ShortNumber(prepared.entry().log_period) +
                     " s), twice that while it is written, and " + Display(available / 1e9) +
                     " GB are free: give a shorter --t-final");

  const fs::path dir(o.out_dir);
  PrepareOutputFolder(dir);
  const std::vector<std::string> previous_files = PreviousRunFiles(dir);

  RunResult result;
  {
    const InterruptHandler interrupts;
    request.interrupt = &g_interrupted;
    // Progress on a terminal, for runs longer than a few seconds.
    bool progress_shown = false;
    if (isatty(STDERR_FILENO)) {
      const double t_final = request.t_final;
      request.progress = [&err, &progress_shown, start, t_final](double t) {
        if (Clock::now() - start < std::chrono::seconds(2)) return;
        err << "\rhandsim run: t = " << Display(t) << " s of " << Display(t_final) << " s ("
            << static_cast<int>(100 * t / t_final) << " %)   " << std::flush;
        progress_shown = true;
      };
    }
    result = prepared.Run(request);
    if (progress_shown) err << '\n';
  }
  std::vector<std::string> files = {"signals.csv", "run.json"};
  result.log.WriteCsv((dir / "signals.csv").string());
  bool plotted = false;
  std::string plot_error;
  if (!result.ok) {
    err << "handsim run: simulation failed at t = " << Display(result.t_reached)
        << " s: " << result.error << '\n';
  } else if (result.interrupted) {
    err << "handsim run: interrupted at t = " << Display(result.t_reached) << " s; the "
        << result.log.rows() << " rows logged so far are in " << (dir / "signals.csv").string()
        << '\n';
  } else if (!o.no_plots && result.log.rows() > 0) {
    try {
      plotted = WritePlots(prepared.entry(), result.log, dir, "handsim run", err);
    } catch (const std::exception& e) {
      plot_error = e.what();  // reported after run.json is written: the data are kept
    }
  }
  if (plotted) {
    files.push_back("plots.gp");
    for (const std::string& f : PlotFileNames(prepared.entry(), result.log)) files.push_back(f);
  }
  const double run_wall_time = std::chrono::duration<double>(Clock::now() - start).count();
  WriteFileAtomically((dir / "run.json").string(),
                      RunJson(prepared, request, result, run_wall_time, files));
  // The folder is this run's: what the previous run wrote and this one did not goes (no stale
  // plots beside new signals). Only files the previous run.json names are touched.
  for (const std::string& f : previous_files) {
    if (std::find(files.begin(), files.end(), f) != files.end()) continue;
    if (f.find('/') != std::string::npos || f.empty() || f[0] == '.') continue;
    std::error_code ignored;
    fs::remove(dir / f, ignored);
  }
  const double wall_time = std::chrono::duration<double>(Clock::now() - start).count();
  std::ostringstream summary;
  summary.precision(3);
  summary << prepared.entry().name << ": "
          << (result.interrupted ? "INTERRUPTED" : result.ok ? "ok" : "FAILED") << ", "
          << result.log.rows() << " rows, " << result.statistics.steps
          << " steps, t = " << Display(result.t_reached) << " s"
          << (result.stopped ? " (stopped: " + prepared.entry().stop.description + ")" : "") << ", "
          << std::fixed << wall_time * 1e3 << " ms wall, output in " << o.out_dir << '\n';
  out << summary.str();
  if (!plot_error.empty()) {
    err << "handsim run: error: " << plot_error << '\n';
    return kExitFailure;
  }
  if (result.interrupted) return kExitInterrupted;
  return result.ok ? kExitOk : kExitFailure;
}

// ---- the command line -------------------------------------------------------------------------

std::string DiagramNames() {
  std::string names;
  for (const DiagramEntry& e : BuiltinDiagrams().entries())
    names += (names.empty() ? "" : ", ") + e.name;
  return names;
}

}  // namespace

const char* Version() { return HANDSIM_VERSION; }

int Main(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app("handsim " HANDSIM_VERSION
               ": block-diagram simulation of robot hands. Lists, describes, draws and runs the "
               "registered diagrams.",
               "handsim");
  app.set_version_flag("--version", HANDSIM_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 simulation failure (or I/O error), 2 bad usage or bad input, 3 "
      "batch done with failed runs, 130 interrupted (Ctrl-C).");

  CLI::App* list = app.add_subcommand("list",
                                      "List the registered diagrams: name, default "
                                      "duration, integrator and description");

  std::string params_diagram;
  CLI::App* params = app.add_subcommand(
      "params",
      "List every parameter of a diagram: dotted path, default value, unit, range and "
      "description");
  params->add_option("diagram", params_diagram, "Diagram name (" + DiagramNames() + ")")
      ->required();

  std::string graph_diagram;
  std::string graph_output;
  CLI::App* graph = app.add_subcommand(
      "graph",
      "Draw a diagram's blocks and connections as Graphviz DOT (.dot) or SVG (.svg, "
      "needs Graphviz dot)");
  graph->add_option("diagram", graph_diagram, "Diagram name (" + DiagramNames() + ")")->required();
  graph->add_option("-o,--output", graph_output, "Output file, FILE.dot or FILE.svg")->required();

  RunOptions run_options;
  CLI::App* run = app.add_subcommand(
      "run",
      "Simulate a diagram once; writes signals.csv, run.json and one PNG plot per logged "
      "signal (<signal>.png, with gnuplot) into the output folder");
  run->add_option("diagram", run_options.diagram, "Diagram name (" + DiagramNames() + ")")
      ->required();
  run->add_option("--set", run_options.sets,
                  "Set a parameter: path=value, where value is a number (2.5, 1e-3), a vector "
                  "\"[1, 2, 3]\" or a matrix \"[[1, 2], [3, 4]]\"; repeatable; overrides --config")
      ->allow_extra_args(false);
  std::string config_keys = "parameters (map path -> value), t_final";
  for (const SimulatorConfigField& f : SimulatorConfigFields())
    config_keys += ", " + std::string(f.key);
  run->add_option("--config", run_options.config, "YAML run config with keys " + config_keys);
  run_options.t_final_option = run->add_option("--t-final", run_options.t_final,
                                               "Simulated time [s] (default: the diagram's)");
  // One option per simulator setting, from the one field list (default: the diagram's).
  for (size_t i = 0; i < SimulatorConfigFields().size(); ++i) {
    const SimulatorConfigField& f = SimulatorConfigFields()[i];
    std::string option = "--" + std::string(f.key);
    std::replace(option.begin(), option.end(), '_', '-');
    std::string help = std::string(f.description);
    help[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(help[0])));
    run_options.simulator_options.push_back(
        run->add_option(option, run_options.simulator_texts[i], help + ": " + f.Range()));
  }
  run->add_option("-o,--out", run_options.out_dir, "Output folder (created if needed)")->required();
  run->add_flag("--no-plots", run_options.no_plots, "Do not draw plots (faster)");
  run->add_option("--timeout", run_options.timeout,
                  "Wall-time limit [s]: the run ends there as a failure that keeps its log "
                  "(default 0: none; the step limit --max-steps defaults to 1e8)");
  run->add_flag("--full-duration", run_options.full_duration,
                "Simulate to t_final even when the diagram's stop condition (e.g. bolt_insertion: "
                "the strategy is done) ends the run earlier");

  std::string reproduce_out, reproduce_only;
  CLI::App* reproduce = app.add_subcommand(
      "reproduce",
      "Run every registered paper reproduction (and example) with its defaults and write "
      "OUT/index.html: per diagram its drawing, plots and key figures next to the paper's");
  reproduce->add_option("-o,--out", reproduce_out, "Output folder (created if needed)")->required();
  reproduce->add_option("--only", reproduce_only, "Run only this diagram or study");

  batch::BatchOptions batch_options;
  CLI::App* batch_command = app.add_subcommand(
      "batch",
      "Run a batch of simulations from a YAML spec (grid sweep and/or Monte Carlo sample of "
      "parameters, metrics per run) on a thread pool, or over MPI ranks under mpirun; writes "
      "OUT/summary.csv, resumes an interrupted batch");
  batch_command->add_option("spec", batch_options.spec_path, "Batch spec (YAML)")->required();
  batch_command->add_option("-o,--out", batch_options.out_dir,
                            "Output folder (default: the spec's 'out')");
  batch_command
      ->add_option("--threads", batch_options.threads, "Worker threads (default 0: all cores)")
      ->check(CLI::Range(0, kMostThreads));
  batch_command->add_flag("--retry-failed", batch_options.retry_failed,
                          "Run again the runs that failed in an earlier try of this batch (e.g. "
                          "after a full disk was freed); their new rows replace the old");
  bool no_progress = false;
  batch_command->add_flag("--no-progress", no_progress, "Print no progress");

  // A mistyped command: name the closest (CLI11 would say only that a subcommand is required).
  if (argc >= 2 && argv[1][0] != '-') {
    std::vector<std::string> commands;
    for (const CLI::App* c : app.get_subcommands({})) commands.push_back(c->get_name());
    if (std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
      std::string names;
      for (const std::string& c : commands) names += (names.empty() ? "" : ", ") + c;
      err << "handsim: unknown command '" << ShortenForMessage(argv[1]) << "'; did you mean '"
          << ClosestNames(argv[1], commands, 1).front() << "'? (commands: " << names
          << "; handsim --help)\n";
      return kExitUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? kExitOk : kExitUsage;
  }

  const char* command = "handsim";
  try {
    if (list->parsed()) {
      command = "handsim list";
      return ListCommand(out);
    }
    if (params->parsed()) {
      command = "handsim params";
      return ParamsCommand(params_diagram, out);
    }
    if (graph->parsed()) {
      command = "handsim graph";
      return GraphCommand(graph_diagram, graph_output, out);
    }
    if (run->parsed()) {
      command = "handsim run";
      return RunCommand(run_options, out, err);
    }
    if (reproduce->parsed()) {
      command = "handsim reproduce";
      return ReproduceCommand(reproduce_out, reproduce_only, out, err);
    }
    if (batch_command->parsed()) {
      batch_options.progress = !no_progress;
      return batch::RunBatch(batch_options);
    }
  } catch (const DiagramError& e) {
    err << command << ": error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const UsageError& e) {
    err << command << ": error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    err << command << ": error: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitUsage;
}

}  // namespace handsim::cli
