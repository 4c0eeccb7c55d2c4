#include "blocks/sensors/slip_detector.h"

#include <algorithm>
#include <cmath>

#include "framework/check.h"

namespace handsim {

SlipDetector::SlipDetector(const std::vector<std::string>& fingertips, double mu)
    : num_tips_(static_cast<int>(fingertips.size())) {
  HANDSIM_THROW_UNLESS(!fingertips.empty(), *this, "give at least one fingertip");
  mu_ = DeclarePositiveParameter("friction_coefficient", mu, "1",
                                 "mu of the slip test sqrt(f_x^2 + f_y^2) > mu f_z", 10);
  for (const std::string& tip : fingertips) {
    DeclareVectorInputPort("force_" + tip, 3);
    DeclareVectorInputPort("normal_force_" + tip, 1);
  }
  for (int k = 0; k < num_tips_; ++k)
    DeclareVectorOutputPort(
        "slip_" + fingertips[static_cast<std::size_t>(k)], 1,
        [this, k](const Context& c, VectorView y) { y[0] = Slips(c, k) ? 1 : 0; },
        DependsOn::AllInputs());
  DeclareVectorOutputPort(
      "any_slip", 1,
      [this](const Context& c, VectorView y) {
        y[0] = 0;
        for (int k = 0; k < num_tips_; ++k)
          if (Slips(c, k)) y[0] = 1;
      },
      DependsOn::AllInputs());
}

bool SlipDetector::Slips(const Context& context, int tip) const {
  const ConstVectorView f = EvalVectorInput(context, InputPortIndex(2 * tip));
  const double normal = EvalVectorInput(context, InputPortIndex(2 * tip + 1))[0];
  // The tangential part: what is left of |f|^2 after the normal component.
  const double tangential = std::sqrt(std::max(0.0, f.squaredNorm() - normal * normal));
  return tangential > context.get_numeric_parameter_scalar(mu_) * normal;
}

}  // namespace handsim
