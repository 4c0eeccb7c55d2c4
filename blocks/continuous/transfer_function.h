// TransferFunction: a SISO rational transfer function N(s)/D(s), coefficients highest power of s
// first, realised internally in controllable canonical form. For filters, actuator and sensor
// dynamics given as a transfer function.
#pragma once

#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

class TransferFunction final : public LeafSystem {
 public:
  /// N(s) = numerator[0] s^m + ... + numerator[m], D(s) = denominator[0] s^n + ... +
  /// denominator[n]; e.g. 1/(tau s + 1) is ({1}, {tau, 1}). Leading zeros of the numerator are
  /// ignored. The function must be proper (m <= n) and denominator[0] nonzero. The output depends
  /// on u directly only if m == n (biproper).
  ///
  /// The coefficients are fixed at construction, not parameters: they decide the state size and
  /// the feedthrough, and "leading coefficient nonzero" cannot be expressed as a parameter range.
  /// For tunable dynamics use LinearSystem. The state starts at zero (the zero-state response).
  TransferFunction(std::vector<double> numerator, std::vector<double> denominator);

  /// The degree n of the denominator: the number of states.
  int order() const { return static_cast<int>(alpha_.size()); }
  bool has_direct_feedthrough() const { return feedthrough_; }
  const std::vector<double>& numerator() const { return numerator_; }
  const std::vector<double>& denominator() const { return denominator_; }

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcOutput(const Context& context, VectorView y) const;

  std::vector<double> numerator_, denominator_;  // as given, leading numerator zeros removed
  // With D(s)/denominator[0] = s^n + a_1 s^(n-1) + ... + a_n, the state x_i = s^i X0(s) where
  // X0 = U/D: x_i' = x_(i+1) for i < n-1 and x_(n-1)' = u - sum_i alpha_i x_i, alpha_i = a_(n-i).
  Vector alpha_;
  // y = sum_i beta_i x_i + feedthrough * u, from N(s)/D(s) = b_0 + (strictly proper remainder).
  Vector beta_;
  double feedthrough_gain_ = 0;
  bool feedthrough_ = false;
};

}  // namespace handsim
