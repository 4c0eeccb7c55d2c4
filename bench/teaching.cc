// Benchmark: paper 004's pouring task's autonomous run (the registered diagram "pouring"): the
// 7-joint WAM with the bottle under Cartesian impedance sampled at 500 Hz, K_P from the
// limited-generalisation GMR (eq 24-26) and the set point from the SEDS reach with the slerped
// orientation (eq 13-14) at every 2 ms sample, rk4 at 2 ms, gravity compensation. It measures
// simulated time over wall time of the run alone: the learning (the demonstrations' SEDS fit, the
// default-stiffness run, three teaching runs and EM), done once before, is timed and printed
// separately. The 10 s run is repeated from the start (a fresh Context each time) until 50 s
// have been simulated. Last line: realtime_factor=<simulated s / wall s> (issue 16: target >= 100).
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "diagrams/paper004/pouring.h"
#include "framework/simulator.h"

int main(int argc, char** argv) {
  using namespace handsim;
  using Clock = std::chrono::steady_clock;
  // An optional argument sets the number of repetitions (for callgrind).
  const int repetitions = argc > 1 ? std::atoi(argv[1]) : 5;
  const auto learn_start = Clock::now();
  auto diagram = BuildPouring(PouringVariant::kNominal);  // learns everything once
  const double learn = std::chrono::duration<double>(Clock::now() - learn_start).count();
  SimulatorConfig config;
  config.integrator = "rk4";
  config.fixed_step = 0.002;
  double wall = 0;
  long steps = 0;
  const OutputPort& mouth = diagram->get_output_port("mouth_position");
  double end_distance = 0;
  for (int k = 0; k < repetitions; ++k) {
    Simulator sim(*diagram, nullptr, config);
    const auto start = Clock::now();
    sim.AdvanceTo(kPouringDuration);
    wall += std::chrono::duration<double>(Clock::now() - start).count();
    steps += sim.statistics().steps;
    const ConstVectorView p = mouth.Eval(sim.get_context());
    end_distance = (Eigen::Vector3d(p[0], p[1], p[2]) - ThePouringTask().pouring_point).norm();
  }
  const double simulated = repetitions * kPouringDuration;
  std::printf("learning (SEDS, default stiffness, three teaching runs, EM): %.3f s wall\n", learn);
  std::printf(
      "pouring: %.1f s simulated in %.3f s wall, %ld steps; mouth %.2g m from x* at the end\n",
      simulated, wall, steps, end_distance);
  std::printf("realtime_factor=%.1f\n", simulated / wall);
  return 0;
}
