// CVODE behind the OdeSolver interface: "cvode-bdf" (Newton with a dense direct solver; the
// Jacobian by CVODE's difference quotients unless the root leaf declares one) and "cvode-adams"
// (fixed-point iteration, for non-stiff problems).
#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cstdlib>

#include "framework/internal/ode_solver.h"

namespace handsim {

namespace {

int CvodeRhs(double t, N_Vector y, N_Vector ydot, void* data) {
  return static_cast<SolverHooks*>(data)->Rhs(t, y, ydot);
}
int CvodeRoots(double t, N_Vector y, double* g, void* data) {
  return static_cast<SolverHooks*>(data)->Roots(t, y, g);
}
int CvodeJacobian(double t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
                  N_Vector) {
  return static_cast<SolverHooks*>(data)->Jacobian(t, y, SUNDenseMatrix_Data(J),
                                                   static_cast<int>(SUNDenseMatrix_Rows(J)));
}
void CvodeError(int, const char* module, const char* function, char* msg, void* data) {
  *static_cast<std::string*>(data) = std::string(module) + "/" + function + ": " + msg;
}

std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name;
  std::free(name);
  return s;
}

class CvodeSolver final : public OdeSolver {
 public:
  CvodeSolver(const SimulatorConfig& config, SolverHooks* hooks, N_Vector y, SUNContext ctx,
              double t0, const std::vector<int>& root_directions, bool analytic_jacobian)
      : y_(y) {
    const bool bdf = config.integrator == "cvode-bdf";
    mem_ = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx);
    if (mem_ == nullptr) throw SimulationError("CVodeCreate failed");
    Check(CVodeSetErrHandlerFn(mem_, CvodeError, &last_error_), "CVodeSetErrHandlerFn");
    Check(CVodeInit(mem_, CvodeRhs, t0, y), "CVodeInit");
    Check(CVodeSetUserData(mem_, hooks), "CVodeSetUserData");
    Check(CVodeSStolerances(mem_, config.rtol, config.atol), "CVodeSStolerances");
    Check(CVodeSetMaxNumSteps(mem_, 1000000), "CVodeSetMaxNumSteps");
    if (config.max_step > 0) Check(CVodeSetMaxStep(mem_, config.max_step), "CVodeSetMaxStep");
    const sunindextype n = N_VGetLength(y);
    if (bdf) {
      matrix_ = SUNDenseMatrix(n, n, ctx);
      linear_solver_ = SUNLinSol_Dense(y, matrix_, ctx);
      Check(CVodeSetLinearSolver(mem_, linear_solver_, matrix_), "CVodeSetLinearSolver");
      if (analytic_jacobian) Check(CVodeSetJacFn(mem_, CvodeJacobian), "CVodeSetJacFn");
    } else {
      nonlinear_solver_ = SUNNonlinSol_FixedPoint(y, 0, ctx);
      Check(CVodeSetNonlinearSolver(mem_, nonlinear_solver_), "CVodeSetNonlinearSolver");
    }
    if (!root_directions.empty()) {
      directions_ = root_directions;
      Check(CVodeRootInit(mem_, static_cast<int>(directions_.size()), CvodeRoots), "CVodeRootInit");
      Check(CVodeSetRootDirection(mem_, directions_.data()), "CVodeSetRootDirection");
      Check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
    }
  }

  ~CvodeSolver() override {
    CVodeFree(&mem_);
    if (linear_solver_ != nullptr) SUNLinSolFree(linear_solver_);
    if (matrix_ != nullptr) SUNMatDestroy(matrix_);
    if (nonlinear_solver_ != nullptr) SUNNonlinSolFree(nonlinear_solver_);
  }

  void Restart(double t) override {
    // CVodeReInit may reset the counters: keep what they held.
    Counters before = Read();
    Check(CVodeReInit(mem_, t, y_), "CVodeReInit");
    Counters after = Read();
    base_ = base_ + before - after;
  }

  Outcome Step(double t_stop, double* t) override {
    int flag = CVodeSetStopTime(mem_, t_stop);
    if (flag == CV_SUCCESS) flag = CVode(mem_, t_stop, y_, t, CV_ONE_STEP);
    switch (flag) {
      case CV_SUCCESS:
        return kStep;
      case CV_TSTOP_RETURN:
        return kStopTime;
      case CV_ROOT_RETURN:
        return kRoot;
      default:
        last_error_ = FlagName(flag) + (last_error_.empty() ? "" : " (" + last_error_ + ")");
        return kFailed;
    }
  }

  void Interpolate(double t, N_Vector out) override {
    Check(CVodeGetDky(mem_, t, 0, out), "CVodeGetDky");
  }

  void RootsFound(int* roots) override { Check(CVodeGetRootInfo(mem_, roots), "CVodeGetRootInfo"); }

  void AddStatistics(SimulatorStatistics* s) const override {
    Counters c = base_ + Read();
    s->steps += c.steps;
    s->rhs_evaluations += c.rhs + c.jac_rhs;
    s->jacobian_rhs_evaluations += c.jac_rhs;
    s->jacobian_evaluations += c.jac;
    s->root_evaluations += c.roots;
  }

 private:
  struct Counters {
    long steps = 0, rhs = 0, jac_rhs = 0, jac = 0, roots = 0;
    Counters operator+(const Counters& o) const {
      return {steps + o.steps, rhs + o.rhs, jac_rhs + o.jac_rhs, jac + o.jac, roots + o.roots};
    }
    Counters operator-(const Counters& o) const {
      return {steps - o.steps, rhs - o.rhs, jac_rhs - o.jac_rhs, jac - o.jac, roots - o.roots};
    }
  };
  Counters Read() const {
    Counters c;
    CVodeGetNumSteps(mem_, &c.steps);
    CVodeGetNumRhsEvals(mem_, &c.rhs);
    if (linear_solver_ != nullptr) {
      CVodeGetNumLinRhsEvals(mem_, &c.jac_rhs);
      CVodeGetNumJacEvals(mem_, &c.jac);
    }
    if (!directions_.empty()) CVodeGetNumGEvals(mem_, &c.roots);
    return c;
  }
  void Check(int flag, const char* what) {
    if (flag < 0)
      throw SimulationError(std::string(what) + " failed: " + FlagName(flag) +
                            (last_error_.empty() ? "" : " (" + last_error_ + ")"));
  }

  void* mem_ = nullptr;
  N_Vector y_;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  SUNNonlinearSolver nonlinear_solver_ = nullptr;
  std::vector<int> directions_;
  Counters base_;
};

}  // namespace

std::unique_ptr<OdeSolver> MakeCvodeSolver(const SimulatorConfig& config, SolverHooks* hooks,
                                           N_Vector y, SUNContext ctx, double t0,
                                           const std::vector<int>& root_directions,
                                           bool analytic_jacobian) {
  return std::make_unique<CvodeSolver>(config, hooks, y, ctx, t0, root_directions,
                                       analytic_jacobian);
}

}  // namespace handsim
