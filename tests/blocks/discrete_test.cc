// ZeroOrderHold: samples at exactly k*T and holds for exactly one period; initialization events.
#include <catch2/catch.hpp>

#include "blocks/discrete/zero_order_hold.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "time_signal.h"

using namespace handsim;

TEST_CASE("a zero-order hold of a ramp outputs k*T from t = k*T until just before (k+1)*T") {
  const double T = 0.1;
  DiagramBuilder b;
  auto* ramp = b.AddNamedSystem<testing::TimeSignal>("ramp", [](double t) { return t; });
  auto* zoh = b.AddNamedSystem<ZeroOrderHold>("zoh", T);
  b.Connect(*ramp, *zoh);
  auto d = b.Build();
  Simulator sim(*d);
  for (int k = 0; k < 20; ++k) {
    // Just after the sample at k*T (which runs at the start of the next advance) and just
    // before the next one, the output is the value sampled at k*T.
    sim.AdvanceTo(k * T + 1e-9);
    CHECK(zoh->get_output_port(0).Eval(sim.get_context())[0] == Approx(k * T).margin(1e-12));
    sim.AdvanceTo((k + 1) * T - 1e-9);
    CHECK(zoh->get_output_port(0).Eval(sim.get_context())[0] == Approx(k * T).margin(1e-12));
  }
}

namespace {
// Starts from a value computed at initialization: its discrete state is 2 * parameter "x0".
class InitializedCounter final : public LeafSystem {
 public:
  InitializedCounter() {
    x0_ = DeclareNumericParameter("x0", 1.5, "1", -10, 10, "initial value before doubling");
    DeclareDiscreteState(Vector::Zero(1));
    DeclareInitializationDiscreteUpdateEvent(&InitializedCounter::Init);
    DeclarePeriodicDiscreteUpdateEvent(1.0, 0.5, &InitializedCounter::Count);
  }

 private:
  void Init(const Context& c, DiscreteValues* next) const {
    next->get_mutable_vector()[0] = 2 * c.get_numeric_parameter_scalar(x0_);
  }
  void Count(const Context& c, DiscreteValues* next) const {
    next->get_mutable_vector()[0] = c.get_discrete_state()[0] + 1;
  }
  ParameterIndex x0_;
};
}  // namespace

TEST_CASE("initialization events run once, before the first periodic update at its offset") {
  InitializedCounter counter;
  Simulator sim(counter);
  sim.get_mutable_context().SetNumericParameter(ParameterIndex{0}, 3.0);
  sim.Initialize();
  CHECK(sim.get_context().get_discrete_state()[0] == 6.0);
  sim.AdvanceTo(0.4);
  CHECK(sim.get_context().get_discrete_state()[0] == 6.0);
  sim.AdvanceTo(3.0);  // updates at 0.5, 1.5, 2.5
  CHECK(sim.get_context().get_discrete_state()[0] == 9.0);
}
