// The analytic gradients that the NLopt solvers use, against central finite differences of the
// same functions: the SEDS training objective (stable_ds.cc: matrix parameters, gating means and
// log-priors) and the bounded windowed-impedance problem (windowed_impedance.cc: objective with
// and without damping, K free or K = k_scale L L^T, the distance and entry constraints of eq 14).
// At random parameters, every component agrees to 1e-5 of the gradient's largest component.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <random>

#include "learning/gradient_testing.h"
#include "sampling.h"

using namespace handsim::learning;

namespace {

using Function = std::function<double(const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd>)>;

// Central differences with step 1e-6 max(1, |z_i|): truncation error ~h^2, rounding ~eps |f| / h,
// both far below the stated tolerance for these smooth functions of O(1) scaled variables.
void CheckGradient(const Function& f, const Eigen::VectorXd& z) {
  Eigen::VectorXd analytic(z.size()), unused(z.size());
  f(z, analytic);
  const double scale = std::max(analytic.cwiseAbs().maxCoeff(), 1e-12);
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(z[i]));
    Eigen::VectorXd plus = z, minus = z;
    plus[i] += h;
    minus[i] -= h;
    const double difference = (f(plus, unused) - f(minus, unused)) / (2 * h);
    INFO("component " << i << ": analytic " << analytic[i] << ", central difference "
                      << difference);
    CHECK(std::abs(analytic[i] - difference) <= 1e-5 * scale);
  }
}

Eigen::MatrixXd Random(std::mt19937_64& rng, Eigen::Index rows, Eigen::Index cols, double sd) {
  std::normal_distribution<double> normal(0.0, sd);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

}  // namespace

TEST_CASE("the SEDS training objective's analytic gradient matches central differences") {
  std::mt19937_64 rng(21);
  for (const auto& [d, components] : {std::pair{2, 3}, std::pair{3, 2}}) {
    const int n = 40;
    const Eigen::MatrixXd positions = Random(rng, n, d, 0.3);   // [m]
    const Eigen::MatrixXd velocities = Random(rng, n, d, 0.5);  // [m/s]
    const Eigen::VectorXd target = Random(rng, d, 1, 0.1);      // [m]
    std::vector<Eigen::MatrixXd> covariances;
    for (int k = 0; k < components; ++k) {
      const Eigen::MatrixXd a = Random(rng, d, d, 0.2);
      covariances.push_back(a * a.transpose() + 0.02 * Eigen::MatrixXd::Identity(d, d));  // SPD
    }
    // Matrix parameters O(1) [1/s], means within the data [m], log-priors O(1).
    Eigen::VectorXd z(components * (d * d + d + 1));
    z.head(components * d * d) = Random(rng, components * d * d, 1, 1.0);
    z.segment(components * d * d, components * d) = Random(rng, components * d, 1, 0.3);
    z.tail(components) = Random(rng, components, 1, 0.5);
    INFO("d = " << d << ", K = " << components);
    CheckGradient(
        [&](const Eigen::VectorXd& p, Eigen::Ref<Eigen::VectorXd> g) {
          return testing::StableDsObjective(positions, velocities, target, covariances, 1e-3, p, g);
        },
        z);
  }
}

TEST_CASE("the windowed-impedance objective and constraints' gradients match central differences") {
  std::mt19937_64 rng(22);
  const int d = 3, n = 25;
  for (const bool damping : {false, true}) {
    for (const bool psd : {false, true}) {
      testing::ImpedanceProblem problem;
      problem.positions = Random(rng, n, d, 0.01);  // [m]
      problem.forces = Random(rng, n, d, 5.0);      // [N]
      if (damping) {
        problem.velocities = Random(rng, n, d, 0.05);  // [m/s]
        problem.reference_velocity = problem.velocities.colwise().mean().transpose();
      }
      problem.positive_semidefinite = psd;
      problem.k_scale = 500.0;
      problem.d_scale = 20.0;
      problem.x_scale = 0.01;
      problem.centre = problem.positions.colwise().mean().transpose();
      problem.objective_scale = 1.0 / problem.forces.squaredNorm();
      const Eigen::VectorXd z = Random(rng, (damping ? 2 : 1) * d * d + d, 1, 1.0);
      INFO("damping " << damping << ", positive semidefinite " << psd);
      CheckGradient(
          [&](const Eigen::VectorXd& p, Eigen::Ref<Eigen::VectorXd> g) {
            return testing::ImpedanceObjective(problem, p, g);
          },
          z);
      for (const int sample : {0, 7}) {
        CheckGradient(
            [&](const Eigen::VectorXd& p, Eigen::Ref<Eigen::VectorXd> g) {
              return testing::ImpedanceDistanceConstraint(problem, sample, 0.02, p, g);
            },
            z);
      }
      if (psd) {
        for (int col = 0; col < d; ++col) {
          for (int row = col; row < d; ++row) {
            INFO("entry (" << row << ", " << col << ")");
            CheckGradient(
                [&](const Eigen::VectorXd& p, Eigen::Ref<Eigen::VectorXd> g) {
                  return testing::ImpedanceEntryConstraint(problem, row, col, 0.8, p, g);
                },
                z);
          }
        }
      }
    }
  }
}
