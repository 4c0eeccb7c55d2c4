// WorkspaceMonitor: paper 002's workspace test (section IV.A, eq 10) at run time. A GMM learned
// from the poses a grasped object took while the fingers were back-driven gives the density p(x)
// of the object's (virtual frame's) pose; the pose is inside the workspace when
// log p(x) >= log L_thresh (learning::CoverageLogDensityThreshold sets it so that a chosen share of
// the demonstration, about 95 %, is inside). As the reaction the paper suggests, the block also
// gives a stiffness scale for alpha of eq 9 that rises as the pose nears the boundary: 1 while
// log p(x) >= log L_thresh + margin, max_scale at and beyond the boundary, linear in log p(x)
// between (log p is what the threshold is set in, so the margin is a margin of likelihood).
#pragma once

#include <memory>

#include "framework/leaf_system.h"
#include "learning/gaussian_mixture.h"

namespace handsim {

class WorkspaceMonitor final : public LeafSystem {
 public:
  /// Input "pose" (the mixture's dimension, in the units it was learned in). Outputs
  /// "log_density" (1) [1]: log p(pose) (eq 10); "inside" (1): 1 when log p >= log_threshold,
  /// else 0; "stiffness_scale" (1) [1]. All depend on the input directly. Parameters
  /// "log_threshold" [1] (-inf, inf): log L_thresh, in the log-density of the mixture's units;
  /// "margin" [1] (0, inf), default 2: the width in log p of the ramp before the boundary (2 is a
  /// density e^2 = 7.4 times the threshold's); "max_scale" [1] [1, 100], default 3: the scale at
  /// the boundary (chosen; the paper gives none). Allocation-free for mixtures of dimension <=
  /// learning::GaussianMixture::kMaxDimension.
  WorkspaceMonitor(std::shared_ptr<const learning::GaussianMixture> mixture, double log_threshold);

  const learning::GaussianMixture& mixture() const { return *mixture_; }

 private:
  double LogDensity(const Context& context) const;
  void CalcLogDensity(const Context& context, VectorView y) const;
  void CalcInside(const Context& context, VectorView y) const;
  void CalcScale(const Context& context, VectorView y) const;

  std::shared_ptr<const learning::GaussianMixture> mixture_;
  ParameterIndex log_threshold_, margin_, max_scale_;
};

}  // namespace handsim
