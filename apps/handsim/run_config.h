// What a `handsim run` is asked to do, gathered from a YAML run config and the command line:
// parameter values by dotted path and simulator settings. Values are parsed strictly so that a
// typo is refused with the parameter's name instead of silently becoming 0.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "framework/parameter_paths.h"
#include "framework/simulator_config.h"
#include "framework/types.h"

namespace handsim::cli {

/// Parses "2.5", "1e-3" (a 1x1 matrix), "[1, 2, 3]" (a 3x1 column) or "[[1, 2], [3, 4]]" (rows).
/// Returns nullopt for anything else: no number, trailing text, ragged rows, NaN or infinity.
std::optional<Matrix> ParseValue(std::string_view text);

/// Splits "path=value" of --set and parses the value; throws DiagramError naming the parameter
/// and what was given.
ParameterAssignment ParseAssignment(std::string_view text);

/// The settings a run config may hold; unset members keep the diagram's defaults.
struct RunSettings {
  std::vector<ParameterAssignment> parameters;
  /// "file, line N" of each of `parameters`, for messages about the value or the path.
  std::vector<std::string> parameter_places;
  std::optional<double> t_final;
  /// The simulator settings the config gives (SimulatorConfigFields' keys), already checked,
  /// to apply over the diagram's defaults.
  std::vector<std::pair<const SimulatorConfigField*, std::string>> simulator;
};

/// Reads a YAML run config with the keys parameters (a map path -> number, list or list of
/// lists), t_final and the simulator settings (SimulatorConfigFields: integrator, rtol, ...). Malformed YAML, an unknown
/// key, a key given twice, a second YAML document or a bad value throws DiagramError naming the
/// file and the 1-based line; a folder or a missing file is refused naming the path.
RunSettings LoadRunConfig(const std::string& path);

/// `later` assignments replace earlier ones of the same path; the order of first appearance is
/// kept.
std::vector<ParameterAssignment> MergeAssignments(std::vector<ParameterAssignment> earlier,
                                                  const std::vector<ParameterAssignment>& later);

/// "2.5", "[1, 2]" or "[[1, 2], [3, 4]]": a value as ParseValue reads it, shortest round-trip.
std::string FormatValue(const Matrix& value);

}  // namespace handsim::cli
