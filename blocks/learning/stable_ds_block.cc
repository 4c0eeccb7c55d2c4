#include "blocks/learning/stable_ds_block.h"

#include <stdexcept>

#include "learning/model_io.h"

namespace handsim {

namespace {

std::shared_ptr<const learning::StableDynamicalSystem> NonNull(
    std::shared_ptr<const learning::StableDynamicalSystem> system) {
  if (!system) throw std::invalid_argument("StableDynamicalSystemBlock: the system is null");
  return system;
}

}  // namespace

StableDynamicalSystemBlock::StableDynamicalSystemBlock(
    std::shared_ptr<const learning::StableDynamicalSystem> system)
    : system_(NonNull(std::move(system))) {
  x_ = DeclareVectorInputPort("x", system_->dimension()).index();
  // xdot = f(x) depends on x at the same instant only: direct feedthrough, no state.
  DeclareVectorOutputPort("xdot", system_->dimension(), &StableDynamicalSystemBlock::CalcVelocity,
                          DependsOn::AllInputs().Sampled());
}

std::unique_ptr<StableDynamicalSystemBlock> StableDynamicalSystemBlock::FromFile(
    const std::string& path) {
  return std::make_unique<StableDynamicalSystemBlock>(
      std::make_shared<const learning::StableDynamicalSystem>(
          learning::ReadDynamicalSystem(path).system));
}

void StableDynamicalSystemBlock::CalcVelocity(const Context& context, VectorView xdot) const {
  system_->Velocity(EvalVectorInput(context, x_), xdot);  // paper 004 section 5.1.1
}

}  // namespace handsim
