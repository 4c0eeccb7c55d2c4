// Global minimisation of a smooth function over a box, lower <= x <= upper, by NLopt's global
// algorithms: a multistart (MLSL over a Sobol low-discrepancy sequence, each start polished by a
// bounded SLSQP) or DIRECT-L (deterministic division of the box, then the same polish from its
// best point). Used to check a local solver against the best the box holds (paper 000's inverse
// stiffness model). NLopt appears in no header.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace handsim::solvers {

enum class GlobalBoxAlgorithm {
  kMultistart,  ///< NLopt G_MLSL_LDS with LD_SLSQP local searches
  kDirect,      ///< NLopt GN_DIRECT_L, then an LD_SLSQP polish from its best point
};

struct GlobalBoxSearchOptions {
  GlobalBoxAlgorithm algorithm = GlobalBoxAlgorithm::kMultistart;
  /// Evaluations of the global phase (each local search of the multistart counts), >= 1.
  int max_evaluations = 20000;
  /// Evaluations of one local search (a multistart's, or the final polish), >= 1.
  int max_local_evaluations = 2000;
  /// Seed of NLopt's random numbers (nlopt_srand), so that a search is repeatable; the Sobol
  /// sequence and DIRECT-L are deterministic anyway. NLopt's generator is global: do not run two
  /// searches in parallel threads.
  unsigned long seed = 1;
  /// A local search stops when a step changes f by less than this, relative.
  double local_tolerance = 1e-12;
};

struct GlobalBoxSearchResult {
  Eigen::VectorXd x;    ///< the best point found, within the box
  double value = 0;     ///< f(x)
  int evaluations = 0;  ///< of f, over both phases
};

/// f(x) and, when `gradient` is not null, df/dx written into it (already sized x.size()).
/// A non-finite value is treated as +infinity (a point the search avoids).
using BoxObjective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* gradient)>;

/// The smallest f found over the box. Throws std::invalid_argument for bounds of different sizes,
/// empty, non-finite or crossed, or bad options; std::runtime_error if NLopt fails for another
/// reason than round-off (the best point so far is kept on round-off).
GlobalBoxSearchResult MinimiseOverBox(const BoxObjective& f, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper,
                                      const GlobalBoxSearchOptions& options = {});

/// The smallest f over the box subject to c_i(x) <= 0 for every constraint (smooth, with its
/// gradient as for f): a seeded multistart of bounded SLSQP searches with the constraints (NLopt
/// LD_SLSQP), from the box's centre and then from points drawn uniformly in the box by
/// std::mt19937_64(options.seed), until options.max_evaluations; the best end point whose
/// constraints hold within `constraint_tolerance` is returned (options.algorithm is not used).
/// With no constraints it is MinimiseOverBox. Throws as MinimiseOverBox, and
/// std::runtime_error when no start ends feasible.
GlobalBoxSearchResult MinimiseOverBoxSubjectTo(const BoxObjective& f,
                                               const std::vector<BoxObjective>& constraints,
                                               const Eigen::VectorXd& lower,
                                               const Eigen::VectorXd& upper,
                                               const GlobalBoxSearchOptions& options = {},
                                               double constraint_tolerance = 1e-9);

}  // namespace handsim::solvers
