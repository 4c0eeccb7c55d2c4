// Checks that a leaf's declarations are true, for unit tests of a user's block: its declared
// Jacobian against central finite differences of its derivatives, and its outputs' declared
// dependencies (DependsOn::NoInputs / Inputs / Sampled) against perturbations of what they
// say they do not read.
#pragma once

#include <string>
#include <vector>

#include "framework/context.h"
#include "framework/leaf_system.h"
#include "framework/types.h"

namespace handsim::testing {

struct JacobianComparison {
  Matrix declared;           ///< the leaf's DeclareTimeDerivativesJacobian at the context
  Matrix finite_difference;  ///< central differences of CalcTimeDerivatives
  double max_error = 0;      ///< max |declared - finite_difference| over the entries
  int row = -1, col = -1;    ///< where it is
};

/// Compares the Jacobian the leaf declares with central differences of its time derivatives
/// at `context` (a context of `leaf` itself, its inputs fixed), with the step
/// relative_step * max(1, |x_j|) per state. Central differences err by O(h^2 x''') : with the
/// default step, expect agreement to about 1e-8 relative for smooth dynamics. Throws
/// DiagramError if the leaf declares no Jacobian or has no continuous state.
JacobianComparison CompareJacobianWithFiniteDifferences(const LeafSystem& leaf,
                                                        const Context& context,
                                                        double relative_step = 1e-6);

/// Checks every vector output's declared dependencies at `context` (a context of `leaf` itself,
/// every input fixed): an output that declares it does not read an input (NoInputs(), or
/// Inputs({...}) without it) must not change when that input moves by `perturbation` in every
/// element; an output declared Sampled() must not change when the time or the continuous state
/// moves by `perturbation`. Returns one message per broken declaration, naming the output and
/// what moved it; empty when every declaration holds at this point. (A dependence that cancels
/// at this context, or acts only beyond this perturbation, is not seen: check at a few points.)
std::vector<std::string> FindBrokenDependencyDeclarations(const LeafSystem& leaf,
                                                          const Context& context,
                                                          double perturbation = 0.1);

}  // namespace handsim::testing
