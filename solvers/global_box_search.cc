#include "solvers/global_box_search.h"

#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace handsim::solvers {

namespace {

[[noreturn]] void Fail(const std::string& what) {
  throw std::invalid_argument("handsim::solvers::MinimiseOverBox: " + what);
}

// The objective as NLopt calls it, keeping the best point of every evaluation: a search that
// ends on round-off or at its evaluation limit still returns the best point it saw.
struct Tracker {
  const BoxObjective* f = nullptr;
  Eigen::VectorXd best_x;
  double best_value = std::numeric_limits<double>::infinity();
  int evaluations = 0;
};

double Evaluate(const std::vector<double>& x, std::vector<double>& gradient, void* data) {
  auto* tracker = static_cast<Tracker*>(data);
  const Eigen::Map<const Eigen::VectorXd> x_map(x.data(), static_cast<Eigen::Index>(x.size()));
  const Eigen::VectorXd point = x_map;
  Eigen::VectorXd g;
  if (!gradient.empty()) g = Eigen::VectorXd::Zero(point.size());
  double value = (*tracker->f)(point, gradient.empty() ? nullptr : &g);
  ++tracker->evaluations;
  if (!std::isfinite(value)) {
    value = HUGE_VAL;
    if (!gradient.empty()) g.setZero();
  }
  if (!gradient.empty()) Eigen::Map<Eigen::VectorXd>(gradient.data(), point.size()) = g;
  if (value < tracker->best_value) {
    tracker->best_value = value;
    tracker->best_x = point;
  }
  return value;
}

void CheckArguments(const BoxObjective& f, const Eigen::VectorXd& lower,
                    const Eigen::VectorXd& upper, const GlobalBoxSearchOptions& options) {
  if (!f) Fail("no objective");
  if (lower.size() == 0 || lower.size() != upper.size())
    Fail("the bounds must be non-empty and of one size (" + std::to_string(lower.size()) +
         " lower, " + std::to_string(upper.size()) + " upper)");
  for (Eigen::Index i = 0; i < lower.size(); ++i)
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(lower[i] <= upper[i]))
      Fail("bound " + std::to_string(i) + " must be finite with lower <= upper");
  if (options.max_evaluations < 1 || options.max_local_evaluations < 1)
    Fail("max_evaluations and max_local_evaluations must be >= 1");
  if (!(options.local_tolerance >= 0)) Fail("local_tolerance must be >= 0");
}

std::vector<double> StdVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

nlopt::opt LocalSearch(unsigned n, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                       const GlobalBoxSearchOptions& options) {
  // SLSQP: bounded L-BFGS (LD_LBFGS) ended in a generic NLopt failure on paper 000's ratio
  // problem with bounds 1000 apart; SLSQP and MMA did not, and SLSQP took a third of MMA's time.
  nlopt::opt local(nlopt::LD_SLSQP, n);
  local.set_lower_bounds(StdVector(lower));
  local.set_upper_bounds(StdVector(upper));
  local.set_ftol_rel(options.local_tolerance);
  local.set_maxeval(options.max_local_evaluations);
  return local;
}

// Runs `optimiser` from x; round-off and the evaluation limit end it normally (the tracker holds
// the best point), anything else is an error.
void Run(nlopt::opt& optimiser, std::vector<double> x) {
  double value = 0;
  try {
    optimiser.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    // the tracker holds the best point so far
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("handsim::solvers::MinimiseOverBox: NLopt failed: ") +
                             e.what());
  }
}

}  // namespace

GlobalBoxSearchResult MinimiseOverBox(const BoxObjective& f, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper,
                                      const GlobalBoxSearchOptions& options) {
  CheckArguments(f, lower, upper, options);

  const auto n = static_cast<unsigned>(lower.size());
  Tracker tracker;
  tracker.f = &f;
  nlopt::srand(options.seed);
  const nlopt::algorithm global =
      options.algorithm == GlobalBoxAlgorithm::kMultistart ? nlopt::G_MLSL_LDS : nlopt::GN_DIRECT_L;
  nlopt::opt search(global, n);
  search.set_lower_bounds(StdVector(lower));
  search.set_upper_bounds(StdVector(upper));
  search.set_min_objective(Evaluate, &tracker);
  search.set_maxeval(options.max_evaluations);
  if (options.algorithm == GlobalBoxAlgorithm::kMultistart)
    search.set_local_optimizer(LocalSearch(n, lower, upper, options));
  Run(search, StdVector(0.5 * (lower + upper)));

  // Polish the best point (DIRECT-L only brackets it; for the multistart it is a cheap check).
  nlopt::opt polish = LocalSearch(n, lower, upper, options);
  polish.set_min_objective(Evaluate, &tracker);
  // (Clamped: NLopt refuses a start outside the box, and a local search may end one ulp out.)
  if (tracker.best_x.size() == n)
    Run(polish, StdVector(tracker.best_x.cwiseMax(lower).cwiseMin(upper)));

  if (tracker.best_x.size() != n)
    throw std::runtime_error(
        "handsim::solvers::MinimiseOverBox: no finite value of the objective in the box");
  GlobalBoxSearchResult result;
  result.x = tracker.best_x.cwiseMax(lower).cwiseMin(upper);
  result.value = tracker.best_value;
  result.evaluations = tracker.evaluations;
  return result;
}

namespace {

struct Constraint {
  const BoxObjective* c = nullptr;
};

double EvaluateConstraint(unsigned n, const double* x, double* gradient, void* data) {
  const BoxObjective& c = *static_cast<Constraint*>(data)->c;
  const Eigen::Map<const Eigen::VectorXd> x_map(x, n);
  Eigen::VectorXd g;
  if (gradient != nullptr) g = Eigen::VectorXd::Zero(n);
  const double value = c(x_map, gradient != nullptr ? &g : nullptr);
  if (gradient != nullptr) Eigen::Map<Eigen::VectorXd>(gradient, n) = g;
  return std::isfinite(value) ? value : HUGE_VAL;
}

}  // namespace

GlobalBoxSearchResult MinimiseOverBoxSubjectTo(const BoxObjective& f,
                                               const std::vector<BoxObjective>& constraints,
                                               const Eigen::VectorXd& lower,
                                               const Eigen::VectorXd& upper,
                                               const GlobalBoxSearchOptions& options,
                                               double constraint_tolerance) {
  if (constraints.empty()) return MinimiseOverBox(f, lower, upper, options);
  CheckArguments(f, lower, upper, options);
  if (!(constraint_tolerance >= 0)) Fail("constraint_tolerance must be >= 0");
  for (const BoxObjective& c : constraints)
    if (!c) Fail("an empty constraint");

  const auto n = static_cast<unsigned>(lower.size());
  std::vector<Constraint> data(constraints.size());
  for (std::size_t i = 0; i < constraints.size(); ++i) data[i].c = &constraints[i];
  auto violation = [&](const Eigen::VectorXd& x) {
    double worst = 0;
    for (const BoxObjective& c : constraints) worst = std::max(worst, c(x, nullptr));
    return worst;
  };

  std::mt19937_64 random(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  GlobalBoxSearchResult best;
  best.value = std::numeric_limits<double>::infinity();
  int evaluations = 0;
  for (int start = 0; evaluations < options.max_evaluations; ++start) {
    // The box's centre first, then uniform draws.
    Eigen::VectorXd x0 = 0.5 * (lower + upper);
    if (start > 0)
      for (Eigen::Index i = 0; i < x0.size(); ++i)
        x0[i] = lower[i] + (upper[i] - lower[i]) * unit(random);
    Tracker tracker;
    tracker.f = &f;
    nlopt::opt local = LocalSearch(n, lower, upper, options);
    local.set_min_objective(Evaluate, &tracker);
    for (Constraint& c : data) local.add_inequality_constraint(EvaluateConstraint, &c, 0.0);
    std::vector<double> x = StdVector(x0);
    double value = 0;
    try {
      local.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
    } catch (const std::runtime_error&) {
      // A generic failure of one start (SLSQP from an infeasible point can end so): next start.
    }
    evaluations += std::max(tracker.evaluations, 1);
    const Eigen::VectorXd end =
        Eigen::Map<const Eigen::VectorXd>(x.data(), n).cwiseMax(lower).cwiseMin(upper);
    if (violation(end) > constraint_tolerance) continue;
    const double end_value = f(end, nullptr);
    if (end_value < best.value) {
      best.value = end_value;
      best.x = end;
    }
  }
  best.evaluations = evaluations;
  if (best.x.size() != n)
    throw std::runtime_error(
        "handsim::solvers::MinimiseOverBoxSubjectTo: no feasible point found in the box");
  return best;
}

}  // namespace handsim::solvers
