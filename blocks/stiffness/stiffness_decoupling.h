// StiffnessDecoupling: a 6 x 6 grasp stiffness with its translation-rotation coupling removed,
// which puts its compliance centre at the reference point (issue 19's study: the grasp held with
// the compliance centre at the grasp centre instead of towards the bolt tip).
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

/// Input "u" (36): a row-major 6 x 6 stiffness K = [A B; B' D] (translations x, y, z, then
/// rotations rx, ry, rz; [N/m, N/rad, N*m/rad]). Output "y" (36): [A 0; 0 D], row-major, with
/// direct feedthrough (declared sampled: a pure function of the input, like a gain). With B = 0
/// a force through the reference point turns nothing, so stiffness::ComplianceCentreHeight of
/// the output is 0; the translational and rotational blocks (A, D), diagonals included, are
/// kept. No parameters.
class StiffnessDecoupling final : public LeafSystem {
 public:
  StiffnessDecoupling();

 private:
  void CalcOutput(const Context& context, VectorView y) const;
};

}  // namespace handsim
