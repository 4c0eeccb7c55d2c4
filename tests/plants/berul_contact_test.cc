// GraspedObject and PressureSensor: the contact law against hand-computed values, no pulling, the
// objects' stiffness order, the static penetration of a pushed pad against the inverse of the law,
// and the sensor's held, scaled and noisy samples against the paper's levels and statistics.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "blocks/sources/signal_generator.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/berul/grasped_object.h"
#include "plants/berul/pressure_sensor.h"

using namespace handsim;

namespace {

// The force [N] the object block outputs for fingertip distance r [m] and rate r_dot [m/s].
double BlockForce(const GraspedObjectParameters& p, double r, double r_dot) {
  const GraspedObject object(p);
  auto context = object.CreateDefaultContext();
  context->FixInputPort(0, Vector::Constant(1, r));
  context->FixInputPort(1, Vector::Constant(1, r_dot));
  return object.get_output_port("force").Eval(*context)[0];
}

// A fingertip pad of mass m moving along r, pushed towards the object centre by a constant force
// and damped by c: m r'' = F_contact - F_push - c r'.
class PushedPad final : public LeafSystem {
 public:
  PushedPad(double mass, double damping, double push, double r0)
      : mass_(mass), damping_(damping), push_(push) {
    DeclareVectorInputPort("force", 1);
    DeclareContinuousState(Eigen::Vector2d(r0, 0.0));
    DeclareVectorOutputPort("r", 1, &PushedPad::CalcR, DependsOn::NoInputs());
    DeclareVectorOutputPort("r_dot", 1, &PushedPad::CalcRDot, DependsOn::NoInputs());
  }
  void DoCalcTimeDerivatives(const Context& context, VectorView xdot) const override {
    const ConstVectorView x = context.get_continuous_state();
    xdot[0] = x[1];
    xdot[1] = (EvalVectorInput(context, InputPortIndex{0})[0] - push_ - damping_ * x[1]) / mass_;
  }

 private:
  void CalcR(const Context& context, VectorView y) const {
    y[0] = context.get_continuous_state()[0];
  }
  void CalcRDot(const Context& context, VectorView y) const {
    y[0] = context.get_continuous_state()[1];
  }
  double mass_, damping_, push_;
};

}  // namespace

TEST_CASE("the object pushes nothing out of contact and nothing at first touch, even at speed") {
  for (const GraspedObjectParameters& p :
       {RubberBallParameters(), SpongyBallParameters(), BalloonParameters()}) {
    const double touch = p.radius + p.pad_radius;
    CHECK(BlockForce(p, touch + 0.01, 0.0) == 0.0);
    CHECK(BlockForce(p, touch + 1e-6, -0.5) == 0.0);  // approaching fast, not yet touching
    CHECK(BlockForce(p, touch, -0.5) == 0.0);         // touching, approaching at 0.5 m/s
    CHECK(BlockForce(p, touch - 1e-9, -0.5) < 1e-4);  // and continuous just inside
  }
}

TEST_CASE("the contact force matches the Hunt-Crossley law at hand-computed points") {
  // Rubber: R + pad = 0.048 m, k = 1e4 N/m at 1 mm, n = 1.5, d = 6 s/m; delta = 0.4 mm:
  // F = 1e4 * 1e-3 * 0.4^1.5 = 2.529822 N; at delta_dot = 0.01 m/s, times 1.06 = 2.681612 N.
  const GraspedObjectParameters rubber = RubberBallParameters();
  CHECK(BlockForce(rubber, 0.0476, 0.0) == Approx(2.529822).epsilon(1e-6));
  CHECK(BlockForce(rubber, 0.0476, -0.01) == Approx(2.681612).epsilon(1e-6));
  // Spongy: R + pad = 0.038 m, k = 1e3, n = 1.5; delta = 0.9 mm: F = 1 * 0.9^1.5 = 0.853815 N.
  CHECK(BlockForce(SpongyBallParameters(), 0.0371, 0.0) == Approx(0.853815).epsilon(1e-6));
  // Balloon: R + pad = 0.043 m, k = 1e2, n = 1, d = 12; delta = 2 mm: 0.2 N; at 0.02 m/s, 0.248 N.
  CHECK(BlockForce(BalloonParameters(), 0.041, 0.0) == Approx(0.2).epsilon(1e-9));
  CHECK(BlockForce(BalloonParameters(), 0.041, -0.02) == Approx(0.248).epsilon(1e-9));
  // A quadratic law: k = 500 N/m at 2 mm, delta = 3 mm: F = 500 * 0.002 * 1.5^2 = 2.25 N.
  GraspedObjectParameters quadratic;
  quadratic.radius = 0.05;
  quadratic.pad_radius = 0.0;
  quadratic.stiffness = 500;
  quadratic.reference_penetration = 0.002;
  quadratic.exponent = 2.0;
  quadratic.damping = 0.0;
  CHECK(BlockForce(quadratic, 0.047, 0.3) == Approx(2.25).epsilon(1e-9));
}

TEST_CASE("a fast-withdrawing finger is never pulled into the object") {
  const GraspedObjectParameters rubber = RubberBallParameters();  // d = 6 s/m
  const double r = rubber.radius + rubber.pad_radius - 0.001;     // 1 mm deep: F_el = 10 N
  // Hunt-Crossley alone would give 10 * (1 - 6 * 1) = -50 N at r_dot = 1 m/s.
  CHECK(BlockForce(rubber, r, 1.0) == 0.0);
  CHECK(BlockForce(rubber, r, 100.0) == 0.0);
  CHECK(BlockForce(rubber, r, 1.0 / 6.0) == Approx(0.0).margin(1e-12));  // where the law crosses 0
  double previous = BlockForce(rubber, r, -0.1);
  for (double r_dot = -0.1; r_dot <= 1.0; r_dot += 0.01) {
    const double f = BlockForce(rubber, r, r_dot);
    CHECK(f >= 0.0);
    CHECK(f <= previous + 1e-12);  // withdrawing faster never pushes harder
    previous = f;
  }
}

TEST_CASE("at equal penetration the rubber ball is stiffer than the spongy ball than the balloon") {
  const GraspedObjectParameters rubber = RubberBallParameters();
  const GraspedObjectParameters spongy = SpongyBallParameters();
  const GraspedObjectParameters balloon = BalloonParameters();
  CHECK(rubber.radius == 0.04);  // the paper's diameters: 8, 6, 7 cm
  CHECK(spongy.radius == 0.03);
  CHECK(balloon.radius == 0.035);
  for (double delta = 2e-5; delta < 0.02; delta *= 1.3) {
    const double f_rubber = BlockForce(rubber, rubber.radius + rubber.pad_radius - delta, 0.0);
    const double f_spongy = BlockForce(spongy, spongy.radius + spongy.pad_radius - delta, 0.0);
    const double f_balloon = BlockForce(balloon, balloon.radius + balloon.pad_radius - delta, 0.0);
    CHECK(f_rubber > f_spongy);
    CHECK(f_spongy > f_balloon);
    CHECK(f_balloon > 0.0);
  }
}

TEST_CASE("a pad pushed with a constant force settles at the inverse of the static law") {
  // The paper's highest level, 0.1733 N (0.04 V). Static inverse: delta = delta_ref *
  // (F / (k delta_ref))^(1/n): rubber 1e-3 * 0.01733^(2/3) = 66.95 um, spongy 1e-3 *
  // 0.1733^(2/3) = 310.7 um, balloon 0.1733 / 100 = 1.733 mm.
  const double push = 0.1733;
  const struct {
    GraspedObjectParameters p;
    double expected_delta;
  } cases[] = {{RubberBallParameters(), 1e-3 * std::pow(0.01733, 2.0 / 3.0)},
               {SpongyBallParameters(), 1e-3 * std::pow(0.1733, 2.0 / 3.0)},
               {BalloonParameters(), 0.1733 / 100.0}};
  CHECK(cases[0].expected_delta == Approx(66.95e-6).epsilon(1e-3));
  for (const auto& c : cases) {
    CHECK(StaticPenetration(c.p, push) == Approx(c.expected_delta).epsilon(1e-12));
    DiagramBuilder builder;
    const double touch = c.p.radius + c.p.pad_radius;
    auto* pad = builder.AddSystem<PushedPad>(0.01, 2.0, push, touch);
    auto* object = builder.AddSystem<GraspedObject>(c.p);
    builder.Connect(*pad, "r", *object, "r");
    builder.Connect(*pad, "r_dot", *object, "r_dot");
    builder.Connect(*object, "force", *pad, "force");
    auto diagram = builder.Build();
    SimulatorConfig config;
    config.rtol = 1e-10;
    config.atol = 1e-13;
    Simulator sim(*diagram, nullptr, config);
    sim.AdvanceTo(2.0);
    const double r = sim.get_context().get_continuous_state()[0];
    CHECK(touch - r == Approx(c.expected_delta).epsilon(1e-6));
  }
}

TEST_CASE("the object rejects parameters outside their ranges") {
  GraspedObjectParameters p;
  p.exponent = 0.5;
  CHECK_THROWS_AS(GraspedObject(p), DiagramError);
  p = GraspedObjectParameters();
  p.radius = 0.0;
  CHECK_THROWS_AS(GraspedObject(p), DiagramError);
  p = GraspedObjectParameters();
  p.damping = -1.0;
  CHECK_THROWS_AS(GraspedObject(p), DiagramError);
}

TEST_CASE("without noise the sensor holds force / 4.33 N/V between samples at the paper's levels") {
  const PressureSensor sensor;  // 1 ms, 4.33 N/V, no noise
  CHECK(sensor.sample_period() == 1e-3);
  auto context = sensor.CreateDefaultContext();
  context->FixInputPort(0, Vector::Constant(1, 0.0433));
  Simulator sim(sensor, std::move(context));
  const auto volts = [&sim, &sensor] {
    return sensor.get_output_port("volts").Eval(sim.get_context())[0];
  };
  CHECK(volts() == 0.0);  // nothing sampled yet
  sim.AdvanceTo(0.0005);  // the sample at t = 0 is held at mid-period
  CHECK(volts() == 0.0433 / 4.33);
  CHECK(volts() == Approx(0.01).epsilon(1e-12));
  // A new force between samples does not reach the output until the next sample (held state).
  sim.get_mutable_context().FixInputPort(0, Vector::Constant(1, 0.108));
  CHECK(volts() == 0.0433 / 4.33);
  sim.AdvanceTo(0.00099);
  CHECK(volts() == 0.0433 / 4.33);
  sim.AdvanceTo(0.0015);
  CHECK(volts() == 0.108 / 4.33);
  CHECK(volts() == Approx(0.025).margin(1e-4));  // 0.02494 V: the paper rounds 0.1083 N to 0.108
  sim.get_mutable_context().FixInputPort(0, Vector::Constant(1, 0.1733));
  sim.AdvanceTo(0.0025);
  CHECK(volts() == Approx(0.04).margin(1e-4));  // 0.04002 V
  sim.get_mutable_context().FixInputPort(0, Vector::Constant(1, 0.0866));
  sim.AdvanceTo(0.0035);
  CHECK(volts() == Approx(0.02).margin(1e-4));  // the level of Tables III-IV
}

TEST_CASE("the sensor noise has the given mean and standard deviation over 20000 samples") {
  PressureSensorParameters p;
  p.noise_std = 0.002;  // V
  p.seed = 42;
  const PressureSensor sensor(p);
  auto context = sensor.CreateDefaultContext();
  const double force = 0.1733;
  context->FixInputPort(0, Vector::Constant(1, force));
  Simulator sim(sensor, std::move(context));
  constexpr int kSamples = 20000;
  double sum = 0, sum_sq = 0;
  for (int k = 0; k < kSamples; ++k) {
    sim.AdvanceTo((k + 0.5) * 1e-3);
    const double noise = sensor.get_output_port("volts").Eval(sim.get_context())[0] - force / 4.33;
    sum += noise;
    sum_sq += noise * noise;
  }
  const double mean = sum / kSamples;
  const double std_dev = std::sqrt(sum_sq / kSamples - mean * mean);
  // 4 standard errors: of the mean sigma / sqrt(N) = 14 uV, of the std sigma / sqrt(2N) = 10 uV.
  CHECK(std::abs(mean) < 4 * 0.002 / std::sqrt(kSamples));
  CHECK(std::abs(std_dev - 0.002) < 4 * 0.002 / std::sqrt(2.0 * kSamples));
}

TEST_CASE("the same seed reproduces the noisy sequence and another seed changes it") {
  const auto run = [](std::uint64_t seed) {
    PressureSensorParameters p;
    p.noise_std = 0.01;
    p.seed = seed;
    const PressureSensor sensor(p);
    auto context = sensor.CreateDefaultContext();
    context->FixInputPort(0, Vector::Constant(1, 0.05));
    Simulator sim(sensor, std::move(context));
    std::vector<double> out;
    for (int k = 0; k < 50; ++k) {
      sim.AdvanceTo((k + 0.5) * 1e-3);
      out.push_back(sensor.get_output_port("volts").Eval(sim.get_context())[0]);
    }
    return out;
  };
  const std::vector<double> a = run(7), b = run(7), c = run(8);
  CHECK(a == b);
  CHECK(a != c);
  // Sample k carries the k-th standard normal of the seed.
  CHECK(a[3] == Approx(0.05 / 4.33 + 0.01 * SignalGenerator::StandardNormalSample(7, 3)));
}

TEST_CASE("the sensor rejects parameters outside their ranges") {
  PressureSensorParameters p;
  p.gain = 0.0;
  CHECK_THROWS_AS(PressureSensor(p), DiagramError);
  p = PressureSensorParameters();
  p.noise_std = -1e-3;
  CHECK_THROWS_AS(PressureSensor(p), DiagramError);
  p = PressureSensorParameters();
  p.sample_period = 0.0;
  CHECK_THROWS_AS(PressureSensor(p), DiagramError);
}
