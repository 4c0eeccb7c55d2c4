#include <algorithm>
#include <cmath>

#include "framework/internal/leaf_system_attorney.h"
#include "framework/internal/ode_solver.h"
#include "framework/internal/plan.h"

namespace handsim {

namespace {
// Points the Context at the solver's vectors and puts it back afterwards, whatever happens.
// When the solver asks at the Context's own time and state, in a vector of its own (the first
// stage of an ARKODE step, where the Simulator has just run the updates), the cached outputs stay
// current: a one-step solver's
// first stage then reuses what the update events computed.
class ActiveState {
 public:
  ActiveState(ContextStorage& s, double t, N_Vector y, double* ydot) : s_(s) {
    const double* x = N_VGetArrayPointer(y);
    const Eigen::Index n = s_.xc.size();
    const bool same_time = t == s_.time;
    // CVODE iterates in the Context's own vector (its yout): contents compared with themselves
    // prove nothing, so only a separate vector with equal values counts as the same state.
    same_ = same_time && x != s_.xc.data() && std::equal(x, x + n, s_.xc.data());
    s_.time = t;
    s_.xc_active = const_cast<double*>(x);
    s_.xcdot_active = ydot;
    if (!same_time)
      s_.TimeOrContinuousStateChanged();
    else if (!same_)
      s_.ContinuousStateChanged();
  }
  ~ActiveState() {
    s_.xc_active = s_.xc.data();
    s_.xcdot_active = nullptr;
    // The cache was computed from the solver's vector, not the Context's; the time stays.
    if (!same_) s_.ContinuousStateChanged();
  }

 private:
  ContextStorage& s_;
  bool same_ = false;
};

// At the jump that ends the segment, the blocks see the time just before it: the solver's last
// stage there belongs to the interval before the jump, not after it.
double SideOfJump(double t, double left_limit_at) {
  return t == left_limit_at ? std::nextafter(t, -kInfinity) : t;
}
}  // namespace

int SolverHooks::Rhs(double t, N_Vector y, N_Vector ydot) {
  try {
    ActiveState active(*storage, SideOfJump(t, left_limit_at), y, N_VGetArrayPointer(ydot));
    ComputeTimeDerivatives(*storage);
    if (!sampled_check_scratch.empty()) CheckSampledOutputs(*storage, sampled_check_scratch.data());
    return 0;
  } catch (...) {
    error = std::current_exception();
    return -1;  // unrecoverable: the Simulator rethrows the block's exception
  }
}

int SolverHooks::Roots(double t, N_Vector y, double* g) {
  try {
    ActiveState active(*storage, SideOfJump(t, left_limit_at), y, nullptr);
    const Plan& plan = *storage->plan;
    for (size_t i = 0; i < plan.witnesses.size(); ++i) {
      const WitnessEntry& w = plan.witnesses[i];
      g[i] = LeafSystemAttorney::witnesses(*plan.entries[w.entry].leaf)[w.witness].guard(
          *storage->views[w.entry]);
    }
    return 0;
  } catch (...) {
    error = std::current_exception();
    return -1;
  }
}

int SolverHooks::Jacobian(double t, N_Vector y, double* J, int n) {
  try {
    ActiveState active(*storage, SideOfJump(t, left_limit_at), y, nullptr);
    const Plan& plan = *storage->plan;
    LeafSystemAttorney::jacobian_calc (*plan.entries[0].leaf)(*storage->views[0],
                                                              Eigen::Map<Matrix>(J, n, n));
    return 0;
  } catch (...) {
    error = std::current_exception();
    return -1;
  }
}

}  // namespace handsim
