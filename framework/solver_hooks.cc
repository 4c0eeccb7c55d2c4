#include "framework/ode_solver.h"
#include "framework/plan.h"

namespace handsim {

namespace {
// Points the Context at the solver's vectors and puts it back afterwards, whatever happens.
class ActiveState {
 public:
  ActiveState(ContextStorage& s, double t, N_Vector y, double* ydot) : s_(s) {
    s_.time = t;
    s_.xc_active = N_VGetArrayPointer(y);
    s_.xcdot_active = ydot;
    s_.TimeOrContinuousStateChanged();
  }
  ~ActiveState() {
    s_.xc_active = s_.xc.data();
    s_.xcdot_active = nullptr;
    // The cache was computed from the solver's vector, not the Context's.
    s_.TimeOrContinuousStateChanged();
  }

 private:
  ContextStorage& s_;
};
}  // namespace

int SolverHooks::Rhs(double t, N_Vector y, N_Vector ydot) {
  try {
    ActiveState active(*storage, t, y, N_VGetArrayPointer(ydot));
    ComputeTimeDerivatives(*storage);
    return 0;
  } catch (...) {
    error = std::current_exception();
    return -1;  // unrecoverable: the Simulator rethrows the block's exception
  }
}

int SolverHooks::Roots(double t, N_Vector y, double* g) {
  try {
    ActiveState active(*storage, t, y, nullptr);
    const Plan& plan = *storage->plan;
    for (size_t i = 0; i < plan.witnesses.size(); ++i) {
      const WitnessEntry& w = plan.witnesses[i];
      g[i] = plan.entries[w.entry].leaf->witnesses()[w.witness].guard(*storage->views[w.entry]);
    }
    return 0;
  } catch (...) {
    error = std::current_exception();
    return -1;
  }
}

int SolverHooks::Jacobian(double t, N_Vector y, double* J, int n) {
  try {
    ActiveState active(*storage, t, y, nullptr);
    const Plan& plan = *storage->plan;
    plan.entries[0].leaf->jacobian_calc()(*storage->views[0], Eigen::Map<Matrix>(J, n, n));
    return 0;
  } catch (...) {
    error = std::current_exception();
    return -1;
  }
}

}  // namespace handsim
