// BulbTurnSupervisor (paper 002's Algorithm 1) against a hand-worked schedule: with fixed contact
// points (0, 0, 0), (0, 1, 0), (2, 0, 0) the virtual frame is diag(1, -1, -1) at (2/3, 1/3, 0)
// (eq 7-8), so r_y = -y; each turn lasts 3 s after a 0.6 s reach, and 0.4 s of opening and
// 0.4 s of return follow: turn k runs from 0.6 + 4.4 k to 3.6 + 4.4 k s.
#include "blocks/control/bulb_turn_supervisor.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/continuous/integrator.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/smooth_ramp.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;

namespace {

constexpr double kDeg = M_PI / 180;

struct SupervisorRun {
  std::unique_ptr<Diagram> diagram;
  // A slip starts at `slip_time` and lasts (kInfinity: none).
  SupervisorRun(double slip_time, int max_turns) {
    DiagramBuilder b;
    BulbTurnSupervisorOptions o;
    o.grasp_pose = Vector::Constant(2, 0.5);
    o.open_pose = Vector::Constant(2, 0.1);
    o.max_turns = max_turns;
    auto* supervisor = b.AddNamedSystem<BulbTurnSupervisor>("supervisor", o);
    const Eigen::Vector3d points[3] = {{0, 0, 0}, {0, 1, 0}, {2, 0, 0}};
    for (int i = 0; i < 3; ++i) {
      auto* p = b.AddNamedSystem<Constant>("p" + std::to_string(i + 1), Vector(points[i]), "m");
      b.Connect(*p, "y", *supervisor, "point_" + std::to_string(i + 1));
    }
    // The detector's 0/1 rises as a function of the state, inside an integrator step: here a
    // steep ramp through 1/2 at slip_time.
    SmoothRampOptions so;
    so.start_time = (std::isfinite(slip_time) ? slip_time : 1e9) - 0.1;
    so.duration = 0.2;
    auto* slip = b.AddNamedSystem<SmoothRamp>("slip", so);
    b.Connect(*slip, "y", *supervisor, "any_slip");
    auto* impedance = b.AddNamedSystem<Constant>("impedance", Vector::Constant(2, 7.0), "N*m");
    auto* position = b.AddNamedSystem<Constant>("position", Vector::Constant(2, -3.0), "N*m");
    b.Connect(*impedance, "y", *supervisor, "impedance_torque");
    b.Connect(*position, "y", *supervisor, "position_torque");
    auto* q = b.AddNamedSystem<Constant>("q", Vector::Constant(2, 0.7), "rad");
    b.Connect(*q, "y", *supervisor, "q");
    for (const char* port : {"torque", "joint_reference", "x_r", "xd_r", "stiffness",
                             "grasp_stiffness", "grasp_distance", "progress"})
      b.ExportOutput(supervisor->get_output_port(port), port);
    // A clock: the integrator locates the witnesses, so the diagram needs a continuous state,
    // as the hand's plant gives it.
    auto* one = b.AddNamedSystem<Constant>("one", 1.0);
    auto* clock = b.AddNamedSystem<Integrator>("clock", 1);
    b.Connect(*one, *clock);
    diagram = b.Build("supervisor_run");
  }
  Vector Out(const Simulator& sim, const char* port) const {
    return diagram->get_output_port(port).Eval(sim.get_context());
  }
};

}  // namespace

TEST_CASE("the bulb supervisor reaches, turns about the virtual frame's y axis and opens") {
  SupervisorRun run(kInfinity, 20);
  Simulator sim(*run.diagram);
  CHECK(run.Out(sim, "joint_reference").isApprox(Vector::Constant(2, 0.5)));
  sim.AdvanceTo(0.3);  // reaching: position control to the grasp pose
  CHECK(run.Out(sim, "progress")[0] == 0);
  CHECK(run.Out(sim, "torque").isApprox(Vector::Constant(2, -3.0)));
  CHECK(run.Out(sim, "joint_reference").isApprox(Vector::Constant(2, 0.5)));
  sim.AdvanceTo(2.1);  // half-way through the first turn: 30 degrees about r_y = -y
  CHECK(run.Out(sim, "progress")[0] == 1);
  CHECK(run.Out(sim, "torque").isApprox(Vector::Constant(2, 7.0)));
  const Vector x_r = run.Out(sim, "x_r");
  CHECK((x_r.head<3>() - Eigen::Vector3d(2.0 / 3, 1.0 / 3, 0)).norm() < 1e-12);
  // R_0 = diag(1, -1, -1) turned by 30 degrees about -y: x -> (cos 30, 0, sin 30), y -> -y,
  // -z -> (sin 30, 0, -cos 30).
  CHECK((x_r.segment<3>(3) - Eigen::Vector3d(std::cos(30 * kDeg), 0, std::sin(30 * kDeg))).norm() <
        1e-9);
  CHECK((x_r.segment<3>(6) - Eigen::Vector3d(0, -1, 0)).norm() < 1e-9);
  CHECK((x_r.segment<3>(9) - Eigen::Vector3d(std::sin(30 * kDeg), 0, -std::cos(30 * kDeg))).norm() <
        1e-9);
  // 60 degrees in 3 s about -y.
  CHECK((run.Out(sim, "xd_r").tail<3>() - Eigen::Vector3d(0, -60 * kDeg / 3, 0)).norm() < 1e-12);
  // L_i = 0.5 |p_o - p_i|: sqrt(5) / 6, sqrt(8) / 6, sqrt(17) / 6.
  const Vector L = run.Out(sim, "grasp_distance");
  CHECK(L[0] == Approx(std::sqrt(5.0) / 6).epsilon(1e-12));
  CHECK(L[1] == Approx(std::sqrt(8.0) / 6).epsilon(1e-12));
  CHECK(L[2] == Approx(std::sqrt(17.0) / 6).epsilon(1e-12));
  // Stage one: k_ry = 1e-3 N*m/deg about the VF's y only, K_gi = 12 N/m.
  const Vector k = run.Out(sim, "stiffness");
  CHECK(k[4] == Approx(1e-3 / kDeg).epsilon(1e-12));
  CHECK(k.norm() == Approx(k[4]));
  CHECK(run.Out(sim, "grasp_stiffness").isApprox(Vector::Constant(3, 12.0)));
  sim.AdvanceTo(3.8);  // opening from where the turn ended (0.7 rad) by 0.1 - 0.5 rad
  CHECK(run.Out(sim, "progress")[0] == 2);
  CHECK(run.Out(sim, "progress")[1] == 1);
  CHECK(run.Out(sim, "joint_reference").isApprox(Vector::Constant(2, 0.3)));
  sim.AdvanceTo(4.2);  // returning to the open pose from 4.0 s
  CHECK(run.Out(sim, "progress")[0] == 4);
  CHECK(run.Out(sim, "joint_reference").isApprox(Vector::Constant(2, 0.1)));
  sim.AdvanceTo(4.7);  // reaching again from 4.4 s
  CHECK(run.Out(sim, "progress")[0] == 0);
  sim.AdvanceTo(5.1);  // the second turn from 5.0 s, its reference starting from R_0 again
  CHECK(run.Out(sim, "progress")[0] == 1);
  CHECK((run.Out(sim, "x_r").segment<3>(3) -
         Eigen::Vector3d(std::cos(2 * kDeg), 0, std::sin(2 * kDeg)))
            .norm() < 1e-9);
}

TEST_CASE("the bulb supervisor's slip ends stage one and four stiffer turns follow") {
  // The slip at 10 s falls in the third turn (9.4-12.4 s): two turns before it. Then turns 4-7
  // with i = 1..4: k_ry = (1 + 0.75 i) 1e-3 N*m/deg, K_gi = 12 + 2.5 i N/m; done at 30 s.
  SupervisorRun run(10.0, 20);
  Simulator sim(*run.diagram);
  sim.AdvanceTo(11);
  CHECK(run.Out(sim, "progress")[3] == 2);
  CHECK(run.Out(sim, "progress")[4] == 1);
  CHECK(run.Out(sim, "progress")[2] == 0);
  for (int i = 1; i <= 4; ++i) {
    sim.AdvanceTo(13.8 + 4.4 * (i - 1) + 1.5);
    INFO("stage-two turn " << i);
    CHECK(run.Out(sim, "progress")[0] == 1);
    CHECK(run.Out(sim, "progress")[2] == i);
    CHECK(run.Out(sim, "stiffness")[4] == Approx((1 + 0.75 * i) * 1e-3 / kDeg).epsilon(1e-12));
    CHECK(run.Out(sim, "grasp_stiffness")[0] == Approx(12 + 2.5 * i).epsilon(1e-12));
  }
  sim.AdvanceTo(30.1);
  const Vector progress = run.Out(sim, "progress");
  CHECK(progress[0] == 3);
  CHECK(progress[1] == 7);
  CHECK(run.Out(sim, "joint_reference").isApprox(Vector::Constant(2, 0.3)));
  CHECK(run.Out(sim, "torque").isApprox(Vector::Constant(2, -3.0)));
}

TEST_CASE("without a slip the bulb supervisor stops after max_turns") {
  SupervisorRun run(kInfinity, 3);
  Simulator sim(*run.diagram);
  sim.AdvanceTo(12.3);
  CHECK(run.Out(sim, "progress")[0] == 1);
  sim.AdvanceTo(12.5);  // the third turn ended at 12.4 s
  const Vector progress = run.Out(sim, "progress");
  CHECK(progress[0] == 3);
  CHECK(progress[1] == 3);
  CHECK(progress[3] == -1);
}
