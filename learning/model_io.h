// Learned models as JSON files with their units, so that a model can be inspected and reused
// across runs. A file holds a Gaussian mixture, the name and unit of each of its variables, and
// optionally how to regress with it (which variables are inputs and outputs, the
// limited-generalisation parameter c and default output m_b of paper 004 eq 24-26, and whether
// the outputs are a Cholesky stiffness vector of eq 15):
//
//   {"format": "handsim.learning.model", "version": 1, "description": "...",
//    "variables": [{"name": "x", "unit": "m"}, ..., {"name": "L1", "unit": "sqrt(N/m)"}, ...],
//    "mixture": {"weights": [...], "means": [[...], ...], "covariances": [[[...], ...], ...]},
//    "regression": {"inputs": [0, 1, 2], "outputs": [3, ...], "output_kind": "cholesky_stiffness",
//                   "generalisation_c": 1.72, "default_output": [...]}}
//
// A stable dynamical system (stable_ds.h, SEDS) is written in the same format: "variables" are its
// positions x, "mixture" its gating mixture over x, and a "dynamical_system" section holds the
// target x* and the matrices A_k (x'_i = sum_k h_k(x) sum_j A_k,ij (x_j - x*_j), A_k,ij in
// (unit_i / unit_j) / s) with the velocities' names and units:
//
//   "dynamical_system": {"kind": "seds", "target": [...], "matrices": [[[...], ...], ...],
//                        "velocities": [{"name": "x'", "unit": "m/s"}, ...]}
//
// Numbers are written with round-trip precision: reading a written model gives it back exactly.
// Because eq 24a is not unit-invariant, a model with limited generalisation must have its inputs
// in SI base or derived units (m, rad, s, N, N*m, 1); reading refuses e.g. "mm" or "deg".
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "learning/gaussian_mixture.h"
#include "learning/stable_ds.h"

namespace handsim::learning {

struct ModelVariable {
  std::string name;
  std::string unit;
};

enum class RegressionOutputKind {
  kVector,             ///< y as it is
  kCholeskyStiffness,  ///< y = l (6 elements), K = L^T L (paper 004 eq 15)
};

struct RegressionSpec {
  std::vector<int> inputs;
  std::vector<int> outputs;
  RegressionOutputKind output_kind = RegressionOutputKind::kVector;
  /// c of eq 24 [1], > 0; empty: plain GMR (eq 22).
  std::optional<double> generalisation_c;
  Eigen::VectorXd default_output;  ///< m_b of eq 26 (output units); needed with c
};

struct LearnedModel {
  GaussianMixture mixture;
  std::vector<ModelVariable> variables;  ///< one per mixture dimension
  std::string description;
  std::optional<RegressionSpec> regression;
};

/// Checks the model (sizes, units of limited-generalisation inputs) and writes it as JSON.
std::string ModelToJson(const LearnedModel& model);
void WriteModel(const std::string& path, const LearnedModel& model);
/// Parses and checks; `source` names the text in errors (a file name).
LearnedModel ModelFromJson(const std::string& text, const std::string& source = "<string>");
LearnedModel ReadModel(const std::string& path);

struct LearnedDynamicalSystem {
  StableDynamicalSystem system;
  std::vector<ModelVariable> variables;  ///< the positions x, one per dimension
  std::string description;
};

/// Writes a trained stable dynamical system (its gating mixture in the "mixture" section).
std::string DynamicalSystemToJson(const LearnedDynamicalSystem& model);
void WriteDynamicalSystem(const std::string& path, const LearnedDynamicalSystem& model);
/// Parses and checks (A_k + A_k^T negative definite, sizes); `source` names the text in errors.
LearnedDynamicalSystem DynamicalSystemFromJson(const std::string& text,
                                               const std::string& source = "<string>");
LearnedDynamicalSystem ReadDynamicalSystem(const std::string& path);

}  // namespace handsim::learning
