// GaussianProcessSource: a trajectory encoded by Gaussian process regression over time (paper
// 004 eq 17), played back in a diagram: at time t it outputs the posterior mean of every output
// and its time derivative (a joint reference q_d and qd_d, a stiffness profile K(t)). The GP is
// shared and immutable; evaluating allocates nothing (O(N m) per output).
#pragma once

#include <memory>
#include <string>

#include "framework/leaf_system.h"
#include "learning/gaussian_process.h"

namespace handsim {

class GaussianProcessSource final : public LeafSystem {
 public:
  /// Outputs "y" (m) [unit] = eq 17a at the context's time and "ydot" (m) [unit/s] its time
  /// derivative, m the GP's number of outputs. Throws DiagramError for a null GP.
  GaussianProcessSource(std::shared_ptr<const learning::GaussianProcess> gp, std::string unit);

  const std::string& unit() const { return unit_; }

 private:
  void CalcValue(const Context& context, VectorView y) const;
  void CalcRate(const Context& context, VectorView ydot) const;
  std::shared_ptr<const learning::GaussianProcess> gp_;
  std::string unit_;
};

}  // namespace handsim
