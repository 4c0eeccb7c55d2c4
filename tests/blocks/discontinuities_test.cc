// Sources that jump declare their jump times, and the Simulator stops and restarts the adaptive
// integrators there. Against closed-form integrals: a step's ramp, a short pulse's area, a square
// wave's and a sawtooth's running integral, a random hold's sum, a table's piecewise area; and the
// number of restarts, one per edge the integrator can see.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "blocks/continuous/integrator.h"
#include "blocks/discrete/zero_order_hold.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/dgama_source.h"
#include "blocks/sources/signal_generator.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;

namespace {

const std::vector<std::string> kAdaptive = {"cvode-bdf", "cvode-adams", "arkode-erk"};

// source -> Integrator (x(0) = 0), the integral exported as "x".
template <class Source, class... Args>
std::unique_ptr<Diagram> Integrated(Args&&... args) {
  DiagramBuilder b;
  auto* source = b.AddNamedSystem<Source>("source", std::forward<Args>(args)...);
  auto* integral = b.AddNamedSystem<Integrator>("integral", 1);
  b.Connect(source->get_output_port(0), integral->get_input_port());
  b.ExportOutput(integral->get_output_port(), "x");
  return b.Build("integrated");
}

double X(const Simulator& sim) { return sim.get_context().get_continuous_state()[0]; }

SimulatorConfig Config(const std::string& integrator) {
  SimulatorConfig config;
  config.integrator = integrator;  // default tolerances, no max_step
  return config;
}

}  // namespace

TEST_CASE("a step at t = 1.00037 s is integrated to the exact ramp after it (no max_step)") {
  SignalGeneratorOptions o;
  o.amplitude = 2.5;
  o.step_time = 1.00037;
  for (const std::string& name : kAdaptive) {
    INFO(name);
    auto d = Integrated<SignalGenerator>(Waveform::kStep, o);
    Simulator sim(*d, nullptr, Config(name));
    sim.AdvanceTo(o.step_time);
    // Up to the step the input is 0, also at the step's own time (the left side).
    CHECK(X(sim) == 0.0);
    for (const double t : {1.0004, 1.01, 1.5, 3.0, 10.0}) {
      sim.AdvanceTo(t);
      // The integral of a constant: every method is exact up to rounding.
      CHECK(X(sim) == Approx(o.amplitude * (t - o.step_time)).margin(1e-9));
    }
    CHECK(sim.statistics().integrator_restarts == 1);
  }
}

TEST_CASE("a 1 ms pulse at 3.2 s in a 10 s run is integrated to its exact area") {
  for (const double width : {1e-3, 1e-2}) {
    SignalGeneratorOptions o;
    o.amplitude = 3.0;
    o.frequency = 0.01;  // one pulse per 100 s: only the one at 3.2 s falls in the run
    o.duty_cycle = width * o.frequency;
    o.delay = 3.2;
    for (const std::string& name : kAdaptive) {
      INFO(name << ", width " << width);
      auto d = Integrated<SignalGenerator>(Waveform::kPulse, o);
      Simulator sim(*d, nullptr, Config(name));
      sim.AdvanceTo(10.0);
      CHECK(X(sim) == Approx(o.amplitude * width).epsilon(1e-9));
      CHECK(sim.statistics().integrator_restarts == 2);  // on and off
    }
  }
}

TEST_CASE("each edge of a square wave restarts the solver once and its integral is exact") {
  SignalGeneratorOptions o;
  o.amplitude = 1.5;
  o.offset = 0.25;
  o.frequency = 2.0;
  o.phase = 1.0;  // edges off the round numbers: u = 2 t + 1 / (2 pi) crosses k / 2
  const double shift = o.phase / (2 * M_PI);
  const double t_end = 3.3;
  // Edges in (0, t_end]: u from shift to 2 t_end + shift crosses floor(2 u) - floor(2 shift)
  // halves.
  const int edges =
      static_cast<int>(std::floor(2 * (o.frequency * t_end + shift)) - std::floor(2 * shift));
  // The integral by hand: offset t plus amplitude times the signed time of each half period.
  auto exact = [&](double t) {
    double sum = 0, a = 0;
    for (int k = 1;; ++k) {
      const double edge = std::min(t, (k / 2.0 - shift) / o.frequency);
      const double u = o.frequency * (0.5 * (a + edge)) + shift;  // the half's middle
      sum += (u - std::floor(u) < 0.5 ? 1 : -1) * (edge - a);
      a = edge;
      if (edge >= t) break;
    }
    return o.offset * t + o.amplitude * sum;
  };
  for (const std::string& name : kAdaptive) {
    INFO(name);
    auto d = Integrated<SignalGenerator>(Waveform::kSquare, o);
    Simulator sim(*d, nullptr, Config(name));
    sim.AdvanceTo(t_end);
    CHECK(edges == 13);
    CHECK(sim.statistics().integrator_restarts == edges);
    CHECK(X(sim) == Approx(exact(t_end)).margin(1e-9));
  }
}

TEST_CASE(
    "a sawtooth's and a random hold's integrals are exact and their edges restart the solver") {
  SECTION("sawtooth: -amplitude / 4 after half a period more than whole ones") {
    SignalGeneratorOptions o;
    o.amplitude = 2.0;
    o.frequency = 1.0;
    for (const std::string& name : kAdaptive) {
      INFO(name);
      auto d = Integrated<SignalGenerator>(Waveform::kSawtooth, o);
      Simulator sim(*d, nullptr, Config(name));
      sim.AdvanceTo(2.5);
      // Whole periods integrate to 0; the half ramp from -A to 0 to -A / 4.
      CHECK(X(sim) == Approx(-o.amplitude / 4).margin(1e-5));  // a ramp: to the tolerance
      CHECK(sim.statistics().integrator_restarts == 2);
    }
  }
  SECTION("random: the sum of the held samples times the period") {
    SignalGeneratorOptions o;
    o.amplitude = 0.7;
    o.sample_period = 0.137;
    o.seed = 11;
    double exact = 0;
    for (int k = 0; k < 20; ++k)
      exact += o.sample_period * o.amplitude * SignalGenerator::StandardNormalSample(o.seed, k);
    for (const std::string& name : kAdaptive) {
      INFO(name);
      auto d = Integrated<SignalGenerator>(Waveform::kRandom, o);
      Simulator sim(*d, nullptr, Config(name));
      sim.AdvanceTo(20 * o.sample_period);
      CHECK(X(sim) == Approx(exact).margin(1e-9));
      CHECK(sim.statistics().integrator_restarts == 19);  // the 20th edge is the final time
    }
  }
}

TEST_CASE("DGamaSource: a table with a jump integrates to the exact piecewise area") {
  SECTION("held: every change of row is a jump") {
    TimeTable table;
    table.time = (Vector(4) << 0.0, 1.0, 2.5, 4.0).finished();
    table.values = (Matrix(4, 1) << 1.0, 3.0, -2.0, 5.0).finished();
    table.names = {"u"};
    for (const std::string& name : kAdaptive) {
      INFO(name);
      auto d = Integrated<DGamaSource>(table, std::vector<std::string>{},
                                       DGamaSourceOptions{TableInterpolation::kHold, "1"});
      Simulator sim(*d, nullptr, Config(name));
      sim.AdvanceTo(5.0);
      CHECK(X(sim) == Approx(1.0 * 1 + 3.0 * 1.5 - 2.0 * 1.5 + 5.0 * 1).margin(1e-9));
      CHECK(sim.statistics().integrator_restarts == 3);
    }
  }
  SECTION("linear: a repeated time is a jump, the lines between samples are not") {
    TimeTable table;
    table.time = (Vector(4) << 0.0, 1.3, 1.3, 3.3).finished();
    table.values = (Matrix(4, 1) << 0.0, 2.0, -1.0, 1.0).finished();
    table.names = {"u"};
    for (const std::string& name : kAdaptive) {
      INFO(name);
      auto d = Integrated<DGamaSource>(table);
      Simulator sim(*d, nullptr, Config(name));
      sim.AdvanceTo(1.3);
      CHECK(X(sim) == Approx(1.3).epsilon(1e-5));  // the ramp 0 -> 2 over 1.3 s
      sim.AdvanceTo(4.3);
      // Then -1 -> 1 over 2 s (area 0) and 1 held for 1 s.
      CHECK(X(sim) == Approx(1.3 + 0.0 + 1.0).epsilon(1e-5));
      CHECK(sim.statistics().integrator_restarts == 1);
    }
  }
}

TEST_CASE("a jump the integrator cannot see stops nothing and parameters move the jump") {
  SignalGeneratorOptions o;
  o.step_time = 0.5;
  SECTION("a step read only by a sample-and-hold, and an unconnected square wave") {
    DiagramBuilder b;
    auto* step = b.AddNamedSystem<SignalGenerator>("step", Waveform::kStep, o);
    b.AddNamedSystem<SignalGenerator>("square", Waveform::kSquare);
    auto* hold = b.AddNamedSystem<ZeroOrderHold>("hold", 0.25);
    auto* integral = b.AddNamedSystem<Integrator>("integral", 1);
    b.Connect(*step, *hold);
    b.Connect(*hold, *integral);
    auto d = b.Build("held");
    Simulator sim(*d);
    sim.AdvanceTo(2.0);
    // Only the hold's update at 0.5 s changes what the derivative reads.
    CHECK(sim.statistics().integrator_restarts == 1);
    CHECK(X(sim) == Approx(1.5).margin(1e-9));
  }
  SECTION("changing step_time between AdvanceTo calls moves the stop") {
    auto d = Integrated<SignalGenerator>(Waveform::kStep, o);
    Simulator sim(*d);
    sim.AdvanceTo(0.1);
    const System& generator = d->GetSubsystemByName("source");
    sim.get_mutable_context().GetMutableSubsystemContext(generator).SetNumericParameter(
        generator.GetParameterIndex("step_time"), 0.70001);
    sim.AdvanceTo(2.0);
    CHECK(X(sim) == Approx(2.0 - 0.70001).margin(1e-9));
  }
}

namespace {
// Breaks the contract: its "next" jump is the time it is asked about.
class NotLater final : public LeafSystem {
 public:
  NotLater() {
    DeclareVectorOutputPort("y", 1, &NotLater::Calc, DependsOn::NoInputs());
    DeclareDiscontinuityTimes(&NotLater::Next);
  }

 private:
  void Calc(const Context&, VectorView y) const { y[0] = 1; }
  double Next(const Context&, double t) const { return t; }
};
}  // namespace

TEST_CASE("a next discontinuity that is not later than t is an error naming the block") {
  auto d = Integrated<NotLater>();
  Simulator sim(*d);
  REQUIRE_THROWS_WITH(sim.AdvanceTo(1.0),
                      Catch::Contains("'source'") && Catch::Contains("not a later time"));
}
