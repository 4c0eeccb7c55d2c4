// Diagram building and evaluation: nesting, evaluation order, each construction error with the
// names it must carry, algebraic loops, outputs computed once, Graphviz output.
#include <atomic>
#include <catch2/catch.hpp>

#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
using Catch::Contains;

namespace {
// Passes its input through and counts how often its output is computed.
class CountingPassThrough final : public LeafSystem {
 public:
  explicit CountingPassThrough(int size) {
    DeclareVectorInputPort("u", size);
    DeclareVectorOutputPort("y", size, &CountingPassThrough::Calc);
  }
  mutable std::atomic<int> calls{0};

 private:
  void Calc(const Context& c, VectorView y) const {
    ++calls;
    y = EvalVectorInput(c, InputPortIndex{0});
  }
};

struct Payload {
  double a = 0;
  std::string label;
};

class PayloadSource final : public LeafSystem {
 public:
  PayloadSource() {
    DeclareAbstractOutputPort("payload", Payload{}, &PayloadSource::Calc, DependsOn::NoInputs());
  }

 private:
  void Calc(const Context& c, Payload* p) const {
    p->a = 2 * c.get_time();
    p->label = "ok";
  }
};

class PayloadReader final : public LeafSystem {
 public:
  PayloadReader() {
    DeclareAbstractInputPort<Payload>("payload");
    DeclareVectorOutputPort("a", 1, &PayloadReader::Calc);
  }

 private:
  void Calc(const Context& c, VectorView y) const {
    y[0] = EvalAbstractInput<Payload>(c, InputPortIndex{0}).a;
  }
};

std::unique_ptr<Diagram> GainStage(double k, const std::string& name) {
  DiagramBuilder b;
  auto* g = b.AddNamedSystem<Gain>("gain", k);
  b.ExportInput(g->get_input_port(0), "u");
  b.ExportOutput(g->get_output_port(0), "y");
  return b.Build(name);
}
}  // namespace

TEST_CASE("nested diagrams evaluate through exported ports at any depth") {
  // ((3 * (2 * u))) with u = 1.5, three levels deep.
  DiagramBuilder inner_b;
  auto* s1 = inner_b.AddSystem(GainStage(2.0, "stage1"));
  auto* s2 = inner_b.AddSystem(GainStage(3.0, "stage2"));
  inner_b.Connect(*s1, *s2);
  inner_b.ExportInput(s1->get_input_port(0), "u");
  inner_b.ExportOutput(s2->get_output_port(0), "y");
  auto inner = inner_b.Build("amplifier");

  DiagramBuilder b;
  auto* c = b.AddNamedSystem<Constant>("source", 1.5);
  auto* amp = b.AddSystem(std::move(inner));
  b.Connect(*c, *amp);
  b.ExportOutput(amp->get_output_port(0), "out");
  auto d = b.Build("top");
  auto ctx = d->CreateDefaultContext();
  CHECK(d->get_output_port(0).Eval(*ctx)[0] == Approx(9.0));
  const System& g = d->GetSubsystemByPath("amplifier.stage2.gain");
  CHECK(g.path() == "amplifier.stage2.gain");
  CHECK(g.get_output_port(0).Eval(*ctx)[0] == Approx(9.0));
  // Parameters live in the Context: change the inner gain without rebuilding.
  auto& gc = ctx->GetMutableSubsystemContext(g);
  gc.SetNumericParameter(ParameterIndex{0}, 10.0);
  CHECK(d->get_output_port(0).Eval(*ctx)[0] == Approx(30.0));
}

TEST_CASE("evaluation order follows the data flow, not the order systems were added") {
  DiagramBuilder b;
  // Added last-to-first: g3 reads g2 reads g1 reads c.
  auto* g3 = b.AddNamedSystem<Gain>("g3", 5.0);
  auto* g2 = b.AddNamedSystem<Gain>("g2", 3.0);
  auto* g1 = b.AddNamedSystem<Gain>("g1", 2.0);
  auto* c = b.AddNamedSystem<Constant>("c", 1.0);
  b.Connect(*g2, *g3);
  b.Connect(*g1, *g2);
  b.Connect(*c, *g1);
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  CHECK(g3->get_output_port(0).Eval(*ctx)[0] == 30.0);
}

TEST_CASE("an output read by several inputs is computed once per evaluation") {
  DiagramBuilder b;
  auto* c = b.AddNamedSystem<Constant>("c", 1.0);
  auto* pass = b.AddNamedSystem<CountingPassThrough>("pass", 1);
  b.Connect(*c, *pass);
  std::vector<Gain*> readers;
  for (int i = 0; i < 3; ++i) {
    readers.push_back(b.AddNamedSystem<Gain>("g" + std::to_string(i), double(i + 1)));
    b.Connect(*pass, *readers.back());
  }
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  double sum = 0;
  for (auto* g : readers) sum += g->get_output_port(0).Eval(*ctx)[0];
  CHECK(sum == 6.0);
  CHECK(pass->calls == 1);
  ctx->SetTime(1.0);  // invalidates the cache: one more evaluation
  for (auto* g : readers) g->get_output_port(0).Eval(*ctx);
  CHECK(pass->calls == 2);
}

TEST_CASE("abstract ports carry C++ values") {
  DiagramBuilder b;
  auto* src = b.AddNamedSystem<PayloadSource>("src");
  auto* reader = b.AddNamedSystem<PayloadReader>("reader");
  b.Connect(*src, *reader);
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  ctx->SetTime(1.25);
  CHECK(reader->get_output_port(0).Eval(*ctx)[0] == 2.5);
  CHECK(src->get_output_port(0).Eval<Payload>(*ctx).label == "ok");
}

TEST_CASE("Connect refuses a size mismatch, naming both systems and ports") {
  DiagramBuilder b;
  auto* c = b.AddNamedSystem<Constant>("source", Vector::Ones(3));
  auto* g = b.AddNamedSystem<Gain>("gain", 2.0, 2);
  CHECK_THROWS_WITH(b.Connect(*c, *g), Contains("source.y") && Contains("vector[3]") &&
                                           Contains("gain.u") && Contains("vector[2]") &&
                                           Contains("sizes differ"));
}

TEST_CASE("Connect refuses a type mismatch between abstract and vector ports") {
  DiagramBuilder b;
  auto* src = b.AddNamedSystem<PayloadSource>("src");
  auto* g = b.AddNamedSystem<Gain>("gain", 2.0);
  CHECK_THROWS_WITH(b.Connect(src->get_output_port(0), g->get_input_port(0)),
                    Contains("src.payload") && Contains("gain.u") && Contains("abstract"));
}

TEST_CASE("Connect refuses a second connection to one input") {
  DiagramBuilder b;
  auto* c1 = b.AddNamedSystem<Constant>("c1", 1.0);
  auto* c2 = b.AddNamedSystem<Constant>("c2", 2.0);
  auto* g = b.AddNamedSystem<Gain>("gain", 2.0);
  b.Connect(*c1, *g);
  CHECK_THROWS_WITH(b.Connect(*c2, *g),
                    Contains("c2.y") && Contains("gain.u") && Contains("already driven by c1.y"));
}

TEST_CASE("Build refuses an unconnected input, naming it") {
  DiagramBuilder b;
  b.AddNamedSystem<Constant>("c", 1.0);
  b.AddNamedSystem<Gain>("lonely", 2.0);
  CHECK_THROWS_WITH((void)b.Build("d"), Contains("lonely.u") && Contains("not connected"));
}

TEST_CASE("Build refuses an algebraic loop and lists every port on it") {
  DiagramBuilder b;
  auto* g1 = b.AddNamedSystem<Gain>("first", 0.5);
  auto* g2 = b.AddNamedSystem<Gain>("second", 0.5);
  auto* g3 = b.AddNamedSystem<Gain>("third", 0.5);
  b.Connect(*g1, *g2);
  b.Connect(*g2, *g3);
  b.Connect(*g3, *g1);
  try {
    (void)b.Build("loopy");
    FAIL("no exception");
  } catch (const DiagramError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("algebraic loop") != std::string::npos);
    for (const char* port : {"first.y", "second.u", "second.y", "third.u", "third.y", "first.u"})
      CHECK(m.find(port) != std::string::npos);
  }
}

TEST_CASE("a loop broken by an integrator is not an algebraic loop") {
  // x' = -x: integrator -> gain(-1) -> integrator.
  DiagramBuilder b;
  auto* integ = b.AddNamedSystem<Integrator>("x", Vector::Constant(1, 1.0));
  auto* g = b.AddNamedSystem<Gain>("minus", -1.0);
  b.Connect(*integ, *g);
  b.Connect(*g, *integ);
  auto d = b.Build();
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*d, nullptr, config);
  sim.AdvanceTo(2.0);
  CHECK(integ->get_output_port(0).Eval(sim.get_context())[0] ==
        Approx(std::exp(-2.0)).epsilon(1e-8));
}

TEST_CASE("duplicate subsystem names are refused, missing names are generated") {
  DiagramBuilder b;
  b.AddNamedSystem<Constant>("same", 1.0);
  b.AddNamedSystem<Constant>("same", 2.0);
  CHECK_THROWS_WITH((void)b.Build(), Contains("two subsystems named 'same'"));
  DiagramBuilder b2;
  auto* c1 = b2.AddSystem<Constant>(1.0);
  auto* c2 = b2.AddSystem<Constant>(2.0);
  auto d2 = b2.Build();
  CHECK(c1->name() == "constant_0");
  CHECK(c2->name() == "constant_1");
}

TEST_CASE("generated names skip the names given, and every name is found") {
  // Each unnamed system takes the smallest free "<type>_<n>", the given names included.
  DiagramBuilder b;
  auto* a = b.AddSystem<Constant>(1.0);
  b.AddNamedSystem<Constant>("constant_1", 2.0);
  auto* c = b.AddSystem<Constant>(3.0);
  auto* gain = b.AddNamedSystem<Gain>("constant_3", 1.0);
  auto* e = b.AddSystem<Constant>(4.0);
  std::vector<const Gain*> gains;
  for (int i = 0; i < 2000; ++i)
    gains.push_back(b.AddNamedSystem<Gain>("g" + std::to_string(i), 1.0));
  for (const Gain* g : gains) b.Connect(*a, *g);
  b.Connect(*c, *gain);
  auto d = b.Build("named");
  CHECK(a->name() == "constant_0");
  CHECK(c->name() == "constant_2");
  CHECK(e->name() == "constant_4");
  for (int i = 0; i < 2000; ++i) CHECK(&d->GetSubsystemByName("g" + std::to_string(i)) == gains[i]);
  CHECK(&d->GetSubsystemByName("constant_2") == c);
  CHECK_THROWS_WITH(d->GetSubsystemByName("g2000"), Contains("has no subsystem 'g2000'"));
  // Renamed after Build: the index misses it, the scan behind it finds it.
  const_cast<Gain*>(gains[7])->set_name("renamed");
  CHECK(&d->GetSubsystemByName("renamed") == gains[7]);
  CHECK_THROWS_WITH(d->GetSubsystemByName("g7"), Contains("has no subsystem 'g7'"));
}

TEST_CASE("a subsystem name with a dot is refused") {
  DiagramBuilder b;
  b.AddNamedSystem<Constant>("a.b", 1.0);
  CHECK_THROWS_WITH((void)b.Build(), Contains("'a.b' may not contain '.'"));
}

TEST_CASE("a connection records its systems' subsystem indices and its ports' indices") {
  DiagramBuilder b;
  auto* c = b.AddNamedSystem<Constant>("c", 1.0);
  auto* x = b.AddNamedSystem<Integrator>("x", Vector::Constant(1, 0.0));
  auto* g = b.AddNamedSystem<Gain>("g", 2.0);
  b.Connect(*g, *x);
  b.Connect(*c, *g);
  auto d = b.Build();
  REQUIRE(d->connections().size() == 2);
  for (const Connection& k : d->connections()) {
    CHECK(&d->get_subsystem(k.source_subsystem) == &k.source->system());
    CHECK(&d->get_subsystem(k.destination_subsystem) == &k.destination->system());
    CHECK(k.source_port == k.source->index().value());
    CHECK(k.destination_port == k.destination->index().value());
  }
  CHECK(d->connections()[0].source_subsystem == 2);
  CHECK(d->connections()[0].destination_subsystem == 1);
}

TEST_CASE("an unconnected input of a nested diagram is refused, naming it") {
  DiagramBuilder b;
  b.AddNamedSystem<Constant>("c", 1.0);
  b.AddSystem(GainStage(2.0, "stage"));
  CHECK_THROWS_WITH((void)b.Build("outer"), Contains("stage.u") && Contains("not connected"));
}

TEST_CASE("unknown port names are refused with the names that exist") {
  Gain g(1.0);
  CHECK_THROWS_WITH(g.get_input_port("x"), Contains("no input port 'x'") && Contains("u"));
}

TEST_CASE("ToGraphviz draws every leaf and a cluster per sub-diagram") {
  DiagramBuilder b;
  auto* c = b.AddNamedSystem<Constant>("source", 1.0);
  auto* stage = b.AddSystem(GainStage(2.0, "stage"));
  b.Connect(*c, *stage);
  auto d = b.Build("top");
  const std::string dot = d->ToGraphviz();
  CHECK(dot.rfind("digraph", 0) == 0);
  CHECK(dot.find("subgraph cluster_") != std::string::npos);
  CHECK(dot.find("label=\"stage\"") != std::string::npos);
  CHECK(dot.find("source") != std::string::npos);
  CHECK(dot.find("->") != std::string::npos);
}

namespace {
// y = 1 / u: infinite for u = 0.
class Reciprocal final : public LeafSystem {
 public:
  Reciprocal() {
    DeclareVectorInputPort("u", 1);
    DeclareVectorOutputPort("y", 1, &Reciprocal::Calc);
  }

 private:
  void Calc(const Context& c, VectorView y) const {
    y[0] = 1.0 / EvalVectorInput(c, InputPortIndex{0})[0];
  }
};
}  // namespace

TEST_CASE("a non-finite output names the block and port that produced it") {
  DiagramBuilder b;
  auto* c = b.AddNamedSystem<Constant>("zero", 0.0);
  auto* r = b.AddNamedSystem<Reciprocal>("reciprocal");
  auto* integ = b.AddNamedSystem<Integrator>("integ", 1);
  b.Connect(*c, *r);
  b.Connect(*r, *integ);
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  CHECK_THROWS_WITH(r->get_output_port(0).Eval(*ctx),
                    Contains("reciprocal.y") && Contains("inf") && Contains("t = 0"));
  // The same error surfaces from a simulation, not a solver failure.
  Simulator sim(*d);
  CHECK_THROWS_AS(sim.AdvanceTo(1.0), SimulationError);
  CHECK_THROWS_WITH(sim.AdvanceTo(1.0), Contains("reciprocal.y"));
}

namespace {
// Outputs (u, 2u, 3u) as "whole" and views of it; counts the whole's calculations.
class CountingTriple final : public LeafSystem {
 public:
  CountingTriple() {
    DeclareVectorInputPort("u", 1);
    const OutputPort& whole = DeclareVectorOutputPort("whole", 3, &CountingTriple::Calc);
    const OutputPort& tail = DeclareVectorOutputSlice("tail", whole, 1, 2);
    DeclareVectorOutputSlice("third", tail, 1, 1);  // a slice of a slice
  }
  mutable std::atomic<int> calls{0};

 private:
  void Calc(const Context& c, VectorView y) const {
    ++calls;
    const double u = EvalVectorInput(c, InputPortIndex{0})[0];
    y << u, 2 * u, 3 * u;
  }
};
}  // namespace

TEST_CASE("an output slice reads its elements of the whole output, computed once for all") {
  DiagramBuilder b;
  auto* source = b.AddSystem<Constant>(1.5);
  auto* triple = b.AddSystem<CountingTriple>();
  auto* gain = b.AddSystem<Gain>(10.0);
  b.Connect(*source, *triple);
  b.Connect(triple->get_output_port("third"), gain->get_input_port(0));
  b.ExportOutput(triple->get_output_port("whole"), "whole");
  b.ExportOutput(triple->get_output_port("tail"), "tail");
  b.ExportOutput(gain->get_output_port(0), "ten_times_third");
  auto diagram = b.Build();
  auto context = diagram->CreateDefaultContext();
  // By hand: whole = (1.5, 3, 4.5), tail = (3, 4.5), third = 4.5, through the gain 45.
  CHECK(diagram->get_output_port("ten_times_third").Eval(*context)[0] == 45.0);
  const ConstVectorView tail = diagram->get_output_port("tail").Eval(*context);
  REQUIRE(tail.size() == 2);
  CHECK(tail[0] == 3.0);
  CHECK(tail[1] == 4.5);
  CHECK(diagram->get_output_port("whole").Eval(*context)[0] == 1.5);
  CHECK(triple->calls == 1);
  CHECK(triple->get_output_port("tail").size() == 2);
}

namespace {
class BadSlices final : public LeafSystem {
 public:
  explicit BadSlices(int which) {
    const OutputPort& whole = DeclareVectorOutputPort(
        "whole", 2, [](const Context&, VectorView y) { y.setZero(); }, DependsOn::NoInputs());
    const OutputPort& abstract =
        DeclareAbstractOutputPort("abstract", 0, &BadSlices::CalcInt, DependsOn::NoInputs());
    if (which == 0) DeclareVectorOutputSlice("past_end", whole, 1, 2);
    if (which == 1) DeclareVectorOutputSlice("negative", whole, -1, 1);
    if (which == 2) DeclareVectorOutputSlice("of_abstract", abstract, 0, 1);
  }
  void CalcInt(const Context&, int* v) const { *v = 0; }
};
class ForeignSlice final : public LeafSystem {
 public:
  explicit ForeignSlice(const OutputPort& other) { DeclareVectorOutputSlice("s", other, 0, 1); }
};
}  // namespace

TEST_CASE("an output slice outside its whole, of an abstract output or of another system fails") {
  CHECK_THROWS_WITH(BadSlices(0), Contains("elements [1, 3) are outside") && Contains("has 2"));
  CHECK_THROWS_WITH(BadSlices(1), Contains("elements [-1, 0)"));
  CHECK_THROWS_WITH(BadSlices(2), Contains("is abstract"));
  const Constant other(1.0);
  CHECK_THROWS_WITH(ForeignSlice(other.get_output_port(0)),
                    Contains("must view an output of this system"));
}
