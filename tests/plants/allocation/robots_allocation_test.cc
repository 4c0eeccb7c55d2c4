// No heap allocation in the URDF robots' loops once they run (the LWR held by gravity
// compensation and pushed at its flange; the Allegro hand on the LWR with every fingertip
// exported; the Allegro hand with a floating base; the Allegro grasp with fingertip contacts and the free sphere; paper 004's teaching
// loop), counted with a replaced global operator new: its own executable, and not under the
// sanitizers, whose allocator the replacement would fight.
#include <catch2/catch.hpp>

#include "../../allocation_counter.h"
#include "blocks/sources/constant.h"
#include "diagrams/paper002/allegro_grasp.h"
#include "diagrams/paper004/teaching_fig2.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/robots/gravity_compensation.h"
#include "plants/robots/rigid_body_tree_plant.h"

using handsim_test::g_allocations;
using namespace handsim;

namespace {

long AllocationsWhileRunning(const Diagram& diagram, const std::string& integrator) {
  SimulatorConfig config;
  config.integrator = integrator;
  config.fixed_step = 1e-3;
  Simulator sim(diagram, nullptr, config);
  sim.AdvanceTo(0.01);
  const long before = g_allocations.load();
  sim.AdvanceTo(0.3);
  CHECK(sim.statistics().steps >= 1);
  return g_allocations.load() - before;
}

}  // namespace

TEST_CASE("the URDF robots allocate no heap memory once they run") {
  const auto lwr =
      std::make_shared<const RobotModel>(RobotModel::FromUrdfFile(RobotModelPath("kuka_lwr4.urdf")));
  const auto allegro = std::make_shared<const RobotModel>(
      RobotModel::FromUrdfFile(RobotModelPath("allegro_hand_right.urdf")));
  const auto both = std::make_shared<const RobotModel>(lwr->WithMounted(*allegro, "lwr_flange"));
  for (const std::string integrator : {"rk4", "cvode-bdf"}) {
    INFO(integrator);
    {
      DiagramBuilder b;
      RigidBodyTreeOptions o;
      o.frames = {"lwr_flange", "lwr_link_4"};
      o.wrench_frames = {"lwr_flange"};
      o.q0 = Vector::Constant(7, 0.3);
      auto* plant = b.AddNamedSystem<RigidBodyTreePlant>("lwr", lwr, o);
      auto* comp = b.AddNamedSystem<GravityCompensation>("gravity_compensation", lwr);
      Vector push = Vector::Zero(6);
      push[1] = 5.0;
      auto* wrench = b.AddNamedSystem<Constant>("push", push, "N");
      b.Connect(*plant, "q", *comp, "q");
      b.Connect(*comp, "torque", *plant, "torque");
      b.Connect(*wrench, "y", *plant, "wrench_lwr_flange");
      const auto d = b.Build("lwr_hold");
      CHECK(AllocationsWhileRunning(*d, integrator) == 0);
    }
    {
      DiagramBuilder b;
      RigidBodyTreeOptions o;
      o.frames = {"index_tip", "middle_tip", "ring_tip", "thumb_tip"};
      o.q0 = Vector::Constant(23, 0.3);
      auto* plant = b.AddNamedSystem<RigidBodyTreePlant>("arm_hand", both, o);
      auto* comp = b.AddNamedSystem<GravityCompensation>("gravity_compensation", both);
      b.Connect(*plant, "q", *comp, "q");
      b.Connect(*comp, "torque", *plant, "torque");
      const auto d = b.Build("arm_hand_hold");
      CHECK(AllocationsWhileRunning(*d, integrator) == 0);
    }
    {
      // The Allegro hand floating free under gravity, pushed lightly at a fingertip (so lightly
      // that no finger reaches the stiff springs at its joint limits within the run).
      DiagramBuilder b;
      RigidBodyTreeOptions o;
      o.floating_base = true;
      o.frames = {"index_tip", "thumb_tip"};
      o.wrench_frames = {"index_tip"};
      o.q0 = Vector::Constant(16, 0.3);
      o.base_twist0 = Vector::Constant(6, 0.2);
      auto* plant = b.AddNamedSystem<RigidBodyTreePlant>("hand", allegro, o);
      auto* torque = b.AddNamedSystem<Constant>("torque", Vector::Zero(16), "N*m");
      Vector push = Vector::Zero(6);
      push[1] = 0.001;
      auto* wrench = b.AddNamedSystem<Constant>("push", push, "N");
      b.Connect(*torque, "y", *plant, "torque");
      b.Connect(*wrench, "y", *plant, "wrench_index_tip");
      const auto d = b.Build("floating_hand");
      CHECK(AllocationsWhileRunning(*d, integrator) == 0);
    }
  }
}

TEST_CASE("the Allegro grasp (contacts, free object) allocates no heap memory once it runs") {
  const auto d = BuildAllegroGrasp();
  SimulatorConfig config;
  config.rtol = 1e-4;
  config.atol = 1e-6;
  Simulator sim(*d, nullptr, config);
  sim.AdvanceTo(0.05);
  const long before = g_allocations.load();
  sim.AdvanceTo(0.3);
  CHECK(g_allocations.load() - before == 0);
}

TEST_CASE("paper 004's teaching loop allocates no heap memory once it runs") {
  // The LWR under eigenbasis impedance, the perturbation interface's filter, window and eq 8-12
  // at 500 Hz, the skin and the teacher (teaching_fig2_pressure).
  TeachingFig2Options o;
  o.pressure = true;
  const auto d = BuildTeachingFig2(o);
  CHECK(AllocationsWhileRunning(*d, "rk4") == 0);
}
