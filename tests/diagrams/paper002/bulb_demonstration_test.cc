// Paper 002's simulated bulb demonstration (diagrams/paper002/bulb_demonstration): the
// demonstrator's torque against a hand computation; the steady turn against its closed form (the
// person lags by tau_run / k_d, the fingers give the run torque); eq 13-14 on the simulated data
// where the 60 deg bound is inactive (the person holds still, the bulb creeps towards the
// reference) recovering the person's own spring and reference, and where the data cannot place
// the reference (a steady turn: the torque does not change with the angle) giving the bounded
// optimum with x_r 60 deg ahead of the window's first angle.
#include "diagrams/paper002/bulb_demonstration.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "diagrams/registry.h"
#include "diagrams/run.h"
#include "plants/robots/bulb_in_socket.h"

using namespace handsim;

namespace {

constexpr double kDegree = std::numbers::pi / 180;

RunResult RunTrial(std::vector<ParameterAssignment> parameters, double t_final = 0) {
  const PreparedDiagram prepared(BuiltinDiagrams().Find("bulb_demonstration_trial"));
  RunRequest request = prepared.DefaultRequest();
  request.parameters = std::move(parameters);
  request.t_final = t_final;
  RunResult r = prepared.Run(request);
  REQUIRE(r.ok);
  return r;
}

int RowAt(const SignalLog& log, double t) {
  for (int r = 0; r < log.rows(); ++r)
    if (log.times[r] >= t - 1e-9) return r;
  FAIL("no row at " << t << " s");
  return -1;
}

}  // namespace

TEST_CASE("the demonstrator's torque: k_d (theta_r - theta) + d (theta_r' - theta'), by hand") {
  TwistingDemonstratorOptions o;
  o.axis = Eigen::Vector3d(0, 0.6, 0.8);
  o.stiffness = 2.0;
  o.damping = 0.01;
  o.pace = 1.0;
  o.goal = 3.0;
  TwistingDemonstrator person(o);
  auto context = person.CreateDefaultContext();
  context->FixInputPort(0, Vector::Constant(1, 1.5));
  Vector velocity(6);
  velocity << 0.3, 0.2, 0.1, 1.0, 0.5, 2.0;  // w . axis = 0.3 + 1.6 = 1.9 rad/s
  context->FixInputPort(1, velocity);
  const auto torque = [&] { return person.get_output_port("torque").Eval(*context)[0]; };
  SECTION("while the reference turns (t = 2 s: theta_r = 2 rad, theta_r' = 1 rad/s)") {
    context->SetTime(2.0);
    // 2 (2 - 1.5) + 0.01 (1 - 1.9) = 1 - 0.009
    CHECK(torque() == Approx(0.991).epsilon(1e-12));
    CHECK(person.get_output_port("reference").Eval(*context)[0] == 2.0);
    const ConstVectorView thumb = person.get_output_port("thumb_wrench").Eval(*context);
    const ConstVectorView index = person.get_output_port("index_wrench").Eval(*context);
    CHECK(thumb.head<3>().norm() == 0.0);
    CHECK((thumb.tail<3>() - 0.991 / 2 * o.axis).norm() < 1e-12);
    CHECK((index.tail<3>() - thumb.tail<3>()).norm() == 0.0);
  }
  SECTION("after the goal (t = 4 s: theta_r = 3 rad, theta_r' = 0)") {
    context->SetTime(4.0);
    // 2 (3 - 1.5) - 0.01 1.9
    CHECK(torque() == Approx(2.981).epsilon(1e-12));
    CHECK(person.get_output_port("reference").Eval(*context)[0] == 3.0);
  }
}

TEST_CASE(
    "turning steadily, the person lags by tau_run / k_d and the fingers give the run torque") {
  // At the pace (1.57 rad/s = 157 omega_s) the regularised Coulomb torque is tau_run; the
  // damping term vanishes once the bulb turns at the reference's rate.
  const RunResult r = RunTrial({}, 3.0);
  const TwistingDemonstratorOptions person;
  const BulbInSocketOptions bulb;
  const int row = RowAt(r.log, 3.0);
  const double lag = r.log.value(row, r.log.ColumnIndex("reference")) -
                     r.log.value(row, r.log.ColumnIndex("angle"));
  CHECK(lag == Approx(bulb.run_torque / person.stiffness).epsilon(1e-4));
  CHECK(r.log.value(row, r.log.ColumnIndex("torque")) == Approx(bulb.run_torque).epsilon(1e-4));
}

TEST_CASE("eq 13-14 recover the person's spring and reference where the 60 deg bound is inactive") {
  // The person stops the reference at 2 rad (phi = 0.16) and holds: the bulb creeps on towards
  // it, the torque falling with the angle, f = k_d (theta_r - theta) - d theta'. In the creep
  // (tanh's linear part) theta' = omega_s f / tau_run, so f = k_d / (1 + d omega_s / tau_run)
  // (theta_r - theta): K = 1.8 / 1.016 N*m/rad, x_r = 2 rad, the lag a fraction of a degree.
  const double goal = 2.0;
  const RunResult r = RunTrial({{"demonstrator.goal", Matrix::Constant(1, 1, goal)}}, 2.3);
  const TwistingDemonstratorOptions person;
  const BulbInSocketOptions bulb;
  const int first = RowAt(r.log, goal / person.pace + 0.05);  // after the 2 ms deceleration
  const learning::WindowedImpedanceOptions options = BulbEstimationOptions();
  Eigen::MatrixXd x(options.window_samples, 1), f(options.window_samples, 1);
  for (int i = 0; i < options.window_samples; ++i) {
    x(i, 0) = r.log.value(first + i, r.log.ColumnIndex("angle"));
    f(i, 0) = r.log.value(first + i, r.log.ColumnIndex("torque"));
  }
  INFO("angles " << x.minCoeff() << " .. " << x.maxCoeff() << " rad");
  REQUIRE(x.maxCoeff() - x.minCoeff() > 1e-4);  // it does creep
  const learning::ImpedanceWindow w = learning::FitImpedanceWindow(x, f, options);
  CHECK_FALSE(w.constrained);
  CHECK(w.stiffness(0, 0) ==
        Approx(person.stiffness / (1 + person.damping * bulb.slip_speed / bulb.run_torque))
            .epsilon(0.01));
  const double lag = goal - x(0, 0);
  CHECK(std::abs(w.reference[0] - goal) < 0.02 * lag);
}

TEST_CASE("turning steadily, eq 14 puts x_r 60 deg ahead and K = sum(f u) / sum(u^2)") {
  // The torque is the run torque whatever the angle: the data say K ~ 0, x_r far ahead. The
  // bound |x_r - x(i)| <= 60 deg then holds x_r at the window's first angle + 60 deg, and with
  // u_i = x_r - x(i) the least-squares K for that x_r is sum(f u) / sum(u^2) -- about the torque
  // over dx_lim, far below the person's 1.8 N*m/rad.
  const RunResult r = RunTrial({}, 3.0);
  const BulbInSocketOptions bulb;
  const learning::WindowedImpedanceOptions options = BulbEstimationOptions();
  const std::vector<BulbWindow> windows = EstimateBulbImpedance(r.log, bulb.max_angle, options);
  REQUIRE(windows.size() == 15);  // 300 rows (0 .. 2.99 s) of 20
  const int angle = r.log.ColumnIndex("angle"), torque = r.log.ColumnIndex("torque");
  for (int k = 2; k < 15; k += 6) {  // windows in the steady turn
    INFO("window " << k);
    const BulbWindow& w = windows[k];
    CHECK(w.constrained);
    const double x_first = r.log.value(20 * k, angle);
    CHECK(w.reference == Approx(x_first + 60 * kDegree).epsilon(1e-5));
    double fu = 0, uu = 0;
    for (int i = 20 * k; i < 20 * (k + 1); ++i) {
      const double u = w.reference - r.log.value(i, angle);
      fu += r.log.value(i, torque) * u;
      uu += u * u;
    }
    CHECK(w.stiffness == Approx(fu / uu).epsilon(1e-4));
    CHECK(w.stiffness == Approx(bulb.run_torque / (60 * kDegree)).epsilon(0.25));
    CHECK(w.completion == Approx(w.angle / bulb.max_angle).epsilon(1e-12));
  }
}

TEST_CASE("past phi = 0.8 the torque rises with the angle and eq 14 still holds x_r 60 deg ahead") {
  // The resistance rises with phi: within a window the torque grows as the angle does, the
  // linear K is negative (refused: K must be PSD), and the bounded optimum again has x_r at the
  // window's first angle + 60 deg and K = sum(f u) / sum(u^2), now above the first phase's K as
  // the torque is. Windows reaching the seat (phi = 1) are left out.
  const RunResult r = RunTrial({});
  const BulbInSocketOptions bulb;
  const std::vector<BulbWindow> windows =
      EstimateBulbImpedance(r.log, bulb.max_angle, BulbEstimationOptions());
  const int angle = r.log.ColumnIndex("angle"), torque = r.log.ColumnIndex("torque");
  int seat_row = 0;
  while (r.log.value(seat_row, angle) < bulb.max_angle) ++seat_row;
  CHECK(static_cast<int>(windows.size()) == seat_row / 20);  // the windows wholly before the seat
  int last_phase = 0;
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const BulbWindow& w = windows[k];
    if (w.completion <= bulb.break_point + 0.02) continue;
    ++last_phase;
    INFO("window " << k << " at phi = " << w.completion);
    const int first = 20 * static_cast<int>(k);
    REQUIRE(r.log.value(first + 19, torque) > 1.05 * r.log.value(first, torque));
    CHECK(w.reference == Approx(r.log.value(first, angle) + 60 * kDegree).epsilon(1e-5));
    double fu = 0, uu = 0;
    for (int i = first; i < first + 20; ++i) {
      const double u = w.reference - r.log.value(i, angle);
      fu += r.log.value(i, torque) * u;
      uu += u * u;
    }
    CHECK(w.stiffness == Approx(fu / uu).epsilon(1e-4));
    CHECK(w.stiffness > 1.2 * bulb.run_torque / (60 * kDegree));
  }
  CHECK(last_phase >= 5);
}
