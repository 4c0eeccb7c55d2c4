// LinearSystem: the linear time-invariant state-space model x' = A x + B u, y = C x + D u, for
// plants, filters and observers given as matrices. A, B, C and D are matrix parameters, so one
// built diagram can be retuned per Context.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

class LinearSystem final : public LeafSystem {
 public:
  /// A is n x n, B is n x m, C is p x n and D is p x m, with n, m, p >= 1 (for an autonomous
  /// system give B a zero column and fix the input to zero). `initial_state` has n elements; an
  /// empty vector means x(0) = 0.
  ///
  /// The output depends on u directly only if D is nonzero here. When D is zero, the output is
  /// declared independent of the input (so the block breaks algebraic loops) and the parameter "D"
  /// gets the valid range [0, 0]: setting it nonzero later would contradict that declaration, so
  /// Context::SetNumericParameter refuses it. Build with a nonzero D to tune the feedthrough.
  LinearSystem(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D,
               const Vector& initial_state = Vector());

  int num_states() const { return num_states_; }
  int num_inputs() const { return num_inputs_; }
  int num_outputs() const { return num_outputs_; }
  bool has_direct_feedthrough() const { return feedthrough_; }
  /// Parameter indices, for Context::SetNumericParameter.
  ParameterIndex a_index() const { return a_; }
  ParameterIndex b_index() const { return b_; }
  ParameterIndex c_index() const { return c_; }
  ParameterIndex d_index() const { return d_; }

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcOutput(const Context& context, VectorView y) const;
  void CalcJacobian(const Context& context, Eigen::Ref<Matrix> jacobian) const;

  int num_states_, num_inputs_, num_outputs_;
  bool feedthrough_;
  ParameterIndex a_, b_, c_, d_;
};

}  // namespace handsim
