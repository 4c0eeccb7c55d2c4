// Paper 002's simulated grasp demonstrations (diagrams/paper002/grasp_demonstration): the
// displacements' roll-pitch-yaw against a rotation built from known angles, and eq 9 under
// quasi-static pushes against its closed form, K_eq9 ~ K^2 (Sigma = K^-1 S K^-1 for a spring
// pushed by forces of covariance S).
#include "diagrams/paper002/grasp_demonstration.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "learning/covariance_stiffness.h"

using namespace handsim;

TEST_CASE("the demonstration's displacements: roll, pitch and yaw of a known rotation") {
  const double roll = 0.1, pitch = -0.2, yaw = 0.3;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  SignalLog log;
  for (int i = 0; i < 7; ++i) log.columns.push_back("pose[" + std::to_string(i) + "]");
  log.times = {0.0};
  log.values = {0.01, -0.02, 0.03, q.w(), q.x(), q.y(), q.z()};
  const Matrix x = DemonstrationDisplacements(log);
  REQUIRE(x.rows() == 1);
  CHECK(x(0, 0) == 0.01);
  CHECK(x(0, 1) == -0.02);
  CHECK(x(0, 2) == 0.03);
  CHECK(x(0, 3) == Approx(roll).margin(1e-12));
  CHECK(x(0, 4) == Approx(pitch).margin(1e-12));
  CHECK(x(0, 5) == Approx(yaw).margin(1e-12));
}

TEST_CASE("eq 9 on quasi-static pushes gives the demonstrator's stiffness squared") {
  // Pushes held 1 s, far longer than the glass's slowest natural period (0.7 s at damping ratio
  // 0.7, settled within about 0.5 s): the displacement is F / k on each axis, its variance
  // S / k^2, and eq 9's k = alpha k^2 / S. Same S on the three force axes (0.5 N) and on the
  // three torque axes, so the ratios are the squared ratios of the demonstrator's stiffness.
  // Statistical: 600 pushes per axis, fixed seeds; the settling transients bias it low a little.
  const PreparedDiagram prepared(BuiltinDiagrams().Find("grasp_demonstration"));
  RunRequest request = prepared.DefaultRequest();
  request.t_final = 600;
  for (const char* axis : {"fx", "fy", "fz", "tx", "ty", "tz"})
    request.parameters.push_back(
        {std::string("push_") + axis + ".sample_period", Matrix::Constant(1, 1, 1.0)});
  const RunResult r = prepared.Run(request);
  REQUIRE(r.ok);
  const Eigen::VectorXd k = learning::StiffnessFromPerturbations(DemonstrationDisplacements(r.log),
                                                                 Eigen::VectorXd::Zero(6), 1.0)
                                .diagonal();
  const DemonstrationGrasp glass = DemonstrationGrasps().front();
  INFO("eq 9: " << k.transpose());
  auto squared_ratio = [](double a, double b) { return (a / b) * (a / b); };
  CHECK(k[2] / k[0] ==
        Approx(squared_ratio(glass.translational[2], glass.translational[0])).epsilon(0.15));
  CHECK(k[1] / k[0] ==
        Approx(squared_ratio(glass.translational[1], glass.translational[0])).epsilon(0.2));
  CHECK(k[4] / k[3] ==
        Approx(squared_ratio(glass.rotational[1], glass.rotational[0])).epsilon(0.2));
  CHECK(k[5] / k[3] == Approx(1.0).epsilon(0.15));
}
