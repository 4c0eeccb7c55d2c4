// Benchmark: the KUKA LWR 4 (URDF, 7 joints) holding its flange pose under Cartesian impedance
// sampled at 1 kHz with gravity compensation, pushed by 20 N at the flange -- the registered
// lwr_impedance diagram -- for 60 s at 1 ms steps. Measures simulated time over wall time: the
// last line is realtime_factor=<simulated s / wall s> (issue 14: target >= 200, goal >= 1000)
// with rk2 (Heun: two plant evaluations per millisecond; the controller holds its
// torque between samples, so the plant between two samples is the free arm, which a second-order
// method follows well). The same run with rk4 (four evaluations) is timed too, and the largest
// distance between the two flange paths is printed: the price of the cheaper method, against the
// 20 N / K displacement the loop is about (rk4 at 1 ms is within 1e-11 m of an adaptive run at
// rtol 1e-11). Also prints the share of the rk4 run spent in the robot model's kinematics and
// dynamics, timed by running the same number of model evaluations alone.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "diagrams/paper004/lwr_impedance.h"
#include "framework/simulator.h"
#include "plants/robots/robot_model.h"

namespace {

using namespace handsim;
using Clock = std::chrono::steady_clock;

struct ArmRun {
  double wall = 0;
  SimulatorStatistics statistics;
  std::vector<Eigen::Vector3d> flange;  ///< every 10 ms
};

ArmRun RunArm(const std::string& integrator, double t_final) {
  auto diagram = BuildLwrImpedance();
  SimulatorConfig config;
  config.integrator = integrator;
  config.fixed_step = 1e-3;
  Simulator sim(*diagram, nullptr, config);
  const OutputPort& flange = diagram->get_output_port("flange_position");
  ArmRun run;
  const auto start = Clock::now();
  const int samples = static_cast<int>(t_final / 0.01 + 0.5);
  for (int k = 1; k <= samples; ++k) {
    sim.AdvanceTo(0.01 * k);
    const ConstVectorView p = flange.Eval(sim.get_context());
    run.flange.emplace_back(p[0], p[1], p[2]);
  }
  run.wall = std::chrono::duration<double>(Clock::now() - start).count();
  run.statistics = sim.statistics();
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  // An optional argument shortens the run (for callgrind: instruction counts are the steadier
  // measure on a shared machine).
  const double t_final = argc > 1 ? std::atof(argv[1]) : 60.0;
  const ArmRun rk4 = RunArm("rk4", t_final);
  const ArmRun rk2 = RunArm("rk2", t_final);
  double gap = 0;
  for (std::size_t k = 0; k < rk4.flange.size(); ++k)
    gap = std::max(gap, (rk4.flange[k] - rk2.flange[k]).norm());
  for (const auto* r : {&rk4, &rk2}) {
    const SimulatorStatistics& s = r->statistics;
    std::printf(
        "%s: %.1f s simulated in %.3f s wall (realtime factor %.1f), %ld steps, %ld RHS "
        "evaluations, %ld discrete updates\n",
        r == &rk4 ? "rk4" : "rk2", t_final, r->wall, t_final / r->wall, s.steps, s.rhs_evaluations,
        s.discrete_updates);
  }
  std::printf("largest distance between the rk2 and rk4 flange paths: %.2g m (every 10 ms)\n", gap);
  const SimulatorStatistics& s = rk4.statistics;
  const double wall = rk4.wall;

  // The model's share: as many full evaluations (FK, Jacobian, M, C qd, g) as the plant made,
  // and as many gravity torques as the compensator made, timed on their own.
  const RobotModel lwr = RobotModel::FromUrdfFile(RobotModelPath("kuka_lwr4.urdf"));
  RobotEvaluation e = lwr.MakeEvaluation({lwr.FrameIndex("lwr_flange")});
  Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Constant(0.3), qd, tau;
  qd.setConstant(0.1);
  const Eigen::Vector3d g(0, 0, -9.81);
  const auto model_start = Clock::now();
  double sink = 0;
  for (long i = 0; i < s.rhs_evaluations; ++i) {
    q[0] = 1e-9 * static_cast<double>(i);
    lwr.Evaluate(q.data(), qd.data(), g, true, &e);
    sink += e.mass(0, 0);
  }
  for (long i = 0; i < s.discrete_updates; ++i) {
    lwr.GravityTorque(q.data(), g, &e, tau.data());
    sink += tau[1];
  }
  const double model_wall = std::chrono::duration<double>(Clock::now() - model_start).count();
  std::printf(
      "rk4's robot model (kinematics and dynamics): %.3f s of %.3f s wall (%.0f %%), %.2f us per "
      "full evaluation (checksum %.3g)\n",
      model_wall, wall, 100 * model_wall / wall,
      1e6 * model_wall / static_cast<double>(s.rhs_evaluations + s.discrete_updates), sink);
  std::printf("realtime_factor=%.1f\n", t_final / rk2.wall);
  return 0;
}
