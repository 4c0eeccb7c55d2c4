// Cholesky vectors (paper 004 eq 15) against a hand computation and round trips.
#include <catch2/catch.hpp>
#include <random>

#include "learning/cholesky_stiffness.h"

using namespace handsim::learning;
using Catch::Contains;

TEST_CASE("K = L^T L for the upper-triangular L of eq 15, by hand") {
  // L = [2 1 0; 0 3 1; 0 0 1]: K_ij = (column i of L) . (column j of L), columns (2,0,0),
  // (1,3,0), (0,1,1).
  CholeskyVector l;
  l << 2, 1, 0, 3, 1, 1;
  Eigen::Matrix3d expected;
  expected << 4, 2, 0, 2, 10, 3, 0, 3, 2;
  CHECK(StiffnessFromCholeskyVector(l) == expected);
  CHECK((CholeskyVectorFromStiffness(expected) - l).norm() < 1e-14);
}

TEST_CASE("stiffness -> Cholesky vector -> stiffness is the identity on SPD matrices") {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3d a;
    for (int i = 0; i < 9; ++i) a.data()[i] = uniform(rng);
    const Eigen::Matrix3d k = 300.0 * (a * a.transpose() + 0.1 * Eigen::Matrix3d::Identity());
    const CholeskyVector l = CholeskyVectorFromStiffness(k);
    CHECK(l[0] > 0);
    CHECK(l[3] > 0);
    CHECK(l[5] > 0);
    CHECK((StiffnessFromCholeskyVector(l) - k).norm() < 1e-12 * k.norm());
  }
}

TEST_CASE("a Cholesky vector of a matrix that is not SPD is refused") {
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  k(2, 2) = -1.0;
  CHECK_THROWS_WITH(CholeskyVectorFromStiffness(k),
                    Contains("CholeskyVectorFromStiffness") && Contains("positive definite"));
  k(2, 2) = 1.0;
  k(0, 1) = 0.5;
  CHECK_THROWS_WITH(CholeskyVectorFromStiffness(k), Contains("symmetric"));
}
