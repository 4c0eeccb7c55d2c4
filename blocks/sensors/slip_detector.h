// SlipDetector: paper 002's slip test per fingertip (section V.C): a fingertip slips when its
// tangential contact force exceeds the friction cone, sqrt(f_x^2 + f_y^2) > mu f_z, with f_z the
// normal force (a SynTouch fingertip's reading, or FingertipContact's force_T and normal_force_T).
// Stateless; mu is a parameter (paper: 0.9, set by hand).
#pragma once

#include <string>
#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

class SlipDetector final : public LeafSystem {
 public:
  /// Inputs per fingertip T (in the order given): "force_T" (3) [N], the contact force in any
  /// axes, and "normal_force_T" (1) [N], its component along the contact normal (>= 0). Outputs
  /// "slip_T" (1): 1 when the fingertip slips, else 0; "any_slip" (1): 1 when one of them does.
  /// Parameter "friction_coefficient" [1], (0, 10]: mu.
  explicit SlipDetector(const std::vector<std::string>& fingertips, double mu = 0.9);

 private:
  bool Slips(const Context& context, int tip) const;
  ParameterIndex mu_;
  int num_tips_;
};

}  // namespace handsim
