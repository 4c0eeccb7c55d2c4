// Engine-internal: the one interface the Simulator drives, implemented over CVODE (BDF, Adams)
// and ARKODE's explicit stepper (Dormand-Prince, and fixed-step RK4 and Euler as custom Butcher
// tables). The solver's state vector wraps the Context's continuous state without copies.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "framework/context.h"
#include "framework/simulator.h"

namespace handsim {

/// What the solvers call back into: right-hand side, witness guards, analytic Jacobian. The
/// callbacks point the Context at the solver's vectors for the duration of the call only.
struct SolverHooks {
  ContextStorage* storage = nullptr;
  std::exception_ptr error;  ///< an exception thrown by a block inside a callback
  /// The end of the current segment when an output jumps there: the solver's evaluations at
  /// exactly this time see the time one rounding step earlier, the jump's left side (the
  /// restart after it sees the right side). kInfinity when the segment ends at no jump.
  double left_limit_at = kInfinity;
  /// When not empty (SimulatorConfig::check_sampled_outputs), every right-hand side runs the
  /// sampled-output check with this as its scratch (Plan::max_sampled_size doubles).
  std::vector<double> sampled_check_scratch;
  int Rhs(double t, N_Vector y, N_Vector ydot);
  int Roots(double t, N_Vector y, double* g);
  int Jacobian(double t, N_Vector y, double* column_major_J, int n);
};

class OdeSolver {
 public:
  enum Outcome { kStep = 0, kStopTime = 1, kRoot = 2, kFailed = -1 };
  virtual ~OdeSolver() = default;
  /// Restarts the solver at time t from the current contents of y.
  virtual void Restart(double t) = 0;
  /// One step from the current time, never past t_stop (reached exactly when hit).
  virtual Outcome Step(double t_stop, double* t_reached) = 0;
  /// The solver's dense output at a time inside the last step.
  virtual void Interpolate(double t, N_Vector out) = 0;
  /// After kRoot: roots[i] != 0 for every witness that crossed zero.
  virtual void RootsFound(int* roots) = 0;
  /// Solver counters accumulated over restarts.
  virtual void AddStatistics(SimulatorStatistics* stats) const = 0;
  /// The solver's own message for the last failure.
  const std::string& last_error() const { return last_error_; }

 protected:
  std::string last_error_;
};

/// Creates the integrator `config.integrator` over `y` (size n). `root_directions` has one
/// entry per witness (+1 rising, -1 falling, 0 both). Throws DiagramError for an unknown name.
std::unique_ptr<OdeSolver> MakeOdeSolver(const SimulatorConfig& config, SolverHooks* hooks,
                                         N_Vector y, SUNContext sunctx, double t0,
                                         const std::vector<int>& root_directions,
                                         bool analytic_jacobian);

std::unique_ptr<OdeSolver> MakeCvodeSolver(const SimulatorConfig& config, SolverHooks* hooks,
                                           N_Vector y, SUNContext sunctx, double t0,
                                           const std::vector<int>& root_directions,
                                           bool analytic_jacobian);
std::unique_ptr<OdeSolver> MakeArkodeSolver(const SimulatorConfig& config, SolverHooks* hooks,
                                            N_Vector y, SUNContext sunctx, double t0,
                                            const std::vector<int>& root_directions);

}  // namespace handsim
