#include "framework/internal/ode_solver.h"

namespace handsim {

const std::vector<std::string>& IntegratorNames() {
  static const std::vector<std::string> names = {"cvode-bdf", "cvode-adams", "arkode-erk",
                                                 "rk4",       "rk2",         "euler"};
  return names;
}

std::unique_ptr<OdeSolver> MakeOdeSolver(const SimulatorConfig& config, SolverHooks* hooks,
                                         N_Vector y, SUNContext ctx, double t0,
                                         const std::vector<int>& root_directions,
                                         bool analytic_jacobian) {
  const std::string& name = config.integrator;
  const bool adaptive = name == "cvode-bdf" || name == "cvode-adams" || name == "arkode-erk";
  if (adaptive && (!(config.rtol > 0) || !(config.atol > 0)))
    throw DiagramError("integrator '" + name + "': rtol and atol must be > 0");
  if (config.max_step < 0) throw DiagramError("integrator '" + name + "': max_step must be >= 0");
  if (name == "cvode-bdf" || name == "cvode-adams")
    return MakeCvodeSolver(config, hooks, y, ctx, t0, root_directions, analytic_jacobian);
  if (name == "arkode-erk" || name == "rk4" || name == "rk2" || name == "euler")
    return MakeArkodeSolver(config, hooks, y, ctx, t0, root_directions);
  std::string known;
  for (const auto& n : IntegratorNames()) known += (known.empty() ? "" : ", ") + n;
  throw DiagramError("unknown integrator '" + name + "'; choose one of: " + known);
}

}  // namespace handsim
