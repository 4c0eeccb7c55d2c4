// Registered diagrams run by name with parameters by path; one prepared diagram runs from many
// threads with identical results.
#include "diagrams/run.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <thread>

using namespace handsim;
using Catch::Contains;

TEST_CASE("the example diagrams are registered and an unknown name suggests the closest") {
  const DiagramRegistry& r = BuiltinDiagrams();
  CHECK(r.Find("mass_spring_pid").duration > 0);
  CHECK_THROWS_WITH(r.Find("mass_spring"), Contains("closest: mass_spring_pid"));
}

TEST_CASE("a registered diagram tracks its set-point and logs every exported output") {
  const PreparedDiagram prepared(BuiltinDiagrams().Find("mass_spring_pid"));
  const RunResult result = prepared.Run(prepared.DefaultRequest());
  REQUIRE(result.ok);
  CHECK(result.log.columns ==
        std::vector<std::string>{"setpoint", "position", "velocity", "force"});
  // Logged every 1 ms from 0 to 4 s inclusive.
  CHECK(result.log.rows() == 4001);
  // The loop is linear while the force stays within its limits, so after the transient the
  // tracking error of the set-point 0.05 - 0.05 cos(pi t) is a sinusoid of amplitude
  // 0.05 |1 / (1 + C(jw) P(jw))| at w = pi rad/s, with P = 1/(m s^2 + c s + k) and
  // C = Kp + Ki/s + Kd s/(Tf s + 1) (the gains of diagrams/examples.cc).
  const std::complex<double> s(0, M_PI);
  const double m = 1, c = 2, k = 100, kp = 2000, ki = 5000, kd = 100, tf = 0.002;
  const std::complex<double> loop =
      (kp + ki / s + kd * s / (tf * s + 1.0)) / (m * s * s + c * s + k);
  const double amplitude = 0.05 * std::abs(1.0 / (1.0 + loop));
  const auto sp = result.log.Column("setpoint");
  const auto x = result.log.Column("position");
  double worst = 0;
  for (int r = 2000; r < result.log.rows(); ++r) worst = std::max(worst, std::abs(sp[r] - x[r]));
  CHECK(worst == Approx(amplitude).epsilon(0.03));
  for (double f : result.log.Column("force")) CHECK(std::abs(f) < 60);  // never saturated
}

TEST_CASE("parameters set by path change the run, bad ones are refused before it starts") {
  const PreparedDiagram prepared(BuiltinDiagrams().Find("mass_spring_pid"));
  RunRequest request = prepared.DefaultRequest();
  request.t_final = 1.0;
  // Without a controller the mass never moves: the force is zero.
  request.parameters = {{"controller.Kp", Matrix::Zero(1, 1)},
                        {"controller.Ki", Matrix::Zero(1, 1)},
                        {"controller.Kd", Matrix::Zero(1, 1)}};
  const RunResult still = prepared.Run(request);
  REQUIRE(still.ok);
  for (double f : still.log.Column("force")) CHECK(f == 0.0);
  // The solver's linear algebra leaves round-off of order 1e-23 m, not motion.
  CHECK(std::abs(still.log.Column("position").back()) < 1e-15);
  request.parameters = {{"plant.mass", Matrix::Constant(1, 1, -1.0)}};
  CHECK_THROWS_WITH(prepared.Run(request), Contains("plant.mass") && Contains("[kg]"));
}

TEST_CASE("one prepared diagram gives identical results from several threads") {
  const PreparedDiagram prepared(BuiltinDiagrams().Find("mass_spring_pid_discrete"));
  RunRequest request = prepared.DefaultRequest();
  request.t_final = 1.0;
  const RunResult serial = prepared.Run(request);
  std::vector<RunResult> results(3);
  std::vector<std::thread> threads;
  for (int i = 0; i < 3; ++i) threads.emplace_back([&, i] { results[i] = prepared.Run(request); });
  for (auto& t : threads) t.join();
  for (const RunResult& r : results) {
    CHECK(r.log.values == serial.log.values);
    CHECK(r.statistics.steps == serial.statistics.steps);
  }
}
