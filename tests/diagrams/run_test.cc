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

TEST_CASE("a stop condition ends the run once its output reaches the threshold") {
  // mass_spring_pid with a stop at position >= 0.05 m: the set-point 0.05 - 0.05 cos(pi t)
  // brings it there shortly after t = 0.5 s; the run must end there, with that state logged.
  DiagramEntry entry = BuiltinDiagrams().Find("mass_spring_pid");
  entry.stop = {"position", 0.05, "halfway"};
  entry.simulator.max_step = 1e-3;  // the monitor is checked after every step: at most 1 ms late
  const PreparedDiagram prepared(entry);
  const RunResult stopped = prepared.Run(prepared.DefaultRequest());
  REQUIRE(stopped.ok);
  CHECK(stopped.stopped);
  CHECK(stopped.t_reached < 1.0);
  CHECK(stopped.log.Column("position").back() >= 0.05);
  // The same run without it: the stop is within one step (1 ms) after the first logged time the
  // position reaches 0.05 m, and everything before it is unchanged.
  RunRequest full_request = prepared.DefaultRequest();
  full_request.use_stop_condition = false;
  const RunResult full = prepared.Run(full_request);
  REQUIRE(full.ok);
  CHECK_FALSE(full.stopped);
  CHECK(full.t_reached == Approx(entry.duration));
  const std::vector<double> x = full.log.Column("position");
  int first = 0;
  while (x[first] < 0.05) ++first;
  CHECK(stopped.t_reached <= full.log.times[first] + 1e-3 + 1e-12);
  CHECK(stopped.t_reached > full.log.times[first - 1]);
  const int shared = stopped.log.rows() - 1;  // all but the final row, at the stop time
  const std::size_t n = shared * stopped.log.columns.size();
  CHECK(std::equal(stopped.log.values.begin(), stopped.log.values.begin() + n,
                   full.log.values.begin()));

  DiagramEntry wrong = entry;
  wrong.stop.output = "positon";
  CHECK_THROWS_WITH(PreparedDiagram(wrong), Contains("'positon' is not an exported output"));
}
