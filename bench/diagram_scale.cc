// bench/diagram_scale: how the cost of building and simulating a diagram grows with its size.
// The same model at 2,000, 20,000 and 200,000 blocks: a ring of n/2 first-order lags, stage i an
// Integrator x_i (named "x<i>") and an unnamed Sum "+-" (DiagramBuilder names it "sum_<k>") with
// dx_i/dt = x_{i-1} - x_i, connected by port name. For each size it times three phases
// separately -- AddSystem + Connect, Build(), and 100 rk4 steps of 1 ms (the context and the
// Simulator's Initialize are made before the clock starts) -- and compares the sizes by the growth
// exponent of each phase, log(t2 / t1) / log(n2 / n1): 1 is linear, 2 quadratic. Per block-step is
// the stepping time over (100 x blocks); flat means the exponent of stepping is 1. Each size
// takes the best of several repetitions (at least 3), with glibc's heap kept between them (no
// mmap, no trim): otherwise a size whose footprint is under the trim threshold (64 MB, 20k
// blocks) is timed in pages it already has while 200k blocks fault all of theirs in again at
// every repetition, and the exponents would measure the VM's page faults. The last line,
// build_exponent, is Build()'s exponent between the two largest sizes (target <= 1.2).
//
// usage: diagram_scale [largest blocks, default 200000]
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "blocks/continuous/integrator.h"
#include "blocks/math/sum.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

namespace {

using namespace handsim;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

struct Times {
  double construct = 1e300, build = 1e300, step = 1e300;
};

constexpr int kSteps = 100;

Times RunOnce(int blocks) {
  const int stages = blocks / 2;
  Times t;
  auto start = Clock::now();
  DiagramBuilder b;
  std::vector<const Integrator*> x(stages);
  std::vector<const Sum*> sums(stages);
  for (int i = 0; i < stages; ++i) {
    x[i] =
        b.AddNamedSystem<Integrator>("x" + std::to_string(i), Vector::Constant(1, 0.1 * (i % 7)));
    sums[i] = b.AddSystem<Sum>("+-");
  }
  for (int i = 0; i < stages; ++i) {
    b.Connect(*x[(i + stages - 1) % stages], "y", *sums[i], "u0");
    b.Connect(*x[i], "y", *sums[i], "u1");
    b.Connect(*sums[i], "y", *x[i], "u");
  }
  t.construct = Seconds(start);

  start = Clock::now();
  std::unique_ptr<Diagram> diagram = b.Build("ring");
  t.build = Seconds(start);

  SimulatorConfig config;
  config.integrator = "rk4";
  config.fixed_step = 1e-3;
  Simulator sim(*diagram, nullptr, config);
  sim.Initialize();
  start = Clock::now();
  sim.AdvanceTo(kSteps * config.fixed_step);
  t.step = Seconds(start);
  if (sim.statistics().steps != kSteps) {
    std::fprintf(stderr, "diagram_scale: %ld steps, not %d\n", sim.statistics().steps, kSteps);
    std::exit(1);
  }
  return t;
}

Times Best(int blocks) {
  // At least 3 at every size: the first run of a size also pays for the pages the heap grows
  // into (costly in a VM); later runs reuse them, as the smaller sizes do.
  const int repeats = blocks <= 2000 ? 7 : 3;
  Times best;
  for (int r = 0; r < repeats; ++r) {
    const Times t = RunOnce(blocks);
    best.construct = std::min(best.construct, t.construct);
    best.build = std::min(best.build, t.build);
    best.step = std::min(best.step, t.step);
  }
  return best;
}

double Exponent(double t1, double t2, int n1, int n2) {
  return std::log(t2 / t1) / std::log(static_cast<double>(n2) / n1);
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
  const int largest = argc > 1 ? std::atoi(argv[1]) : 200000;
  std::vector<int> sizes;
  for (int n : {2000, 20000, 200000})
    if (n <= largest) sizes.push_back(n);
  if (sizes.size() < 2) {
    std::fprintf(stderr, "diagram_scale: the largest size must be >= 20000\n");
    return 2;
  }
  std::vector<Times> times;
  std::printf("%9s %14s %12s %14s %16s\n", "blocks", "add+connect", "Build()", "100 steps",
              "per block-step");
  for (int n : sizes) {
    times.push_back(Best(n));
    const Times& t = times.back();
    std::printf("%9d %12.2f ms %9.2f ms %11.2f ms %13.1f ns\n", n, 1e3 * t.construct, 1e3 * t.build,
                1e3 * t.step, 1e9 * t.step / (kSteps * static_cast<double>(n)));
    std::fflush(stdout);
  }
  double build_exponent = 0;
  for (size_t i = 1; i < sizes.size(); ++i) {
    const Times &a = times[i - 1], &c = times[i];
    const int n1 = sizes[i - 1], n2 = sizes[i];
    build_exponent = Exponent(a.build, c.build, n1, n2);
    std::printf("exponents %d -> %d: construction %.2f, Build() %.2f, stepping %.2f\n", n1, n2,
                Exponent(a.construct, c.construct, n1, n2), build_exponent,
                Exponent(a.step, c.step, n1, n2));
  }
  std::printf("build_exponent=%.2f\n", build_exponent);
  return 0;
}
