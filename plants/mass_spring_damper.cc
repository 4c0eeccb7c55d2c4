#include "plants/mass_spring_damper.h"

namespace handsim {

MassSpringDamper::MassSpringDamper(const MassSpringDamperParameters& p) {
  mass_ = DeclareNumericParameter("mass", p.mass, "kg", 1e-9, 1e9, "moving mass");
  stiffness_ = DeclareNumericParameter("stiffness", p.stiffness, "N/m", 0, 1e12, "spring rate");
  damping_ = DeclareNumericParameter("damping", p.damping, "N*s/m", 0, 1e12, "viscous damping");
  DeclareVectorInputPort("force", 1);
  DeclareContinuousState(Eigen::Vector2d(p.x0, p.v0));
  DeclareVectorOutputPort("position", 1, &MassSpringDamper::CalcPosition, DependsOn::NoInputs());
  DeclareVectorOutputPort("velocity", 1, &MassSpringDamper::CalcVelocity, DependsOn::NoInputs());
}

void MassSpringDamper::DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  const ConstVectorView x = context.get_continuous_state();
  const double force = EvalVectorInput(context, InputPortIndex{0})[0];
  const double m = context.get_numeric_parameter_scalar(mass_);
  const double k = context.get_numeric_parameter_scalar(stiffness_);
  const double c = context.get_numeric_parameter_scalar(damping_);
  derivatives[0] = x[1];
  derivatives[1] = (force - k * x[0] - c * x[1]) / m;
}

void MassSpringDamper::CalcPosition(const Context& context, VectorView y) const {
  y[0] = context.get_continuous_state()[0];
}

void MassSpringDamper::CalcVelocity(const Context& context, VectorView y) const {
  y[0] = context.get_continuous_state()[1];
}

}  // namespace handsim
