// Common vocabulary of the framework: vector views into Context memory and small value types.
// Views are Eigen::Map so that callbacks read and write the Context's flat storage without copies.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <stdexcept>
#include <string>

namespace handsim {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
/// Writable view of a contiguous block of doubles (an output, a derivative, a next state).
using VectorView = Eigen::Map<Eigen::VectorXd>;
/// Read-only view of a contiguous block of doubles (an input, a state, a parameter).
using ConstVectorView = Eigen::Map<const Eigen::VectorXd>;
using ConstMatrixView = Eigen::Map<const Eigen::MatrixXd>;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// A mistake in how a diagram is built or used: wrong port, unknown name, bad parameter.
class DiagramError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The simulation itself failed: solver failure, NaN in a derivative, an exception in a block.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace handsim
