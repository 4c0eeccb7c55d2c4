// Parameters by dotted path: every numeric parameter of a diagram is named by the path of its
// block through the sub-diagrams plus its own name ("hand.finger1.motor.Kt"). Values are set on a
// Context, so one built diagram serves any number of parameter sets. A set of assignments is
// checked whole before any of it is applied: nothing runs with a half-applied set.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "framework/context.h"
#include "framework/system.h"

namespace handsim {

struct ParameterInfo {
  std::string path;      ///< "finger1.motor.Kt"
  const System* system;  ///< the leaf that declares it
  ParameterIndex index;  ///< its index in that leaf
  const ParameterSpec* spec;
};

/// Every numeric parameter under `root`, in depth-first order of the blocks.
std::vector<ParameterInfo> ListParameters(const System& root);

/// `text` as a message quotes it: whole up to `max_length` characters, else its start, "..." and
/// its length (a 100,000-character name is not echoed whole).
std::string ShortenForMessage(std::string_view text, std::size_t max_length = 80);

/// Up to `count` of `candidates` nearest to `name` by edit distance, nearest first.
std::vector<std::string> ClosestNames(std::string_view name,
                                      const std::vector<std::string>& candidates, int count = 3);

/// The parameter at `path`; an unknown path is refused naming the closest existing paths.
const ParameterInfo& FindParameter(const std::vector<ParameterInfo>& parameters,
                                   std::string_view path);

/// Checks `value` against the parameter's shape and range; throws DiagramError naming the
/// parameter, its unit and its range.
void CheckParameterValue(const ParameterInfo& parameter, const Matrix& value);

struct ParameterAssignment {
  std::string path;
  Matrix value;
};

/// Applies every assignment to `root_context` after checking them all: on any error nothing is
/// changed and the DiagramError names the offending parameter.
void ApplyParameters(const std::vector<ParameterInfo>& parameters,
                     const std::vector<ParameterAssignment>& assignments, Context* root_context);

}  // namespace handsim
