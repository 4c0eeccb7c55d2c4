#include "blocks/learning/workspace_monitor.h"

#include <algorithm>
#include <utility>

#include "framework/check.h"

namespace handsim {

WorkspaceMonitor::WorkspaceMonitor(std::shared_ptr<const learning::GaussianMixture> mixture,
                                   double log_threshold)
    : mixture_(std::move(mixture)) {
  HANDSIM_THROW_UNLESS(mixture_ != nullptr, *this, "give the learned workspace mixture");
  log_threshold_ =
      DeclareNumericParameter("log_threshold", log_threshold, "1", -kInfinity, kInfinity,
                              "log L_thresh: inside the workspace when log p(pose) >= it (eq 10)");
  margin_ = DeclarePositiveParameter(
      "margin", 2.0, "1", "width in log p of the stiffness ramp before the workspace boundary");
  max_scale_ = DeclareNumericParameter("max_scale", 3.0, "1", 1.0, 100.0,
                                       "stiffness scale (alpha of eq 9) at the workspace boundary");
  DeclareVectorInputPort("pose", mixture_->dimension());
  DeclareVectorOutputPort("log_density", 1, &WorkspaceMonitor::CalcLogDensity,
                          DependsOn::AllInputs());
  DeclareVectorOutputPort("inside", 1, &WorkspaceMonitor::CalcInside, DependsOn::AllInputs());
  DeclareVectorOutputPort("stiffness_scale", 1, &WorkspaceMonitor::CalcScale,
                          DependsOn::AllInputs());
}

double WorkspaceMonitor::LogDensity(const Context& context) const {
  return mixture_->LogDensity(EvalVectorInput(context, InputPortIndex{0}));
}

void WorkspaceMonitor::CalcLogDensity(const Context& context, VectorView y) const {
  y[0] = LogDensity(context);
}

void WorkspaceMonitor::CalcInside(const Context& context, VectorView y) const {
  y[0] = LogDensity(context) >= context.get_numeric_parameter_scalar(log_threshold_) ? 1 : 0;
}

void WorkspaceMonitor::CalcScale(const Context& context, VectorView y) const {
  const double threshold = context.get_numeric_parameter_scalar(log_threshold_);
  const double margin = context.get_numeric_parameter_scalar(margin_);
  const double max_scale = context.get_numeric_parameter_scalar(max_scale_);
  // 0 at log p = threshold + margin and above, 1 at the boundary and beyond.
  const double nearness = std::clamp((threshold + margin - LogDensity(context)) / margin, 0.0, 1.0);
  y[0] = 1 + (max_scale - 1) * nearness;
}

}  // namespace handsim
