// ARKODE's explicit Runge-Kutta stepper behind the OdeSolver interface: "arkode-erk" is the
// adaptive Dormand-Prince 5(4) pair; "rk4", "rk2" (Heun) and "euler" are the
// classical fixed-step methods, given to ARKODE as Butcher tables so that they share its stop
// times and root finding.
#include <arkode/arkode_erkstep.h>

#include <cstdlib>

#include "framework/internal/ode_solver.h"

namespace handsim {

namespace {

int ArkRhs(double t, N_Vector y, N_Vector ydot, void* data) {
  return static_cast<SolverHooks*>(data)->Rhs(t, y, ydot);
}
int ArkRoots(double t, N_Vector y, double* g, void* data) {
  return static_cast<SolverHooks*>(data)->Roots(t, y, g);
}
void ArkError(int, const char* module, const char* function, char* msg, void* data) {
  *static_cast<std::string*>(data) = std::string(module) + "/" + function + ": " + msg;
}

std::string FlagName(int flag) {
  char* name = ERKStepGetReturnFlagName(flag);
  std::string s = name;
  std::free(name);
  return s;
}

// Classical fourth-order Runge-Kutta. ARKODE 6.4 takes the last stage of a table whose last
// node is c_s = 1 as f(t_n+1, y_n+1) for the next step (first same as last); for this table the
// last stage is f(t_n + h, y_n + h k3), so the next step must start from a fresh f(t_n, y_n):
// the solver restarts before every step (RestartsEachStep). With root finding, where a restart
// would resume from the interpolated state at a root, the table carries a fifth stage
// f(t + h, y_new) of weight 0 instead, which makes the reuse exact at one more RHS per step.
ARKodeButcherTable FixedStepTable(const std::string& name, bool first_same_as_last) {
  if (name == "euler") {
    double c[] = {0}, A[] = {0}, b[] = {1};
    return ARKodeButcherTable_Create(1, 1, 0, c, A, b, nullptr);
  }
  if (name == "rk2") {
    // Heun's method, second order: k1 = f(t, y), k2 = f(t + h, y + h k1), y_n+1 = y_n + h (k1 +
    // k2) / 2. Its last node is 1, so it is handled as rk4 is (below): a restart before every
    // step, or with witnesses a weightless third stage f(t + h, y_n+1). The explicit midpoint
    // rule, whose last node is 1/2, would make ARKODE evaluate f(t + h, y_n+1) after every step
    // for its interpolant: a wasted third evaluation whenever a periodic update restarts it.
    if (!first_same_as_last) {
      double c[] = {0, 1}, A[] = {0, 0, 1, 0}, b[] = {0.5, 0.5};
      return ARKodeButcherTable_Create(2, 2, 0, c, A, b, nullptr);
    }
    double c[] = {0, 1, 1}, A[] = {0, 0, 0, 1, 0, 0, 0.5, 0.5, 0}, b[] = {0.5, 0.5, 0};
    return ARKodeButcherTable_Create(3, 2, 0, c, A, b, nullptr);
  }
  if (!first_same_as_last) {
    double c[] = {0, 0.5, 0.5, 1};
    double A[] = {0,   0,   0, 0,  //
                  0.5, 0,   0, 0,  //
                  0,   0.5, 0, 0,  //
                  0,   0,   1, 0};
    double b[] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
    return ARKodeButcherTable_Create(4, 4, 0, c, A, b, nullptr);
  }
  double c[] = {0, 0.5, 0.5, 1, 1};
  double A[] = {0,       0,       0,       0,       0,  //
                0.5,     0,       0,       0,       0,  //
                0,       0.5,     0,       0,       0,  //
                0,       0,       1,       0,       0,  //
                1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6, 0};
  double b[] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6, 0};
  return ARKodeButcherTable_Create(5, 4, 0, c, A, b, nullptr);
}

// True when ARKODE would take the table's last stage as the next step's first (its node is 1)
// while that stage is not f(t_n+1, y_n+1) (its row of A is not b): the step must then restart
// from a fresh f, or the table must carry the exact last stage (FixedStepTable's
// first_same_as_last).
bool ReusesInexactLastStage(ARKodeButcherTable table) {
  const int s = table->stages;
  if (s < 2 || table->c[s - 1] != 1.0) return false;
  for (int j = 0; j < s; ++j)
    if (table->A[s - 1][j] != table->b[j]) return true;
  return false;
}

class ArkodeSolver final : public OdeSolver {
 public:
  ArkodeSolver(const SimulatorConfig& config, SolverHooks* hooks, N_Vector y, SUNContext ctx,
               double t0, const std::vector<int>& root_directions)
      : y_(y) {
    mem_ = ERKStepCreate(ArkRhs, t0, y, ctx);
    if (mem_ == nullptr) throw SimulationError("ERKStepCreate failed");
    Check(ERKStepSetErrHandlerFn(mem_, ArkError, &last_error_), "ERKStepSetErrHandlerFn");
    Check(ERKStepSetUserData(mem_, hooks), "ERKStepSetUserData");
    Check(ERKStepSetMaxNumSteps(mem_, 1000000), "ERKStepSetMaxNumSteps");
    if (config.integrator == "arkode-erk") {
      Check(ERKStepSetTableNum(mem_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
      Check(ERKStepSStolerances(mem_, config.rtol, config.atol), "ERKStepSStolerances");
      if (config.max_step > 0) Check(ERKStepSetMaxStep(mem_, config.max_step), "ERKStepSetMaxStep");
    } else {
      if (!(config.fixed_step > 0))
        throw DiagramError("integrator '" + config.integrator +
                           "' needs a fixed step > 0 (SimulatorConfig::fixed_step)");
      // Euler's single stage has c = 0: nothing is reused, no restarts are needed.
      table_ = FixedStepTable(config.integrator, false);
      if (ReusesInexactLastStage(table_)) {
        if (root_directions.empty()) {
          restart_each_step_ = true;
        } else {
          ARKodeButcherTable_Free(table_);
          table_ = FixedStepTable(config.integrator, true);
        }
      }
      Check(ERKStepSetTable(mem_, table_), "ERKStepSetTable");
      Check(ERKStepSetFixedStep(mem_, config.fixed_step), "ERKStepSetFixedStep");
    }
    if (!root_directions.empty()) {
      directions_ = root_directions;
      Check(ERKStepRootInit(mem_, static_cast<int>(directions_.size()), ArkRoots),
            "ERKStepRootInit");
      Check(ERKStepSetRootDirection(mem_, directions_.data()), "ERKStepSetRootDirection");
      Check(ERKStepSetNoInactiveRootWarn(mem_), "ERKStepSetNoInactiveRootWarn");
    }
  }

  ~ArkodeSolver() override {
    ERKStepFree(&mem_);
    if (table_ != nullptr) ARKodeButcherTable_Free(table_);
  }

  void Restart(double t) override {
    Check(ERKStepReset(mem_, t, y_), "ERKStepReset");
    restarted_ = true;
  }

  Outcome Step(double t_stop, double* t) override {
    if (restart_each_step_ && !restarted_) {
      double t_now = 0;
      Check(ERKStepGetCurrentTime(mem_, &t_now), "ERKStepGetCurrentTime");
      Restart(t_now);
    }
    restarted_ = false;
    int flag = ERKStepSetStopTime(mem_, t_stop);
    if (flag == ARK_SUCCESS) flag = ERKStepEvolve(mem_, t_stop, y_, t, ARK_ONE_STEP);
    switch (flag) {
      case ARK_SUCCESS:
        return kStep;
      case ARK_TSTOP_RETURN:
        return kStopTime;
      case ARK_ROOT_RETURN:
        return kRoot;
      default:
        last_error_ = FlagName(flag) + (last_error_.empty() ? "" : " (" + last_error_ + ")");
        return kFailed;
    }
  }

  void Interpolate(double t, N_Vector out) override {
    Check(ERKStepGetDky(mem_, t, 0, out), "ERKStepGetDky");
  }

  void RootsFound(int* roots) override {
    Check(ERKStepGetRootInfo(mem_, roots), "ERKStepGetRootInfo");
  }

  void AddStatistics(SimulatorStatistics* s) const override {
    long steps = 0, nfe = 0, ng = 0;
    ERKStepGetNumSteps(mem_, &steps);
    ERKStepGetNumRhsEvals(mem_, &nfe);
    if (!directions_.empty()) ERKStepGetNumGEvals(mem_, &ng);
    s->steps += steps;
    s->rhs_evaluations += nfe;
    s->root_evaluations += ng;
  }

 private:
  void Check(int flag, const char* what) {
    if (flag < 0)
      throw SimulationError(std::string(what) + " failed: " + FlagName(flag) +
                            (last_error_.empty() ? "" : " (" + last_error_ + ")"));
  }

  void* mem_ = nullptr;
  N_Vector y_;
  ARKodeButcherTable table_ = nullptr;
  std::vector<int> directions_;
  bool restart_each_step_ = false;  ///< see FixedStepTable
  bool restarted_ = true;           ///< no step since the last Restart (or creation)
};

}  // namespace

std::unique_ptr<OdeSolver> MakeArkodeSolver(const SimulatorConfig& config, SolverHooks* hooks,
                                            N_Vector y, SUNContext ctx, double t0,
                                            const std::vector<int>& root_directions) {
  return std::make_unique<ArkodeSolver>(config, hooks, y, ctx, t0, root_directions);
}

}  // namespace handsim
