// SimulatorConfig: how a Simulator integrates -- integrator, tolerances, step sizes, a step
// limit -- with its fields listed once (SimulatorConfigFields, as Drake's Serialize lists a
// struct's fields) for everything that reads or writes them: a run config's YAML keys, the
// handsim command's options, a batch spec and run.json. A new field is added here and nowhere
// else.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace handsim {

/// On in builds configured with HANDSIM_CHECK_SAMPLED_OUTPUTS (the default of Debug and sanitizer
/// builds), off otherwise; the environment variable HANDSIM_CHECK_SAMPLED=1 or =0 overrides it.
bool SampledOutputCheckDefault();

struct SimulatorConfig {
  /// "cvode-bdf" (stiff, dense direct solver), "cvode-adams", "arkode-erk" (Dormand-Prince 5(4)),
  /// "rk4", "rk2" (Heun) and "euler" (fixed step).
  std::string integrator = "cvode-bdf";
  double rtol = 1e-6;        ///< relative tolerance (adaptive integrators)
  double atol = 1e-8;        ///< absolute tolerance (adaptive integrators)
  double max_step = 0;       ///< largest step in s; 0 means no limit
  double fixed_step = 1e-3;  ///< step of rk4, rk2 and euler, in s
  /// Most integrator steps one AdvanceTo may take before it gives up with a SimulationError
  /// (a simulation that grinds with ever smaller steps); 0 means no limit.
  long max_steps = 0;
  /// The sampled-output check: at every derivative evaluation, recompute each output declared
  /// DependsOn::Sampled() that the engine kept from an earlier evaluation and throw a
  /// SimulationError naming its port if the value changed (its calculation secretly reads the
  /// time or the continuous state). It never changes results, only costs time, so it is a debug
  /// switch rather than a run setting: not in SimulatorConfigFields. Default:
  /// SampledOutputCheckDefault().
  bool check_sampled_outputs = SampledOutputCheckDefault();
};

/// The integrator names SimulatorConfig::integrator accepts.
const std::vector<std::string>& IntegratorNames();

/// One field of SimulatorConfig. Its key is the YAML key of run configs and batch specs and the
/// key in run.json; the command's option is "--" + key with '-' for '_'.
struct SimulatorConfigField {
  enum class Kind { kName, kReal, kCount };
  std::string_view key;  ///< "max_step"
  Kind kind;
  std::string_view unit;         ///< "s", "1"; empty for a name
  std::string_view description;  ///< one line, for --help
  /// Valid values: a real or count > 0, or >= 0 where `zero_means` says what 0 means; a name
  /// must be one of IntegratorNames().
  std::string_view zero_means;  ///< "no limit"; empty: 0 is not allowed
  std::string SimulatorConfig::*name = nullptr;
  double SimulatorConfig::*real = nullptr;
  long SimulatorConfig::*count = nullptr;

  /// "a number > 0 [s]", "0 (no limit) or a whole number > 0", "one of cvode-bdf, ...": the
  /// valid values, for messages and --help.
  std::string Range() const;
  /// The field's value in `config` as text (a number in shortest round-trip form).
  std::string Text(const SimulatorConfig& config) const;
  /// Sets the field from text (a name, or a number as 1e-6 or 0.001). Throws DiagramError naming
  /// the key, the text and the valid range when the text is not a valid value.
  void Set(SimulatorConfig* config, std::string_view text) const;
};

/// Every field of SimulatorConfig, in declaration order.
const std::vector<SimulatorConfigField>& SimulatorConfigFields();
/// The field called `key`; throws DiagramError listing the keys when there is none.
const SimulatorConfigField& FindSimulatorConfigField(std::string_view key);
/// Throws DiagramError naming the first field of `config` outside its range.
void ValidateSimulatorConfig(const SimulatorConfig& config);

}  // namespace handsim
