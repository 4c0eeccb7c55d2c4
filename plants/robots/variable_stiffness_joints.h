// VariableStiffnessJoints: series-elastic joints whose stiffness is set by a stiffness setting
// s in [0, 1] through a look-up table of the stiffnesses the mechanism can realise (paper 001's
// CLASH hand: a variable-stiffness actuator per finger, the two index fingers coupled). Each
// joint j is driven by setting group[j]; its elastic element gives
//
//   tau_j = K_j(s_group[j]) (theta_j - q_j) - d_j qd_j,
//
// theta the motor (equilibrium) position commanded to a stiff position-controlled motor. K_j(s)
// interpolates the table linearly between its k evenly spaced points s = 0, 1/(k-1), ..., 1.
#pragma once

#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

struct VariableStiffnessOptions {
  /// n x k [N*m/rad]: row j is K_j at s = 0 .. 1 (k >= 2 points), nondecreasing, >= 0.
  Matrix stiffness_table;
  /// Setting that drives each joint (n entries, 0 .. m-1): joints sharing a setting are coupled.
  std::vector<int> group;
  Vector damping;  ///< [N*m*s/rad] per joint (empty: zero)
  /// The table is fixed at construction instead of a parameter: for a diagram in which another
  /// block was built on the same table (paper 001's eq 10 searches the table the joints
  /// realise), so that the two cannot disagree.
  bool fixed_table = false;
  /// Only the stiffness the setting realises ("s" -> "stiffness"), without the elastic elements'
  /// torque: for a model that handles the joints' mechanics elsewhere (paper 001's fingertip
  /// model of the door). No inputs "q", "qd", "theta", no output "torque", no "damping".
  bool stiffness_only = false;
};

class VariableStiffnessJoints final : public LeafSystem {
 public:
  /// Inputs "q" (n) [rad], "qd" (n) [rad/s], "theta" (n) [rad], "s" (m) [1] (clamped to
  /// [0, 1]). Outputs "torque" (n) [N*m], "stiffness" (n) [N*m/rad] = K_j(s): the passive joint
  /// stiffness K_q(s) that is commanded. Parameters "stiffness_table" [N*m/rad] (unless
  /// fixed_table), "damping" [N*m*s/rad] (unless stiffness_only). Throws DiagramError for
  /// inconsistent sizes or a decreasing table.
  explicit VariableStiffnessJoints(const VariableStiffnessOptions& options);

  /// K_j(s) for the context's table.
  double Stiffness(const Context& context, int joint, double s) const;

 private:
  void CalcTorque(const Context& context, VectorView torque) const;
  void CalcStiffness(const Context& context, VectorView stiffness) const;

  int n_, m_, k_;
  std::vector<int> group_;
  Matrix fixed_;  ///< the table when fixed at construction (else empty)
  ParameterIndex table_, damping_;
  InputPortIndex s_;
};

}  // namespace handsim
