#include "blocks/learning/gaussian_process_source.h"

#include <utility>

namespace handsim {

GaussianProcessSource::GaussianProcessSource(std::shared_ptr<const learning::GaussianProcess> gp,
                                             std::string unit)
    : gp_(std::move(gp)), unit_(std::move(unit)) {
  if (!gp_) throw DiagramError("GaussianProcessSource: the Gaussian process is null");
  const int m = gp_->num_outputs();
  DeclareVectorOutputPort("y", m, &GaussianProcessSource::CalcValue, DependsOn::NoInputs());
  DeclareVectorOutputPort("ydot", m, &GaussianProcessSource::CalcRate, DependsOn::NoInputs());
}

void GaussianProcessSource::CalcValue(const Context& context, VectorView y) const {
  gp_->Predict(context.get_time(), y);
}

void GaussianProcessSource::CalcRate(const Context& context, VectorView ydot) const {
  gp_->PredictDerivative(context.get_time(), ydot);
}

}  // namespace handsim
