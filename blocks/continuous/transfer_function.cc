#include "blocks/continuous/transfer_function.h"

#include <cmath>
#include <string>
#include <utility>

namespace handsim {

TransferFunction::TransferFunction(std::vector<double> numerator, std::vector<double> denominator)
    : numerator_(std::move(numerator)), denominator_(std::move(denominator)) {
  if (numerator_.empty() || denominator_.empty())
    throw DiagramError("TransferFunction: numerator and denominator need at least one coefficient");
  for (const auto* coefficients : {&numerator_, &denominator_})
    for (double c : *coefficients)
      if (!std::isfinite(c))
        throw DiagramError(std::string("TransferFunction: the ") +
                           (coefficients == &numerator_ ? "numerator" : "denominator") +
                           " has a non-finite coefficient; all must be finite numbers");
  if (denominator_.front() == 0.0)
    throw DiagramError(
        "TransferFunction: the leading denominator coefficient (of the highest power of s) must "
        "be nonzero");
  // A leading zero does not raise the degree: {0, 1} is the constant 1.
  while (numerator_.size() > 1 && numerator_.front() == 0.0) numerator_.erase(numerator_.begin());
  const int n = static_cast<int>(denominator_.size()) - 1;
  const int m = static_cast<int>(numerator_.size()) - 1;
  if (m > n)
    throw DiagramError("TransferFunction: the numerator has degree " + std::to_string(m) +
                       " but the denominator only " + std::to_string(n) +
                       "; only proper transfer functions (degree of numerator <= degree of "
                       "denominator) are allowed");

  // Monic denominator s^n + a_1 s^(n-1) + ... + a_n and numerator b_0 s^n + ... + b_n (padded).
  const double lead = denominator_.front();
  Vector a(n + 1), b = Vector::Zero(n + 1);
  for (int k = 0; k <= n; ++k) a[k] = denominator_[k] / lead;
  for (int k = 0; k <= m; ++k) b[n - m + k] = numerator_[k] / lead;
  // N/D = b_0 + sum_k (b_k - b_0 a_k) s^(n-k) / D(s).
  feedthrough_gain_ = b[0];
  feedthrough_ = (m == n) && b[0] != 0.0;
  alpha_.resize(n);
  beta_.resize(n);
  for (int i = 0; i < n; ++i) {
    alpha_[i] = a[n - i];
    beta_[i] = b[n - i] - b[0] * a[n - i];
  }

  DeclareVectorInputPort("u", 1);
  if (n > 0) DeclareContinuousState(n);
  DeclareVectorOutputPort("y", 1, &TransferFunction::CalcOutput,
                          feedthrough_ ? DependsOn::AllInputs() : DependsOn::NoInputs());
}

void TransferFunction::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  const int n = order();
  if (n == 0) return;
  const ConstVectorView x = context.get_continuous_state();
  derivatives.head(n - 1) = x.tail(n - 1);
  derivatives[n - 1] = EvalVectorInput(context, InputPortIndex{0})[0] - alpha_.dot(x);
}

void TransferFunction::CalcOutput(const Context& context, VectorView y) const {
  y[0] = order() > 0 ? beta_.dot(context.get_continuous_state()) : 0.0;
  if (feedthrough_) y[0] += feedthrough_gain_ * EvalVectorInput(context, InputPortIndex{0})[0];
}

}  // namespace handsim
