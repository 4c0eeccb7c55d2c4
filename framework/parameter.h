// A numeric parameter of a block: a named scalar, vector or matrix with a unit, a valid range and
// a description. Its value lives in the Context, so it can change between runs of one diagram.
#pragma once

#include <string>

#include "framework/types.h"

namespace handsim {

struct ParameterSpec {
  std::string name;         ///< short name inside its block, e.g. "Kt"
  Matrix default_value;     ///< a scalar is 1x1, a vector n x 1
  std::string unit;         ///< SI unit, e.g. "N*m/A"; "1" if dimensionless
  double min = -kInfinity;  ///< every element must lie in [min, max]
  double max = kInfinity;
  std::string description;
  bool min_exclusive = false;  ///< the range is (min, ... rather than [min, ...
  bool max_exclusive = false;

  /// Whether `x` lies in the valid range (NaN never does).
  bool Contains(double x) const {
    return (min_exclusive ? x > min : x >= min) && (max_exclusive ? x < max : x <= max);
  }
  int rows() const { return static_cast<int>(default_value.rows()); }
  int cols() const { return static_cast<int>(default_value.cols()); }
  int size() const { return static_cast<int>(default_value.size()); }
  /// "[0, inf)", "(0, 1]": the valid range as written in messages.
  std::string RangeText() const;
};

/// A spec in one call; `min_exclusive` makes the range (min, max].
inline ParameterSpec MakeParameterSpec(std::string name, Matrix value, std::string unit, double min,
                                       double max, std::string description,
                                       bool min_exclusive = false) {
  ParameterSpec spec{std::move(name),       std::move(value), std::move(unit), min, max,
                     std::move(description)};
  spec.min_exclusive = min_exclusive;
  return spec;
}

}  // namespace handsim
