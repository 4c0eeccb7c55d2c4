#include "blocks/sensors/artificial_skin.h"

#include <algorithm>
#include <string>

#include "framework/check.h"
#include "learning/teaching_stiffness.h"

namespace handsim {

ArtificialSkin::ArtificialSkin(const ArtificialSkinOptions& options)
    : n_(options.taxels_per_side), covered_(options.covered_taxels) {
  HANDSIM_THROW_UNLESS(n_ >= 1 && n_ <= 256, "ArtificialSkin",
                       "option 'taxels_per_side' must be in [1, 256], not " + std::to_string(n_));
  HANDSIM_THROW_UNLESS(
      covered_ >= 1 && covered_ <= n_, "ArtificialSkin",
      "option 'covered_taxels' must be in [1, taxels_per_side], not " + std::to_string(covered_));
  agonist_force_ = DeclareVectorInputPort("agonist_force", 1).index();
  antagonist_force_ = DeclareVectorInputPort("antagonist_force", 1).index();
  area_ = DeclarePositiveParameter("contact_area", 4e-3, "m^2",
                                   "palm contact area on each side of the link", 1.0);
  full_scale_ =
      DeclarePositiveParameter("full_scale", 1e5, "Pa", "highest pressure a taxel reads", 1e7);
  epsilon_ = DeclarePositiveParameter(
      "epsilon", 2.5e3, "Pa", "largest agonist-antagonist difference of a grasp (eq 11b)", 1e7);
  const OutputPort& all =
      DeclareVectorOutputPort("readings", 2 * n_ + 1, &ArtificialSkin::CalcReadings);
  DeclareVectorOutputSlice("agonist", all, 0, n_);
  DeclareVectorOutputSlice("antagonist", all, n_, n_);
  DeclareVectorOutputSlice("grasp_pressure", all, 2 * n_, 1);
}

void ArtificialSkin::CalcReadings(const Context& context, VectorView readings) const {
  const double area = context.get_numeric_parameter_scalar(area_);
  const double full_scale = context.get_numeric_parameter_scalar(full_scale_);
  const double forces[2] = {EvalVectorInput(context, agonist_force_)[0],
                            EvalVectorInput(context, antagonist_force_)[0]};
  for (int side = 0; side < 2; ++side) {
    // The skin senses compression only and clips at its full scale.
    const double pressure = std::clamp(forces[side] / area, 0.0, full_scale);
    for (int i = 0; i < n_; ++i) readings[side * n_ + i] = i < covered_ ? pressure : 0.0;
  }
  readings[2 * n_] = learning::GraspPressure(readings.head(n_), readings.segment(n_, n_),
                                             context.get_numeric_parameter_scalar(epsilon_));
}

}  // namespace handsim
