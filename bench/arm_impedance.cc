// Benchmark: the KUKA LWR 4 (URDF, 7 joints) holding its flange pose under Cartesian impedance
// sampled at 1 kHz with gravity compensation, pushed by 20 N at the flange -- the registered
// lwr_impedance diagram -- for 60 s with rk4 at 1 ms (four plant evaluations and one gravity
// compensation per millisecond). Measures simulated time over wall time: the last line is
// realtime_factor=<simulated s / wall s> (issue 14: target >= 200, goal >= 1000). Also prints
// the share of the run spent in the robot model's kinematics and dynamics (the KDL-algebra
// code), timed by running the same number of model evaluations alone.
#include <chrono>
#include <cstdlib>
#include <cstdio>

#include "diagrams/paper004/lwr_impedance.h"
#include "framework/simulator.h"
#include "plants/robots/robot_model.h"

int main(int argc, char** argv) {
  using namespace handsim;
  using Clock = std::chrono::steady_clock;
  // An optional argument shortens the run (for callgrind: instruction counts are the steadier
  // measure on a shared machine).
  const double t_final = argc > 1 ? std::atof(argv[1]) : 60.0;
  auto diagram = BuildLwrImpedance();
  SimulatorConfig config;
  config.integrator = "rk4";
  config.fixed_step = 1e-3;
  Simulator sim(*diagram, nullptr, config);
  const auto start = Clock::now();
  sim.AdvanceTo(t_final);
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const SimulatorStatistics& s = sim.statistics();
  std::printf("%.1f s simulated in %.3f s wall, %ld steps, %ld RHS evaluations, %ld discrete updates\n",
              t_final, wall, s.steps, s.rhs_evaluations, s.discrete_updates);

  // The model's share: as many full evaluations (FK, Jacobian, M, C qd, g) as the plant made,
  // and as many gravity-only inverse dynamics as the compensator made, timed on their own.
  const RobotModel lwr = RobotModel::FromUrdfFile(RobotModelPath("kuka_lwr4.urdf"));
  RobotEvaluation e = lwr.MakeEvaluation({lwr.FrameIndex("lwr_flange")});
  Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Constant(0.3), qd, tau;
  qd.setConstant(0.1);
  const Eigen::Matrix<double, 7, 1> zero = Eigen::Matrix<double, 7, 1>::Zero();
  const Eigen::Vector3d g(0, 0, -9.81);
  const auto model_start = Clock::now();
  double sink = 0;
  for (long i = 0; i < s.rhs_evaluations; ++i) {
    q[0] = 1e-9 * static_cast<double>(i);
    lwr.Evaluate(q.data(), qd.data(), g, true, &e);
    sink += e.mass(0, 0);
  }
  for (long i = 0; i < s.discrete_updates; ++i) {
    lwr.InverseDynamics(q.data(), zero.data(), zero.data(), g, &e, tau.data());
    sink += tau[1];
  }
  const double model_wall = std::chrono::duration<double>(Clock::now() - model_start).count();
  std::printf("robot model (KDL spatial algebra): %.3f s of %.3f s wall (%.0f %%), %.2f us per "
              "full evaluation (checksum %.3g)\n",
              model_wall, wall, 100 * model_wall / wall,
              1e6 * model_wall / static_cast<double>(s.rhs_evaluations + s.discrete_updates), sink);
  std::printf("realtime_factor=%.1f\n", t_final / wall);
  return 0;
}
