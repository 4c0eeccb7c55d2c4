// StableDynamicalSystemBlock: evaluates a trained stable dynamical system
// (handsim::learning::StableDynamicalSystem, paper 004 section 5.1.1, e.g. read from a JSON model
// file) at run time. Input "x": the position, dimension d, in the units the model was trained in
// (SI: m). Output "xdot": the desired velocity x' = f(x) = sum_k h_k(x) A_k (x - x*) [m/s],
// globally converging to the target x*. The output callback allocates nothing; the system is
// shared and immutable.
#pragma once

#include <memory>
#include <string>

#include "framework/leaf_system.h"
#include "learning/stable_ds.h"

namespace handsim {

class StableDynamicalSystemBlock final : public LeafSystem {
 public:
  explicit StableDynamicalSystemBlock(
      std::shared_ptr<const learning::StableDynamicalSystem> system);
  /// Reads a model file (learning::ReadDynamicalSystem).
  static std::unique_ptr<StableDynamicalSystemBlock> FromFile(const std::string& path);

  const learning::StableDynamicalSystem& system() const { return *system_; }

 private:
  void CalcVelocity(const Context& context, VectorView xdot) const;

  std::shared_ptr<const learning::StableDynamicalSystem> system_;
  InputPortIndex x_;
};

}  // namespace handsim
