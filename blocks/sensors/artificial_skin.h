// ArtificialSkin: the pressure skin on a robot link (paper 004 section 4.2: the WAM's forearm is
// covered with the skin of its ref. [32]) as two patches of taxels on opposite sides of the link,
// the agonist and the antagonist part. A hand pressing a patch with normal force F over its
// contact area A loads the taxels under the palm with F / A (the skin reads no tension and
// saturates at its full scale); the others read 0. The grasp pressure psi of eq 11 counts only a
// two-sided grip: psi = (max Psi_a + max Psi_b) / 2 if |max Psi_a - max Psi_b| < epsilon, else 0,
// so that a one-sided push (a collision) does not stiffen the arm.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

/// The skin's structure (fixed when built).
struct ArtificialSkinOptions {
  int taxels_per_side = 8;  ///< [1, 256]
  int covered_taxels = 4;   ///< taxels under the palm, [1, taxels_per_side]
};

class ArtificialSkin final : public LeafSystem {
 public:
  /// Inputs: "agonist_force", "antagonist_force" (1 each) [N], the normal force pressed on each
  /// side. Outputs (direct feedthrough, no state): "agonist" and "antagonist" (taxels_per_side
  /// each) [Pa], "grasp_pressure" (1) [Pa] (psi, eq 11).
  /// Parameters: "contact_area" [m^2], (0, 1], default 4e-3 (an adult palm on a forearm, about
  /// 8 cm x 5 cm); "full_scale" [Pa], (0, 1e7], default 1e5 (chosen: above a firm grip's
  /// ~1e4 Pa); "epsilon" [Pa], (0, 1e7], default 2.5e3 (chosen: 10 N of mismatch over the
  /// default area). Throws DiagramError for options outside their ranges.
  explicit ArtificialSkin(const ArtificialSkinOptions& options = {});

 private:
  void CalcReadings(const Context& context, VectorView readings) const;
  int n_;
  int covered_;
  InputPortIndex agonist_force_, antagonist_force_;
  ParameterIndex area_, full_scale_, epsilon_;
};

}  // namespace handsim
