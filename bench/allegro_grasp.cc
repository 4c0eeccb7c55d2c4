// Benchmark: paper 002's hand -- three Allegro fingers (URDF; thumb, index, middle) holding a
// free 50 g sphere by continuous fingertip impedance, six contact spheres (tips and distal
// phalanges) through plants/bullet (GJK/EPA) -- the registered allegro_grasp diagram, for 10 s with its registered
// integrator (cvode-bdf, rtol 1e-4, atol 1e-6: the contacts are stiff). Optional arguments:
// duration [s], rtol, atol. Measures simulated time over wall time: the
// last line is realtime_factor=<simulated s / wall s> (issue 14: target >= 20, goal >= 100).
// It also prints how far the sphere moved and the fingertips' normal forces, to show it is held.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "diagrams/paper002/allegro_grasp.h"
#include "framework/simulator.h"

int main(int argc, char** argv) {
  using namespace handsim;
  const double t_final = argc > 1 ? std::atof(argv[1]) : 10.0;
  auto diagram = BuildAllegroGrasp();
  SimulatorConfig config;  // cvode-bdf with the registered tolerances
  config.rtol = 1e-4;
  config.atol = 1e-6;
  if (argc > 2) config.rtol = std::atof(argv[2]);
  if (argc > 3) config.atol = std::atof(argv[3]);
  Simulator sim(*diagram, nullptr, config);
  const auto& pose = diagram->get_output_port("object_pose");
  const Vector p0 = pose.Eval(sim.get_context()).head(3);
  const auto start = std::chrono::steady_clock::now();
  sim.AdvanceTo(t_final);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Vector p1 = pose.Eval(sim.get_context()).head(3);
  std::printf("%.1f s simulated in %.3f s wall, %ld steps, %ld RHS evaluations (%ld for "
              "Jacobians)\n",
              t_final, wall, sim.statistics().steps, sim.statistics().rhs_evaluations,
              sim.statistics().jacobian_rhs_evaluations);
  std::printf("sphere moved %.2f mm; normal forces", 1e3 * (p1 - p0).norm());
  for (const char* tip : {"thumb_tip", "index_tip", "middle_tip", "thumb_link_3", "index_link_3",
                          "middle_link_3"})
    std::printf(" %s %.3f N", tip,
                diagram->get_output_port(std::string("normal_force_") + tip)
                    .Eval(sim.get_context())[0]);
  std::printf("\nrealtime_factor=%.2f\n", t_final / wall);
  return 0;
}
