// The global search over a box (solvers/global_box_search.h) on functions whose global minimum
// is known in closed form: a shifted Rastrigin function, whose many local minima trap a local
// search from the box's centre; a linear function, whose minimum is a corner of the box; and a
// constrained problem whose feasible set (outside a disc) is not convex.
#include "solvers/global_box_search.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace handsim::solvers {
namespace {

// f(x) = sum_i (d_i^2 + 10 (1 - cos(2 pi d_i))), d = x - shift: >= 0, zero only at x = shift,
// with a local minimum near every point of the integer lattice around it.
double ShiftedRastrigin(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) {
  const Eigen::Vector2d shift(1.3, -2.7);
  double f = 0;
  for (int i = 0; i < 2; ++i) {
    const double d = x[i] - shift[i];
    f += d * d + 10 * (1 - std::cos(2 * std::numbers::pi * d));
    if (gradient != nullptr)
      (*gradient)[i] = 2 * d + 20 * std::numbers::pi * std::sin(2 * std::numbers::pi * d);
  }
  return f;
}

}  // namespace

TEST_CASE("the global box search finds the global minimum among many local ones") {
  const Eigen::Vector2d lower(-5, -5), upper(5, 5);
  // The trap: from the box's centre (d = (-1.3, 2.7), f = 35.2) a local search ends in a local
  // minimum near an integer d, f ~ |d|^2 >= 1. DIRECT-L with one evaluation is only the polish
  // from the centre.
  GlobalBoxSearchOptions local_only;
  local_only.algorithm = GlobalBoxAlgorithm::kDirect;
  local_only.max_evaluations = 1;
  CHECK(MinimiseOverBox(ShiftedRastrigin, lower, upper, local_only).value > 0.9);
  for (const GlobalBoxAlgorithm algorithm :
       {GlobalBoxAlgorithm::kMultistart, GlobalBoxAlgorithm::kDirect}) {
    INFO("algorithm " << static_cast<int>(algorithm));
    GlobalBoxSearchOptions options;
    options.algorithm = algorithm;
    options.max_evaluations = 5000;
    const GlobalBoxSearchResult r = MinimiseOverBox(ShiftedRastrigin, lower, upper, options);
    CHECK(r.value == Approx(0).margin(1e-10));
    CHECK(r.x[0] == Approx(1.3).margin(1e-6));
    CHECK(r.x[1] == Approx(-2.7).margin(1e-6));
    CHECK(r.evaluations > 0);
    // Repeatable: the same options give the same point.
    const GlobalBoxSearchResult again = MinimiseOverBox(ShiftedRastrigin, lower, upper, options);
    CHECK((again.x - r.x).norm() == 0.0);
  }
}

TEST_CASE("the global box search finds a minimum on the box's corner") {
  // f = -x1 + 2 x2 on [0, 1] x [-1, 3]: smallest at (1, -1), f = -3.
  const BoxObjective f = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g != nullptr) *g = Eigen::Vector2d(-1, 2);
    return -x[0] + 2 * x[1];
  };
  for (const GlobalBoxAlgorithm algorithm :
       {GlobalBoxAlgorithm::kMultistart, GlobalBoxAlgorithm::kDirect}) {
    GlobalBoxSearchOptions options;
    options.algorithm = algorithm;
    options.max_evaluations = 500;
    const GlobalBoxSearchResult r =
        MinimiseOverBox(f, Eigen::Vector2d(0, -1), Eigen::Vector2d(1, 3), options);
    CHECK(r.value == Approx(-3).margin(1e-12));
    CHECK(r.x[0] == Approx(1).margin(1e-12));
    CHECK(r.x[1] == Approx(-1).margin(1e-12));
  }
}

TEST_CASE("the constrained multistart finds the minimum outside a disc") {
  // min x1 + 2 x2 on [0, 2]^2 subject to x1^2 + x2^2 >= 1: the feasible set is the box minus the
  // quarter disc; the minimum is (1, 0), f = 1 (on the disc, x1 + 2 x2 is least where x2 = 0).
  const BoxObjective f = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g != nullptr) *g = Eigen::Vector2d(1, 2);
    return x[0] + 2 * x[1];
  };
  const BoxObjective outside = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g != nullptr) *g = -2 * x;
    return 1 - x.squaredNorm();
  };
  GlobalBoxSearchOptions options;
  options.max_evaluations = 2000;
  const GlobalBoxSearchResult r = MinimiseOverBoxSubjectTo(f, {outside}, Eigen::Vector2d::Zero(),
                                                           Eigen::Vector2d::Constant(2), options);
  CHECK(r.value == Approx(1).margin(1e-8));
  CHECK(r.x[0] == Approx(1).margin(1e-6));
  CHECK(r.x[1] == Approx(0).margin(1e-6));
  CHECK(outside(r.x, nullptr) <= 1e-9);
  // An empty feasible set: x1^2 + x2^2 >= 100 cannot hold in the box.
  const BoxObjective far = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g != nullptr) *g = -2 * x;
    return 100 - x.squaredNorm();
  };
  CHECK_THROWS_WITH(MinimiseOverBoxSubjectTo(f, {far}, Eigen::Vector2d::Zero(),
                                             Eigen::Vector2d::Constant(2), options),
                    Catch::Contains("no feasible point"));
}

TEST_CASE("the global box search refuses bad bounds and options") {
  const BoxObjective f = [](const Eigen::VectorXd& x, Eigen::VectorXd*) { return x.sum(); };
  CHECK_THROWS_WITH(MinimiseOverBox(f, Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)),
                    Catch::Contains("bound 0"));
  CHECK_THROWS_AS(MinimiseOverBox(f, Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 1, 1)),
                  std::invalid_argument);
  CHECK_THROWS_AS(MinimiseOverBox(f, Eigen::Vector2d(0, 0), Eigen::Vector2d(INFINITY, 1)),
                  std::invalid_argument);
  GlobalBoxSearchOptions options;
  options.max_evaluations = 0;
  CHECK_THROWS_WITH(MinimiseOverBox(f, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), options),
                    Catch::Contains("max_evaluations"));
}

}  // namespace handsim::solvers
