// Sources against hand-computed waveforms: Constant, and every SignalGenerator waveform at chosen
// times; the chirp's zero crossings against the roots of its phase polynomial; the random
// waveform's determinism and its sample statistics against the normal distribution.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include "blocks/continuous/integrator.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/signal_generator.h"
#include "blocks/sources/smooth_ramp.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
using Catch::Contains;

namespace {

constexpr double kPi = std::numbers::pi;

// The output of a one-output source at time t.
double OutputAt(const System& source, Context& context, double t) {
  context.SetTime(t);
  return source.get_output_port(0).Eval(context)[0];
}

}  // namespace

TEST_CASE("a constant outputs its value, which can be changed by name as a parameter") {
  Constant c(Eigen::Vector3d(1.0, -2.0, 3.5), "N");
  auto ctx = c.CreateDefaultContext();
  CHECK(c.get_output_port("y").size() == 3);
  CHECK(c.num_input_ports() == 0);
  CHECK(c.get_output_port(0).Eval(*ctx)[1] == -2.0);
  const ParameterIndex value = c.GetParameterIndex("value");
  CHECK(c.get_parameter_spec(value).unit == "N");
  ctx->SetNumericParameter(value, Matrix(Eigen::Vector3d(4.0, 5.0, 6.0)));
  CHECK(c.get_output_port(0).Eval(*ctx)[2] == 6.0);
  Constant scalar(2.5);
  auto sctx = scalar.CreateDefaultContext();
  CHECK(OutputAt(scalar, *sctx, 7.0) == 2.5);
}

TEST_CASE("a sine takes its hand-computed values at eighth and quarter periods") {
  SignalGeneratorOptions o;
  o.amplitude = 2.0;
  o.frequency = 1.0;
  o.offset = 0.5;
  SignalGenerator sine(Waveform::kSine, o, "V");
  auto ctx = sine.CreateDefaultContext();
  CHECK(OutputAt(sine, *ctx, 0.0) == Approx(0.5).margin(1e-15));
  CHECK(OutputAt(sine, *ctx, 0.125) == Approx(0.5 + std::sqrt(2.0)).epsilon(1e-14));
  CHECK(OutputAt(sine, *ctx, 0.25) == Approx(2.5).epsilon(1e-14));
  CHECK(OutputAt(sine, *ctx, 0.75) == Approx(-1.5).epsilon(1e-14));
  CHECK(OutputAt(sine, *ctx, 10.25) == Approx(2.5).epsilon(1e-12));
  // A phase of pi/2 makes it a cosine; doubling the frequency halves the period.
  ctx->SetNumericParameter(sine.GetParameterIndex("phase"), kPi / 2);
  ctx->SetNumericParameter(sine.GetParameterIndex("frequency"), 2.0);
  CHECK(OutputAt(sine, *ctx, 0.0) == Approx(2.5).epsilon(1e-14));
  CHECK(OutputAt(sine, *ctx, 0.125) == Approx(0.5).margin(1e-14));  // cos(pi/2)
  CHECK(OutputAt(sine, *ctx, 0.25) == Approx(-1.5).epsilon(1e-14));
}

TEST_CASE("a square wave is +A in the first half of each period and -A in the second") {
  SignalGeneratorOptions o;
  o.amplitude = 3.0;
  o.frequency = 2.0;  // period 0.5 s
  SignalGenerator square(Waveform::kSquare, o);
  auto ctx = square.CreateDefaultContext();
  for (int period = 0; period < 4; ++period) {
    for (double fraction : {0.01, 0.2, 0.49}) {
      INFO("period " << period << ", fraction " << fraction);
      const double t = (period + fraction) * 0.5;
      CHECK(OutputAt(square, *ctx, t) == 3.0);
      CHECK(OutputAt(square, *ctx, t + 0.25) == -3.0);
    }
  }
  // A phase of pi shifts it by half a period.
  ctx->SetNumericParameter(square.GetParameterIndex("phase"), kPi);
  CHECK(OutputAt(square, *ctx, 0.1) == -3.0);
  CHECK(OutputAt(square, *ctx, 0.35) == 3.0);
}

TEST_CASE("a sawtooth ramps from offset - A to offset + A over each period, as in Simulink") {
  SignalGeneratorOptions o;
  o.amplitude = 2.0;
  o.frequency = 0.5;  // period 2 s, slope 2 A f = 2 per second
  o.offset = 1.0;
  SignalGenerator saw(Waveform::kSawtooth, o);
  auto ctx = saw.CreateDefaultContext();
  CHECK(OutputAt(saw, *ctx, 0.0) == Approx(-1.0));
  CHECK(OutputAt(saw, *ctx, 0.5) == Approx(0.0).margin(1e-14));
  CHECK(OutputAt(saw, *ctx, 1.0) == Approx(1.0));
  CHECK(OutputAt(saw, *ctx, 1.5) == Approx(2.0));
  CHECK(OutputAt(saw, *ctx, 1.999) == Approx(3.0 - 0.002).epsilon(1e-12));
  CHECK(OutputAt(saw, *ctx, 2.0) == Approx(-1.0));  // back to the bottom
  CHECK(OutputAt(saw, *ctx, 7.25) == Approx(-1.0 + 2 * 1.25));
  // A phase of pi starts it in the middle of the ramp.
  ctx->SetNumericParameter(saw.GetParameterIndex("phase"), kPi);
  CHECK(OutputAt(saw, *ctx, 0.0) == Approx(1.0));
}

TEST_CASE("a step is the offset before the step time and offset + amplitude from it on") {
  SignalGeneratorOptions o;
  o.amplitude = 4.0;
  o.offset = -1.0;
  o.step_time = 1.5;
  SignalGenerator step(Waveform::kStep, o, "N*m");
  auto ctx = step.CreateDefaultContext();
  CHECK(OutputAt(step, *ctx, 0.0) == -1.0);
  CHECK(OutputAt(step, *ctx, 1.4999) == -1.0);
  CHECK(OutputAt(step, *ctx, 1.5) == 3.0);
  CHECK(OutputAt(step, *ctx, 100.0) == 3.0);
  CHECK(step.get_parameter_spec(step.GetParameterIndex("step_time")).unit == "s");
  CHECK(step.get_parameter_spec(step.GetParameterIndex("amplitude")).unit == "N*m");
  CHECK_FALSE(step.get_output_port(0).depends_on().all());
  CHECK(step.get_output_port(0).depends_on().names().empty());
}

TEST_CASE("a pulse train is on for the duty cycle of each period after its delay") {
  SignalGeneratorOptions o;
  o.amplitude = 5.0;
  o.offset = 1.0;
  o.frequency = 10.0;   // period 0.1 s
  o.duty_cycle = 0.25;  // on for 0.025 s
  o.delay = 0.3;
  SignalGenerator pulse(Waveform::kPulse, o);
  auto ctx = pulse.CreateDefaultContext();
  CHECK(OutputAt(pulse, *ctx, 0.0) == 1.0);
  CHECK(OutputAt(pulse, *ctx, 0.205) == 1.0);  // would be "on" if the train extended back
  for (int k = 0; k < 5; ++k) {
    INFO("pulse " << k);
    const double start = 0.3 + 0.1 * k;
    CHECK(OutputAt(pulse, *ctx, start + 0.001) == 6.0);
    CHECK(OutputAt(pulse, *ctx, start + 0.024) == 6.0);
    CHECK(OutputAt(pulse, *ctx, start + 0.026) == 1.0);
    CHECK(OutputAt(pulse, *ctx, start + 0.099) == 1.0);
  }
  ctx->SetNumericParameter(pulse.GetParameterIndex("duty_cycle"), 1.0);
  CHECK(OutputAt(pulse, *ctx, 0.299) == 1.0);
  CHECK(OutputAt(pulse, *ctx, 0.399) == 6.0);
  CHECK(OutputAt(pulse, *ctx, 0.7) == 6.0);
}

TEST_CASE("a chirp crosses zero at the roots of its phase and sweeps its frequency linearly") {
  // f0 = 1 Hz, f1 = 5 Hz at T = 2 s: phase 2 pi (t + t^2), zero where t + t^2 = k / 2, i.e.
  // t_k = (sqrt(1 + 2k) - 1) / 2; instantaneous frequency f(t) = 1 + 2 t Hz.
  SignalGeneratorOptions o;
  o.amplitude = 1.5;
  o.start_frequency = 1.0;
  o.target_frequency = 5.0;
  o.target_time = 2.0;
  SignalGenerator chirp(Waveform::kChirp, o);
  auto ctx = chirp.CreateDefaultContext();
  const auto root = [](int k) { return (std::sqrt(1.0 + 2.0 * k) - 1.0) / 2.0; };
  // Locates the zero crossing inside [a, b] by bisection on the block's output.
  const auto crossing = [&](double a, double b) {
    const double ya = OutputAt(chirp, *ctx, a);
    for (int i = 0; i < 100; ++i) {
      const double m = 0.5 * (a + b);
      if ((OutputAt(chirp, *ctx, m) > 0) == (ya > 0))
        a = m;
      else
        b = m;
    }
    return 0.5 * (a + b);
  };
  std::vector<double> crossings;
  for (int k = 1; k <= 24; ++k) {
    // Brackets halfway to the neighbouring roots contain exactly one crossing.
    const double a = 0.5 * (root(k - 1) + root(k)), b = 0.5 * (root(k) + root(k + 1));
    crossings.push_back(crossing(a, b));
    CHECK(crossings.back() == Approx(root(k)).epsilon(1e-12));
  }
  // The phase is quadratic, so the mean frequency between two crossings, 1 / (2 dt), is exactly
  // the instantaneous frequency at their midpoint, here from 2 Hz to 7 Hz: through f1 = 5 Hz at
  // T = 2 s and beyond.
  for (std::size_t i = 0; i + 1 < crossings.size(); ++i) {
    const double mid = 0.5 * (crossings[i] + crossings[i + 1]);
    const double measured = 1.0 / (2.0 * (crossings[i + 1] - crossings[i]));
    CHECK(measured == Approx(1.0 + 2.0 * mid).epsilon(1e-9));
  }
  CHECK(crossings.back() > o.target_time);
  CHECK(OutputAt(chirp, *ctx, 0.0) == 0.0);
  // Peak between the first two roots: phase pi/2 where t + t^2 = 1/4.
  CHECK(OutputAt(chirp, *ctx, (std::sqrt(2.0) - 1.0) / 2.0) == Approx(1.5).epsilon(1e-12));
}

TEST_CASE("random values are a pure function of seed and sample index") {
  SignalGeneratorOptions o;
  o.sample_period = 0.01;
  o.seed = 42;
  SignalGenerator a(Waveform::kRandom, o), b(Waveform::kRandom, o);
  o.seed = 43;
  SignalGenerator other(Waveform::kRandom, o);
  auto ca = a.CreateDefaultContext(), cb = b.CreateDefaultContext();
  auto cother = other.CreateDefaultContext();
  const int n = 1000;
  std::vector<double> forward(n);
  for (int k = 0; k < n; ++k) forward[k] = OutputAt(a, *ca, (k + 0.5) * 0.01);
  int differing = 0;
  for (int k = n - 1; k >= 0; --k) {  // another block and context, backwards in time
    CHECK(OutputAt(b, *cb, (k + 0.5) * 0.01) == forward[k]);
    if (OutputAt(other, *cother, (k + 0.5) * 0.01) != forward[k]) ++differing;
  }
  CHECK(differing == n);
  CHECK(forward[0] == SignalGenerator::StandardNormalSample(42, 0));
  // Setting the seed parameter selects the sequence of a block built with that seed.
  ca->SetNumericParameter(a.GetParameterIndex("seed"), 43.0);
  CHECK(OutputAt(a, *ca, 0.125) == OutputAt(other, *cother, 0.125));
  // Held within each sample period, new at the next one.
  ca->SetNumericParameter(a.GetParameterIndex("seed"), 42.0);
  for (int k : {0, 1, 17, 500}) {
    INFO("sample " << k);
    for (double fraction : {0.001, 0.3, 0.7, 0.999})
      CHECK(OutputAt(a, *ca, (k + fraction) * 0.01) == forward[k]);
    CHECK(forward[k + 1] != forward[k]);
  }
}

TEST_CASE("random values are the same when evaluated from several threads at once") {
  SignalGeneratorOptions o;
  o.sample_period = 1e-3;
  o.seed = 7;
  const SignalGenerator noise(Waveform::kRandom, o);
  const int n = 2048;  // a power of two, so that every odd stride below visits each sample once
  std::vector<double> serial(n);
  {
    auto ctx = noise.CreateDefaultContext();
    for (int k = 0; k < n; ++k) serial[k] = OutputAt(noise, *ctx, (k + 0.5) * 1e-3);
  }
  std::vector<std::vector<double>> results(4, std::vector<double>(n));
  std::vector<std::thread> threads;
  for (int w = 0; w < 4; ++w) {
    threads.emplace_back([&, w] {
      auto ctx = noise.CreateDefaultContext();
      // Each thread visits the samples in its own order.
      for (int i = 0; i < n; ++i) {
        const int k = (i * (2 * w + 1) + 13 * w) % n;
        results[w][k] = OutputAt(noise, *ctx, (k + 0.5) * 1e-3);
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int w = 0; w < 4; ++w) CHECK(results[w] == serial);
}

TEST_CASE("random values have the mean, deviation and spread of a normal distribution") {
  SignalGeneratorOptions o;
  o.amplitude = 0.5;  // standard deviation
  o.offset = 2.0;     // mean
  o.sample_period = 0.01;
  for (std::uint64_t seed : {0, 1, 123456789}) {
    INFO("seed " << seed);
    o.seed = seed;
    SignalGenerator noise(Waveform::kRandom, o, "N");
    auto ctx = noise.CreateDefaultContext();
    const int n = 20000;
    std::vector<double> x(n);
    for (int k = 0; k < n; ++k) x[k] = OutputAt(noise, *ctx, (k + 0.5) * 0.01);
    double mean = 0;
    for (double v : x) mean += v;
    mean /= n;
    double var = 0, within_one_sigma = 0, lag1 = 0;
    for (int k = 0; k < n; ++k) {
      var += (x[k] - mean) * (x[k] - mean);
      if (std::abs(x[k] - 2.0) < 0.5) within_one_sigma += 1;
      if (k > 0) lag1 += (x[k] - mean) * (x[k - 1] - mean);
    }
    var /= n - 1;
    const double sd = std::sqrt(var);
    // Five standard errors: false failures are below one in a million per check.
    CHECK(std::abs(mean - 2.0) < 5 * 0.5 / std::sqrt(n));
    CHECK(std::abs(sd - 0.5) < 5 * 0.5 / std::sqrt(2.0 * n));
    const double p = std::erf(1.0 / std::sqrt(2.0));  // 0.6827 within one sigma
    CHECK(std::abs(within_one_sigma / n - p) < 5 * std::sqrt(p * (1 - p) / n));
    CHECK(std::abs(lag1 / (var * (n - 1))) < 5 / std::sqrt(n));
  }
}

TEST_CASE("each waveform declares only the parameters it uses, with units") {
  SignalGenerator sine(Waveform::kSine, {}, "rad/s");
  CHECK(sine.num_parameters() == 4);
  CHECK(sine.get_parameter_spec(sine.GetParameterIndex("amplitude")).unit == "rad/s");
  CHECK(sine.get_parameter_spec(sine.GetParameterIndex("offset")).unit == "rad/s");
  CHECK(sine.get_parameter_spec(sine.GetParameterIndex("frequency")).unit == "Hz");
  CHECK(sine.get_parameter_spec(sine.GetParameterIndex("phase")).unit == "rad");
  SignalGenerator noise(Waveform::kRandom);
  CHECK(noise.get_parameter_spec(noise.GetParameterIndex("sample_period")).unit == "s");
  CHECK_THROWS_WITH(noise.GetParameterIndex("frequency"), Contains("seed"));
  SignalGenerator chirp(Waveform::kChirp);
  CHECK(chirp.get_parameter_spec(chirp.GetParameterIndex("target_time")).unit == "s");
  CHECK(chirp.get_parameter_spec(chirp.GetParameterIndex("start_frequency")).unit == "Hz");
  SignalGenerator pulse(Waveform::kPulse);
  CHECK(pulse.get_parameter_spec(pulse.GetParameterIndex("duty_cycle")).max == 1.0);
  CHECK(pulse.get_output_port("y").size() == 1);
  CHECK(pulse.num_input_ports() == 0);
}

TEST_CASE("options outside their ranges are refused with the option's name") {
  const auto with = [](auto change) {
    SignalGeneratorOptions o;
    change(o);
    return o;
  };
  CHECK_THROWS_AS(SignalGenerator(Waveform::kSine, with([](auto& o) { o.frequency = -1; })),
                  DiagramError);
  CHECK_THROWS_WITH(SignalGenerator(Waveform::kSine, with([](auto& o) { o.frequency = -1; })),
                    Contains("SignalGenerator") && Contains("'frequency'") && Contains(">= 0"));
  CHECK_THROWS_WITH(SignalGenerator(Waveform::kPulse, with([](auto& o) { o.duty_cycle = 0; })),
                    Contains("'duty_cycle'") && Contains("(0, 1]"));
  CHECK_THROWS_WITH(SignalGenerator(Waveform::kPulse, with([](auto& o) { o.duty_cycle = 1.5; })),
                    Contains("'duty_cycle'"));
  CHECK_THROWS_WITH(SignalGenerator(Waveform::kPulse, with([](auto& o) { o.delay = -0.1; })),
                    Contains("'delay'"));
  CHECK_THROWS_WITH(SignalGenerator(Waveform::kChirp, with([](auto& o) { o.target_time = 0; })),
                    Contains("'target_time'") && Contains("> 0"));
  CHECK_THROWS_WITH(
      SignalGenerator(Waveform::kChirp, with([](auto& o) { o.start_frequency = -2; })),
      Contains("'start_frequency'"));
  CHECK_THROWS_WITH(SignalGenerator(Waveform::kRandom, with([](auto& o) { o.sample_period = 0; })),
                    Contains("'sample_period'"));
  CHECK_THROWS_WITH(SignalGenerator(Waveform::kRandom, with([](auto& o) { o.amplitude = -1; })),
                    Contains("'amplitude'") && Contains("standard deviation"));
  CHECK_THROWS_WITH(
      SignalGenerator(Waveform::kRandom, with([](auto& o) { o.seed = (1ULL << 53) + 2; })),
      Contains("'seed'"));
  CHECK_THROWS_WITH(
      SignalGenerator(Waveform::kStep, with([](auto& o) { o.step_time = std::nan(""); })),
      Contains("'step_time'"));
  // The unused options of a waveform are not checked: a sine has no duty cycle.
  CHECK_NOTHROW(SignalGenerator(Waveform::kSine, with([](auto& o) { o.duty_cycle = 0; })));
  // The parameter ranges hold per run as well.
  SignalGenerator noise(Waveform::kRandom);
  auto ctx = noise.CreateDefaultContext();
  CHECK_THROWS_WITH(ctx->SetNumericParameter(noise.GetParameterIndex("sample_period"), 0.0),
                    Contains("sample_period"));
}

TEST_CASE("an integrated sine matches its closed-form integral") {
  // x(T) = offset T + A (1 - cos(2 pi f T)) / (2 pi f): checks that the integrator may evaluate
  // the source wherever it likes.
  const double amplitude = 3.0, frequency = 1.7, offset = 0.25, horizon = 2.3;
  DiagramBuilder builder;
  SignalGeneratorOptions o;
  o.amplitude = amplitude;
  o.frequency = frequency;
  o.offset = offset;
  auto* source = builder.AddNamedSystem<SignalGenerator>("source", Waveform::kSine, o);
  auto* integrator = builder.AddNamedSystem<Integrator>("integrator", 1);
  builder.Connect(*source, *integrator);
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*diagram, nullptr, config);
  sim.AdvanceTo(horizon);
  const double w = 2 * kPi * frequency;
  const double expected = offset * horizon + amplitude * (1 - std::cos(w * horizon)) / w;
  const double x = sim.get_context().GetSubsystemContext(*integrator).get_continuous_state()[0];
  CHECK(x == Approx(expected).epsilon(1e-7));
}

TEST_CASE("the smooth ramp moves along a half cosine, holds at both ends, and its rates are exact") {
  SmoothRampOptions o;
  o.start = 0.05;
  o.end = 0.02;
  o.start_time = 1.0;
  o.duration = 2.0;
  const SmoothRamp ramp(o, "m");
  auto context = ramp.CreateDefaultContext();
  auto at = [&](double t, const char* port) {
    context->SetTime(t);
    return ramp.get_output_port(port).Eval(*context)[0];
  };
  CHECK(at(0.5, "y") == 0.05);
  CHECK(at(0.5, "y_dot") == 0.0);
  CHECK(at(2.0, "y") == Approx(0.035));  // halfway in time: halfway in value
  CHECK(at(3.5, "y") == 0.02);
  CHECK(at(3.5, "y_ddot") == 0.0);
  // Peak speed (end - start) pi / (2 T) at mid-ramp, by hand.
  CHECK(at(2.0, "y_dot") == Approx(-0.03 * M_PI / 4));
  // Central differences of y and y_dot inside the ramp.
  const double h = 1e-5;
  for (double t : {1.3, 2.2, 2.9}) {
    CHECK(at(t, "y_dot") == Approx((at(t + h, "y") - at(t - h, "y")) / (2 * h)).epsilon(1e-6));
    CHECK(at(t, "y_ddot") ==
          Approx((at(t + h, "y_dot") - at(t - h, "y_dot")) / (2 * h)).epsilon(1e-5));
  }
  CHECK_THROWS_WITH(SmoothRamp(SmoothRampOptions{0, 1, 0, 0}), Catch::Contains("duration"));
}
