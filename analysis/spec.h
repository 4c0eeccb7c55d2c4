// The batch spec: what a batch runs, read from YAML and checked strictly -- every error names the
// spec file and the 1-based line of the offending node, so a typo never silently runs the
// wrong batch.
//
// Format (every key except `diagram` is optional; no other key is accepted anywhere):
//
//   diagram: mass_spring_pid   # a registered diagram (handsim list)
//   duration: 2.0              # simulated time per run [s]; default: the diagram's
//   integrator: cvode-bdf      # cvode-bdf, cvode-adams, arkode-erk, rk4, rk2, euler; default: the
//   rtol: 1e-6                 #   diagram's, as are the other simulator settings: atol,
//   atol: 1e-8                 #   max_step, fixed_step, max_steps (framework/simulator_config.h)
//   out: out/batch_msd         # output directory, relative to the current directory
//   seed: 42                   # base seed of the Monte Carlo draws (unsigned integer; 0)
//   save_signals: false        # true: each run's log in <out>/runs/<id>/signals.csv
//   timeout: 60                # wall-time limit per run [s]; a run past it is a failed row
//   grid:                      # full factorial over the lists, first key outermost
//     plant.mass: [0.5, 1.0, 2.0]
//     controller.Kp: [1000, 2000]
//   monte_carlo:               # `samples` draws, each combined with every grid point
//     samples: 10
//     parameters:
//       plant.damping: {distribution: uniform, min: 1, max: 5}
//       plant.stiffness: {distribution: normal, mean: 100, std: 10}
//       controller.Ki: {distribution: log-uniform, min: 1000, max: 10000}
//   metrics:                   # one column each in summary.csv
//     - {name: final_position, signal: position, kind: final}
//     - {name: rise, signal: position, kind: first-crossing, threshold: 0.05}
//
// Metric kinds: final, min, max, mean and rms (time-weighted, trapezoid rule), abs-max,
// first-crossing (first upward crossing of `threshold`, interpolated; empty if never).
// Parameters are scalar parameters by dotted path (handsim params <diagram>). Runs are numbered
// grid point * samples + sample. Values outside a parameter's range are not clipped: that run
// fails with the parameter's message.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/simulator_config.h"
#include "framework/types.h"

namespace handsim::batch {

/// A spec error; what() is "<file>, line <n>: <what is wrong>".
class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Distribution { kUniform, kNormal, kLogUniform };
enum class MetricKind { kFinal, kMin, kMax, kMean, kRms, kAbsMax, kFirstCrossing };

struct GridParameter {
  std::string path;
  std::vector<double> values;
  int line = 0;  ///< 1-based line of the key, for errors found against the diagram
};

struct SampledParameter {
  std::string path;
  Distribution distribution = Distribution::kUniform;
  double a = 0;  ///< uniform, log-uniform: min; normal: mean
  double b = 0;  ///< uniform, log-uniform: max; normal: std
  int line = 0;
};

struct MetricSpec {
  std::string name;
  std::string signal;
  MetricKind kind = MetricKind::kFinal;
  double threshold = 0;  ///< first-crossing only
  int line = 0;
  int signal_line = 0;
};

struct SimulatorSetting {
  const SimulatorConfigField* field = nullptr;
  std::string text;  ///< the value as the spec writes it
  int line = 0;
};

struct BatchSpec {
  std::string file;  ///< the spec's path, for messages
  std::string diagram;
  int diagram_line = 0;
  double duration = 0;     ///< <= 0: the diagram's
  /// [s] of wall time per run; a run past it is a failed row ("timed out") and the batch goes on.
  /// 0: no limit. Not part of Normalized(): it changes no completed run's result, so a resume may
  /// raise it (and --retry-failed rerun the runs that timed out).
  double timeout = 0;
  /// The simulator settings the spec gives (keys of SimulatorConfigFields: integrator, rtol,
  /// atol, max_step, fixed_step, max_steps), each checked; the others are the diagram's.
  std::vector<SimulatorSetting> simulator;
  std::string out;
  std::uint64_t seed = 0;
  bool save_signals = false;
  std::vector<GridParameter> grid;
  int samples = 1;  ///< 1 when there is no monte_carlo section
  std::vector<SampledParameter> sampled;
  std::vector<MetricSpec> metrics;

  long long grid_points() const;
  long long runs() const { return grid_points() * samples; }
  /// Every parameter column of summary.csv: the grid's, then the sampled ones.
  std::vector<std::string> parameter_paths() const;
  /// A canonical text of everything that determines the results (not `out`, not
  /// `save_signals`), hashed into the journal so that a resume never mixes two specs.
  std::string Normalized() const;
};

/// Reads and checks `path` (syntax, keys, types, values). Throws SpecError.
BatchSpec LoadSpec(const std::string& path);
/// The same from YAML text; `file` names it in messages.
BatchSpec ParseSpec(const std::string& text, const std::string& file);

/// The names used in the spec ("uniform", "first-crossing").
const char* DistributionName(Distribution d);
const char* MetricKindName(MetricKind k);

/// 64-bit FNV-1a of `text`, as 16 hex digits.
std::string HashText(const std::string& text);

}  // namespace handsim::batch
