// StiffnessDecoupling: the stiffness about the bolt tip moved to the grasp centre (compliance
// centre 40 mm along the axis, by hand) loses its coupling and keeps its diagonal, so its
// compliance centre comes to the grasp centre.
#include "blocks/stiffness/stiffness_decoupling.h"

#include <catch2/catch.hpp>

#include "blocks/stiffness/achievable_stiffness.h"

using namespace handsim;

TEST_CASE("stiffness decoupling removes the translation-rotation blocks and keeps the rest") {
  // Stiffness diag(k, k, k, kr, kr, kr) about the tip (0, 0, L), seen at the grasp centre: the
  // tip moves by (x + L ry, y - L rx, z), so K = T' K_tip T has K(0,4) = k L, K(1,3) = -k L,
  // K(3,3) = K(4,4) = kr + k L^2 (worked by hand for T's two non-unit rows).
  const double k = 500, kr = 0.01, l = 0.04;
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> K = Eigen::Matrix<double, 6, 6>::Zero();
  K.diagonal() << k, k, k, kr + k * l * l, kr + k * l * l, kr;
  K(0, 4) = K(4, 0) = k * l;
  K(1, 3) = K(3, 1) = -k * l;
  K(2, 5) = K(5, 2) = 0.03;  // a z-rz coupling, removed too
  K(0, 1) = K(1, 0) = 1;     // translation-translation: kept (small: K stays positive definite)
  // 40 mm, moved by 13 um by the x-y coupling.
  REQUIRE(stiffness::ComplianceCentreHeight(K) == Approx(l).epsilon(1e-3));
  StiffnessDecoupling block;
  auto context = block.CreateDefaultContext();
  context->FixInputPort(0, Vector(Eigen::Map<const Eigen::Matrix<double, 36, 1>>(K.data())));
  const ConstVectorView y = block.get_output_port("y").Eval(*context);
  const Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> out(y.data());
  CHECK(out(0, 4) == 0.0);
  CHECK(out(4, 0) == 0.0);
  CHECK(out(1, 3) == 0.0);
  CHECK(out(3, 1) == 0.0);
  CHECK(out(2, 5) == 0.0);
  CHECK(out(0, 1) == 1.0);
  CHECK(out(4, 4) == kr + k * l * l);
  CHECK(out(5, 5) == kr);
  CHECK(out(0, 0) == k);
  CHECK(stiffness::ComplianceCentreHeight(out) == Approx(0).margin(1e-15));
}
