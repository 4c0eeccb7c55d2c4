// paper 002's hand: three Allegro fingers (URDF) holding a free sphere by fingertip impedance
// (diagrams/paper002/allegro_grasp), against statics: once settled the sphere barely moves (it
// creeps and rolls slowly: point contacts resist no twist) and the three contact forces carry its
// weight.
#include <catch2/catch.hpp>
#include <cmath>

#include "diagrams/paper002/allegro_grasp.h"
#include "framework/simulator.h"

using namespace handsim;

TEST_CASE("three Allegro fingertips hold a free sphere against gravity") {
  AllegroGraspOptions o;
  auto diagram = BuildAllegroGrasp(o);
  SimulatorConfig config;
  config.rtol = 1e-4;
  config.atol = 1e-6;
  Simulator sim(*diagram, nullptr, config);
  sim.AdvanceTo(3.0);
  const Vector p3 = diagram->get_output_port("object_pose").Eval(sim.get_context()).head(3);
  sim.AdvanceTo(4.0);
  const Context& c = sim.get_context();
  const Vector p4 = diagram->get_output_port("object_pose").Eval(c).head(3);
  // Quasi-static: it moves less than 5 mm in the last second, and its weight is carried.
  CHECK((p4 - p3).norm() < 5e-3);
  const Vector w = diagram->get_output_port("object_contact_wrench").Eval(c);
  INFO("contact force on the sphere " << w.head(3).transpose() << " N");
  CHECK(w[2] == Approx(o.object_mass * 9.81).epsilon(0.05));
  CHECK(w.head(2).norm() < 0.05 * o.object_mass * 9.81);
  // Every fingertip presses; the normal forces are of the order of K times the distance pulled.
  double total = 0;
  for (const char* tip : {"thumb_tip", "index_tip", "middle_tip"}) {
    const double fn = diagram->get_output_port(std::string("normal_force_") + tip).Eval(c)[0];
    INFO(tip << " normal force " << fn << " N");
    CHECK(fn > 0.5);
    total += fn;
  }
  // The grasp squeezes: the normal forces exceed the weight they hold by friction.
  CHECK(total > 5 * o.object_mass * 9.81);
}
