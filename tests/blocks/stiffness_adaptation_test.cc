// Paper 001's adaptation after a failed try (blocks/stiffness/stiffness_adaptation): the
// sequences of footnote 3 written out by hand, and the supervisor block stopping at the first
// success or after the top setting.
#include "blocks/stiffness/stiffness_adaptation.h"

#include <catch2/catch.hpp>

#include "blocks/sources/signal_generator.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;

TEST_CASE("footnote 3's task-oriented schedule: 0 % by 6 %, then 1 % within 6 % of the top") {
  // By hand: 0, 6, ..., 90 (16 coarse tries), 96 (90 is below 100 - 6), then 97 ... 100.
  std::vector<double> expected;
  for (int k = 0; k <= 16; ++k) expected.push_back(6.0 * k);
  for (double x : {97.0, 98.0, 99.0, 100.0}) expected.push_back(x);
  const std::vector<double> got = AdaptationSequence(AdaptationSchedule::TaskOriented());
  REQUIRE(got.size() == expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) CHECK(got[i] == Approx(expected[i]).margin(1e-12));
}

TEST_CASE("footnote 3's step-wise baseline: 0.5 by 0.05, then 0.01 within 0.05 of 1") {
  // By hand: 0.50, 0.55, ..., 0.95 (0.95 is within 0.05 of 1), 0.96, ..., 1.00: 15 tries.
  std::vector<double> expected;
  for (int k = 0; k <= 9; ++k) expected.push_back(0.5 + 0.05 * k);
  for (double x : {0.96, 0.97, 0.98, 0.99, 1.0}) expected.push_back(x);
  const std::vector<double> got = AdaptationSequence(AdaptationSchedule::StepWise());
  REQUIRE(got.size() == expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) CHECK(got[i] == Approx(expected[i]).margin(1e-12));
}

TEST_CASE("a schedule outside its ranges is refused, naming the field") {
  AdaptationSchedule s = AdaptationSchedule::TaskOriented();
  s.coarse_step = 0;
  CHECK_THROWS_WITH(AdaptationSequence(s), Catch::Contains("coarse_step must be > 0"));
  s = AdaptationSchedule::StepWise();
  s.start = 1.5;
  CHECK_THROWS_WITH(StiffnessAdaptationSupervisor(s, 1.0, "1"),
                    Catch::Contains("start must not be above top"));
  CHECK_THROWS_WITH(StiffnessAdaptationSupervisor(AdaptationSchedule::StepWise(), 0, "1"),
                    Catch::Contains("try_duration must be > 0 s"));
}

namespace {

struct Loop {
  std::unique_ptr<Diagram> diagram;
  const StiffnessAdaptationSupervisor* supervisor;
};

// The supervisor with tries of 2 s; the task succeeds from `success_time` on (a step).
Loop Build(double success_time) {
  DiagramBuilder b;
  auto* supervisor = b.AddNamedSystem<StiffnessAdaptationSupervisor>(
      "adaptation", AdaptationSchedule::TaskOriented(), 2.0, "%");
  SignalGeneratorOptions o;
  o.step_time = success_time;
  auto* outcome = b.AddNamedSystem<SignalGenerator>("outcome", Waveform::kStep, o);
  b.Connect(*outcome, "y", *supervisor, "succeeded");
  b.ExportOutput(supervisor->get_output_port("outputs"), "outputs");
  return {b.Build("adaptation_loop"), supervisor};
}

Vector Outputs(double success_time, double t_final) {
  Loop loop = Build(success_time);
  Simulator sim(*loop.diagram);
  sim.AdvanceTo(t_final);
  return loop.diagram->get_output_port("outputs").Eval(sim.get_context());
}

}  // namespace

TEST_CASE("the supervisor raises the target after each failed try and stops at a success") {
  // Tries end at 2, 4, 6, ... s; the task succeeds from 7 s: tries 1-3 (0, 6, 12 %) fail, the
  // 4th (18 %) ends at 8 s with success, and nothing changes afterwards.
  const Vector at_5 = Outputs(7.0, 5.0);
  CHECK(at_5[0] == Approx(12.0));  // the 3rd try, begun at 4 s
  CHECK(at_5[1] == 3);
  CHECK(at_5[2] == 0);
  const Vector done = Outputs(7.0, 30.0);
  CHECK(done[0] == Approx(18.0));
  CHECK(done[1] == 4);
  CHECK(done[2] == 1);
  CHECK(done[3] == 1);
}

TEST_CASE("the supervisor gives up after the top setting has failed") {
  // Never a success: 21 tries (0 ... 100 %), the last ending at 42 s; done, not succeeded.
  const Vector y = Outputs(1e9, 60.0);
  CHECK(y[0] == Approx(100.0));
  CHECK(y[1] == 21);
  CHECK(y[2] == 1);
  CHECK(y[3] == 0);
}
