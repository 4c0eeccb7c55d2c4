// Running a registered diagram: the diagram is built once, wrapped with a Logger of its exported
// outputs, and simulated any number of times -- from any number of threads at once, each run with
// a Context of its own -- with parameters set by dotted path.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "blocks/sinks/logger.h"
#include "diagrams/registry.h"
#include "framework/parameter_paths.h"

namespace handsim {

struct RunRequest {
  std::vector<ParameterAssignment> parameters;  ///< applied all or nothing
  double t_final = 0;                           ///< [s]; <= 0 uses the entry's duration
  SimulatorConfig simulator;
  /// false: ignore the entry's stop condition and simulate to t_final.
  bool use_stop_condition = true;
  /// When not null, the run ends after the first step or event at which it is true (Ctrl-C):
  /// the result keeps the log so far, with `interrupted` set.
  const std::atomic<bool>* interrupt = nullptr;
  /// [s] of wall time; > 0: the run ends after the first step or event past it, as a failure
  /// ("timed out") that keeps the log so far. 0: no limit.
  double timeout = 0;
  /// When set, called with the simulated time [s] about every `progress_interval` s of wall time
  /// (for a progress line on a terminal).
  std::function<void(double)> progress;
  double progress_interval = 0.5;  ///< [s] of wall time
};

struct RunResult {
  bool ok = false;
  std::string error;  ///< what went wrong when !ok (the run's exception message)
  SignalLog log;      ///< what was logged up to the end or the failure
  SimulatorStatistics statistics;
  double t_reached = 0;
  bool stopped = false;                   ///< ended before t_final by the entry's stop condition
  bool interrupted = false;               ///< ended by RunRequest::interrupt
  bool timed_out = false;                 ///< ended by RunRequest::timeout (then !ok)
  std::vector<ParameterInfo> parameters;  ///< every parameter, for reporting values used
  std::vector<Matrix> parameter_values;   ///< the value of each, as used
};

class PreparedDiagram {
 public:
  explicit PreparedDiagram(const DiagramEntry& entry);
  const DiagramEntry& entry() const { return entry_; }
  const Diagram& diagram() const { return *root_; }
  /// The model diagram (without the logger), for drawings and parameter listings.
  const Diagram& model() const { return *model_; }
  const std::vector<ParameterInfo>& parameters() const { return parameters_; }
  const std::vector<std::string>& signal_names() const { return logger_->columns(); }
  /// A request with the entry's defaults.
  RunRequest DefaultRequest() const;
  /// Simulates once. Parameter errors throw DiagramError before anything runs; simulation
  /// failures are returned in the result with the log so far.
  RunResult Run(const RunRequest& request) const;

 private:
  DiagramEntry entry_;
  std::unique_ptr<Diagram> root_;
  const Diagram* model_ = nullptr;
  const Logger* logger_ = nullptr;
  std::vector<ParameterInfo> parameters_;
  int stop_output_ = -1;  ///< the model's output port of the stop condition, or -1
};

/// The bytes a log of `columns` signals every `period` s over `t_final` s takes (time and values
/// as doubles); a period of 0 (a row per step) is not estimated and gives 0.
double EstimatedLogBytes(double t_final, double period, std::size_t columns);

/// Runs `registry`'s entry `name` once with its defaults; throws SimulationError naming the entry
/// if the run fails (for studies, which compare successful runs only).
RunResult RunDefault(const DiagramRegistry& registry, const std::string& name);

}  // namespace handsim
