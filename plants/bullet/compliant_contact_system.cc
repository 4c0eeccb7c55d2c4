#include "plants/bullet/compliant_contact_system.h"

namespace handsim {

void CompliantContactSystem::DeclareContactLawParameters(const CompliantContactParameters& law) {
  stiffness_ = DeclareNumericParameter(
      MakeParameterSpec("stiffness", Matrix::Constant(1, 1, law.stiffness), "N/m", 0, 1e12,
                        "contact spring rate per pair of convex pieces", true));
  damping_ = DeclareNumericParameter("damping", law.damping, "N*s/m", 0, 1e9,
                                     "contact damping on the penetration rate");
  friction_ = DeclareNumericParameter("friction_coefficient", law.friction, "1", 0, 10,
                                      "Coulomb friction coefficient");
  slip_speed_ = DeclareNumericParameter(MakeParameterSpec(
      "slip_velocity", Matrix::Constant(1, 1, law.slip_speed), "m/s", 0, 10,
      "friction regularisation: below this slip speed friction acts as a viscous damper", true));
}

CompliantContactParameters CompliantContactSystem::GetLaw(const Context& context) const {
  CompliantContactParameters law;
  law.stiffness = context.get_numeric_parameter_scalar(stiffness_);
  law.damping = context.get_numeric_parameter_scalar(damping_);
  law.friction = context.get_numeric_parameter_scalar(friction_);
  law.slip_speed = context.get_numeric_parameter_scalar(slip_speed_);
  return law;
}

}  // namespace handsim
