// MassSpringDamper: a point mass on a linear spring and damper to ground, pushed by a force:
// m x'' = F - k x - c x'. The smallest plant with inertia, compliance and dissipation; the
// examples and the engine benchmark drive it with PID controllers.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

struct MassSpringDamperParameters {
  double mass = 1.0;       ///< [kg], > 0
  double stiffness = 100;  ///< [N/m], >= 0
  double damping = 2.0;    ///< [N*s/m], >= 0
  double x0 = 0;           ///< initial position [m]
  double v0 = 0;           ///< initial velocity [m/s]
};

class MassSpringDamper final : public LeafSystem {
 public:
  /// Input "force" [N]; outputs "position" [m] and "velocity" [m/s] (state only).
  explicit MassSpringDamper(const MassSpringDamperParameters& p = {});
  const InputPort& get_force_input_port() const { return get_input_port("force"); }
  const OutputPort& get_position_output_port() const { return get_output_port("position"); }
  const OutputPort& get_velocity_output_port() const { return get_output_port("velocity"); }

 private:
  void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const override;
  void CalcPosition(const Context& context, VectorView y) const;
  void CalcVelocity(const Context& context, VectorView y) const;
  ParameterIndex mass_, stiffness_, damping_;
};

}  // namespace handsim
