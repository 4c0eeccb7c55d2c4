// PID controllers against closed forms and hand computation: the continuous PID's terms under a
// ramp error, PI control of a first-order lag against the analytic closed-loop step response,
// back-calculation anti-windup against the analytic saturated trajectory, and the discrete PID's
// first samples and clamping computed by hand from its difference equations.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "blocks/continuous/transfer_function.h"
#include "blocks/control/discrete_pid_controller.h"
#include "blocks/control/pid_controller.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "time_signal.h"

using namespace handsim;

namespace {

using testing::TimeSignal;

// e = r - y: the tracking error fed to a controller (kept local so the test needs no Sum).
class TrackingError final : public LeafSystem {
 public:
  TrackingError() {
    DeclareVectorInputPort("r", 1);
    DeclareVectorInputPort("y", 1);
    DeclareVectorOutputPort("e", 1, &TrackingError::CalcOutput);
  }

 private:
  void CalcOutput(const Context& context, VectorView e) const {
    e[0] = EvalVectorInput(context, InputPortIndex{0})[0] -
           EvalVectorInput(context, InputPortIndex{1})[0];
  }
};

Vector Scalar(double v) { return Vector::Constant(1, v); }

SimulatorConfig Tight() {
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  return config;
}

// Unit-step set point r = 1, e = r - y, PID, plant tau_p s + 1 lag, y back to the error.
struct Loop {
  std::unique_ptr<Diagram> diagram;
  const PidController* pid = nullptr;
  const TransferFunction* plant = nullptr;
};

Loop MakeLoop(const PidGains& gains, double plant_tau) {
  DiagramBuilder b;
  Loop loop;
  auto* reference = b.AddNamedSystem<Constant>("reference", 1.0);
  auto* error = b.AddNamedSystem<TrackingError>("error");
  loop.pid = b.AddNamedSystem<PidController>("pid", gains);
  loop.plant = b.AddNamedSystem<TransferFunction>("plant", std::vector<double>{1.0},
                                                  std::vector<double>{plant_tau, 1.0});
  b.Connect(*reference, "y", *error, "r");
  b.Connect(*loop.plant, "y", *error, "y");
  b.Connect(*error, *loop.pid);
  b.Connect(*loop.pid, *loop.plant);
  loop.diagram = b.Build();
  return loop;
}

double Output(const System& system, const Context& root) {
  return system.get_output_port(0).Eval(root)[0];
}

}  // namespace

TEST_CASE("a P-only PidController outputs Kp e, clipped to its limits") {
  PidController p(PidGains{.kp = 3.0, .u_min = -1.0, .u_max = 2.0});
  auto context = p.CreateDefaultContext();
  CHECK(p.get_output_port("u").depends_on().all());
  context->FixInputPort(0, Scalar(0.5));
  CHECK(p.get_output_port(0).Eval(*context)[0] == 1.5);
  context->FixInputPort(0, Scalar(1.0));
  CHECK(p.get_output_port(0).Eval(*context)[0] == 2.0);
  context->FixInputPort(0, Scalar(-2.0));
  CHECK(p.get_output_port(0).Eval(*context)[0] == -1.0);
  // The limits are parameters.
  context->SetNumericParameter(p.parameter_indices().u_min, -10.0);
  CHECK(p.get_output_port(0).Eval(*context)[0] == -6.0);
}

TEST_CASE("under a ramp error a t the PID output is Kp a t + Ki a t^2/2 + Kd a (1 - exp(-t/Tf))") {
  const double a = 2.0;
  const PidGains gains{.kp = 1.5, .ki = 4.0, .kd = 0.3, .tf = 0.05};
  DiagramBuilder b;
  auto* ramp = b.AddNamedSystem<TimeSignal>("ramp", [a](double t) { return a * t; });
  auto* pid = b.AddNamedSystem<PidController>("pid", gains);
  b.Connect(*ramp, *pid);
  auto diagram = b.Build();
  Simulator sim(*diagram, nullptr, Tight());
  for (double t : {0.01, 0.05, 0.2, 0.5, 1.0}) {
    sim.AdvanceTo(t);
    INFO("t = " << t);
    const double exact =
        gains.kp * a * t + gains.ki * a * t * t / 2 + gains.kd * a * (1 - std::exp(-t / gains.tf));
    CHECK(Output(*pid, sim.get_context()) == Approx(exact).margin(1e-8));
  }
}

TEST_CASE("PI control of a first-order lag follows the analytic closed-loop step response") {
  // Plant 1/(0.5 s + 1), C = 2 + 5/s: Y/R = (2 s + 5)/(0.5 s^2 + 3 s + 5), poles -3 +- j.
  // For a unit step, Y = (4 s + 10)/(s (s^2 + 6 s + 10)) = 1/s - ((s + 3) - 1)/((s + 3)^2 + 1):
  //   y(t) = 1 - exp(-3 t) (cos t - sin t),  and u = 2 e + I with I' = 5 e.
  Loop loop = MakeLoop(PidGains{.kp = 2.0, .ki = 5.0}, 0.5);
  Simulator sim(*loop.diagram, nullptr, Tight());
  for (double t : {0.1, 0.3, 0.7, 1.5, 3.0, 6.0}) {
    sim.AdvanceTo(t);
    INFO("t = " << t);
    const double y = 1 - std::exp(-3 * t) * (std::cos(t) - std::sin(t));
    CHECK(Output(*loop.plant, sim.get_context()) == Approx(y).margin(1e-8));
    // The plant input is its own dynamics inverted: u = y + 0.5 y'.
    const double dy = std::exp(-3 * t) * (4 * std::cos(t) - 2 * std::sin(t));
    CHECK(Output(*loop.pid, sim.get_context()) == Approx(y + 0.5 * dy).margin(1e-7));
  }
}

TEST_CASE("back-calculation anti-windup bounds the integral and leaves saturation sooner") {
  // Set point 1, plant 1/(s + 1), PI with Kp = 2, Ki = 10, output limited to +-1.2. While
  // saturated at u_max the plant sees a constant input, so e(t) = 1 - 1.2 (1 - exp(-t)) and:
  //   without anti-windup  I = Ki int(e) = Ki (-0.2 t + 1.2 (1 - exp(-t)));
  //   with Kb              I' + Kb I = c0 + c1 exp(-t), c0 = (Ki - Kb Kp)(-0.2) + Kb 1.2,
  //                        c1 = (Ki - Kb Kp) 1.2, so
  //                        I = c0/Kb (1 - exp(-Kb t)) + c1/(Kb - 1)(exp(-t) - exp(-Kb t)).
  const double kp = 2, ki = 10, kb = 10, u_max = 1.2;
  const double c0 = (ki - kb * kp) * (1 - u_max) + kb * u_max, c1 = (ki - kb * kp) * u_max;
  auto windup = [&](double t) { return ki * ((1 - u_max) * t + u_max * (1 - std::exp(-t))); };
  auto back_calculated = [&](double t) {
    return c0 / kb * (1 - std::exp(-kb * t)) + c1 / (kb - 1) * (std::exp(-t) - std::exp(-kb * t));
  };

  struct Run {
    double leave_time = -1;   // first time the output drops below u_max
    double max_integral = 0;  // largest |I|
    double max_output = 0;    // largest plant output (overshoot)
  };
  auto run = [&](double gain_kb, const std::function<double(double)>& saturated_integral) {
    Loop loop =
        MakeLoop(PidGains{.kp = kp, .ki = ki, .u_min = -u_max, .u_max = u_max, .kb = gain_kb}, 1.0);
    SimulatorConfig config = Tight();
    config.max_step = 0.01;  // the right-hand side has kinks where the output saturates
    Simulator sim(*loop.diagram, nullptr, config);
    const Context& pid_context = sim.get_context().GetSubsystemContext(*loop.pid);
    Run r;
    for (int k = 1; k <= 8000; ++k) {
      const double t = k * 1e-3;
      sim.AdvanceTo(t);
      const double integral = pid_context.get_continuous_state()[PidController::kIntegralState];
      const double u = Output(*loop.pid, sim.get_context());
      r.max_integral = std::max(r.max_integral, std::abs(integral));
      r.max_output = std::max(r.max_output, Output(*loop.plant, sim.get_context()));
      if (r.leave_time < 0 && u < u_max) r.leave_time = t;
      if (k % 250 == 0 && t <= 1.0) {
        INFO("kb = " << gain_kb << ", t = " << t);
        REQUIRE(u == u_max);  // the closed forms hold only while saturated
        CHECK(integral == Approx(saturated_integral(t)).margin(1e-6));
      }
    }
    return r;
  };
  const Run without = run(0.0, windup);
  const Run with = run(kb, back_calculated);
  INFO("leave saturation: " << with.leave_time << " s with, " << without.leave_time
                            << " s without anti-windup");
  REQUIRE(with.leave_time > 0);
  REQUIRE(without.leave_time > 0);
  CHECK(with.leave_time < without.leave_time - 1.0);
  // Without anti-windup I climbs past Ki int(e) ~ 6.4 at e = 0; with it, I stays near
  // u_max - Kp e + Ki e/Kb, below about 1.6.
  CHECK(without.max_integral > 6.0);
  CHECK(with.max_integral < 1.7);
  CHECK(with.max_output < without.max_output);
}

TEST_CASE("PidController refuses invalid gains, naming the field") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(PidController(PidGains{.kp = 1, .tf = 0}),
                    Contains("PidController") && Contains("tf"));
  CHECK_THROWS_WITH(PidController(PidGains{.u_min = 2, .u_max = 1}), Contains("u_min"));
  CHECK_THROWS_WITH(PidController(PidGains{.kb = -1}), Contains("kb"));
  CHECK_THROWS_WITH(PidController(PidGains{.kp = std::nan("")}), Contains("kp"));
  PidController pid(PidGains{.kp = 1});
  auto context = pid.CreateDefaultContext();
  CHECK_THROWS_AS(context->SetNumericParameter(pid.parameter_indices().tf, 0.0), DiagramError);
  CHECK_THROWS_AS(context->SetNumericParameter(pid.parameter_indices().kb, -1.0), DiagramError);
}

TEST_CASE("PID gain units are formed from the error and output units") {
  PidController pid(PidGains{.kp = 1}, PidUnits{.error = "rad", .output = "N*m"});
  CHECK(pid.get_parameter_spec(pid.parameter_indices().kp).unit == "N*m/rad");
  CHECK(pid.get_parameter_spec(pid.parameter_indices().ki).unit == "N*m/(rad*s)");
  CHECK(pid.get_parameter_spec(pid.parameter_indices().kd).unit == "N*m*s/rad");
  CHECK(pid.get_parameter_spec(pid.parameter_indices().u_max).unit == "N*m");
  CHECK(pid.get_parameter_spec(pid.parameter_indices().kb).unit == "1/s");
  PidController plain(PidGains{.kp = 1});
  CHECK(plain.get_parameter_spec(plain.parameter_indices().kp).unit == "1");
  CHECK(plain.get_parameter_spec(plain.parameter_indices().ki).unit == "1/s");
  CHECK(plain.get_parameter_spec(plain.parameter_indices().kd).unit == "s");
}

TEST_CASE("DiscretePidController: the first samples match a hand computation and are held") {
  // T = 0.1, Kp = 2, Ki = 5 (Ki T = 0.5), Kd = 0.2, Tf = 0.1 (Tf + T = 0.2); e = 1, 1, 0.5, -1.
  //   k = 0: I = 0.5,  D = (0.1*0 + 0.2*(1 - 0))/0.2 = 1,          u = 2 + 0.5 + 1 = 3.5
  //   k = 1: I = 1.0,  D = (0.1*1 + 0.2*(1 - 1))/0.2 = 0.5,        u = 2 + 1 + 0.5 = 3.5
  //   k = 2: I = 1.25, D = (0.1*0.5 + 0.2*(0.5 - 1))/0.2 = -0.25,  u = 1 + 1.25 - 0.25 = 2
  //   k = 3: I = 0.75, D = (0.1*(-0.25) + 0.2*(-1.5))/0.2 = -1.625,
  //          u = -2 + 0.75 - 1.625 = -2.875
  const double T = 0.1;
  DiscretePidController pid(PidGains{.kp = 2, .ki = 5, .kd = 0.2, .tf = 0.1}, T);
  CHECK_FALSE(pid.get_output_port("u").depends_on().all());
  CHECK(pid.get_output_port("u").depends_on().names().empty());
  const double errors[] = {1.0, 1.0, 0.5, -1.0};
  const double outputs[] = {3.5, 3.5, 2.0, -2.875};
  const double integrals[] = {0.5, 1.0, 1.25, 0.75};
  auto context = pid.CreateDefaultContext();
  context->FixInputPort(0, Scalar(errors[0]));
  Simulator sim(pid, std::move(context));
  sim.Initialize();
  CHECK(pid.get_output_port(0).Eval(sim.get_context())[0] == 0.0);
  for (int k = 0; k < 4; ++k) {
    INFO("k = " << k);
    sim.get_mutable_context().FixInputPort(0, Scalar(errors[k]));
    // The sample at k T runs at the start of this advance and reads errors[k].
    sim.AdvanceTo(k * T + T / 2);
    CHECK(pid.get_output_port(0).Eval(sim.get_context())[0] == Approx(outputs[k]).margin(1e-12));
    // Between samples the output holds, whatever the error does.
    sim.get_mutable_context().FixInputPort(0, Scalar(100.0));
    sim.AdvanceTo((k + 1) * T);
    CHECK(pid.get_output_port(0).Eval(sim.get_context())[0] == Approx(outputs[k]).margin(1e-12));
    const auto state = sim.get_context().get_discrete_state();
    CHECK(state[DiscretePidController::kIntegralState] == Approx(integrals[k]).margin(1e-12));
    CHECK(state[DiscretePidController::kErrorState] == errors[k]);
  }
  CHECK(sim.statistics().discrete_updates == 4);
}

TEST_CASE("DiscretePidController clamping stops the integral while saturated, in both directions") {
  // T = 0.1, Kp = 0.25, Ki = 5 (Ki T = 0.5), limits +-1; e = 1 five times, then -1 five times.
  // v0 = Kp e + I_(k-1) is the output before integrating; the integral holds when v0 is at or
  // beyond a limit and Ki e pushes further:
  //   k:   0     1     2     3     4     5     6      7      8     9
  //   v0:  0.25  0.75  1.25  1.25  1.25  0.75  0.25  -0.25  -0.75 -1.25
  //   I:   0.5   1     1     1     1     0.5   0     -0.5   -1    -1
  //   u:   0.75  1     1     1     1     0.25 -0.25  -0.75  -1    -1
  // Without clamping I would reach 2.5 at k = 4 and u would stay at 1 until k = 8.
  const double T = 0.1;
  DiscretePidController pid(PidGains{.kp = 0.25, .ki = 5, .u_min = -1, .u_max = 1}, T);
  const double integrals[] = {0.5, 1, 1, 1, 1, 0.5, 0, -0.5, -1, -1};
  const double outputs[] = {0.75, 1, 1, 1, 1, 0.25, -0.25, -0.75, -1, -1};
  auto context = pid.CreateDefaultContext();
  context->FixInputPort(0, Scalar(1.0));
  Simulator sim(pid, std::move(context));
  for (int k = 0; k < 10; ++k) {
    INFO("k = " << k);
    sim.get_mutable_context().FixInputPort(0, Scalar(k < 5 ? 1.0 : -1.0));
    sim.AdvanceTo((k + 1) * T);
    CHECK(pid.get_output_port(0).Eval(sim.get_context())[0] == Approx(outputs[k]).margin(1e-12));
    CHECK(sim.get_context().get_discrete_state()[DiscretePidController::kIntegralState] ==
          Approx(integrals[k]).margin(1e-12));
  }
}

TEST_CASE("DiscretePidController refuses a bad period and a back-calculation gain") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(DiscretePidController(PidGains{.kp = 1}, 0.0),
                    Contains("DiscretePidController") && Contains("period"));
  CHECK_THROWS_WITH(DiscretePidController(PidGains{.kp = 1, .kb = 1}, 0.01), Contains("kb"));
  CHECK_THROWS_WITH(DiscretePidController(PidGains{.tf = -1}, 0.01), Contains("tf"));
  // Tf = 0 is allowed: the plain backward difference D_k = Kd (e_k - e_(k-1))/T.
  DiscretePidController pd(PidGains{.kd = 0.5, .tf = 0}, 0.01);
  auto context = pd.CreateDefaultContext();
  context->FixInputPort(0, Scalar(0.2));
  Simulator sim(pd, std::move(context));
  sim.AdvanceTo(0.01);
  CHECK(pd.get_output_port(0).Eval(sim.get_context())[0] == Approx(0.5 * 0.2 / 0.01));
}
