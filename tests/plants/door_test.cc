// Paper 001's door plants against independent truths: the magnet holds the door until the pull
// exceeds F_door and the leaf then accelerates as Newton says (by hand); a finger pressed on the
// bar settles where its deflection is K_Cart^-1 F (eq 5, computed by stiffness::EndpointStiffness
// in 3-D); a hooked finger slips off where the quasi-static energy minimum over the bar's
// surface, tracked by a dense search, says it must; the try monitor's verdicts on hand-timed
// crossings.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>

#include "blocks/continuous/integrator.h"
#include "blocks/math/mux.h"
#include "blocks/sources/constant.h"
#include "blocks/stiffness/task_stiffness.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/door/door_try_monitor.h"
#include "plants/door/handle_grasp.h"
#include "plants/door/hinged_magnetic_door.h"

using namespace handsim;

namespace {

double DoorAfter(double force, double t, const HingedMagneticDoorOptions& o) {
  HingedMagneticDoor door(o);
  auto context = door.CreateDefaultContext();
  context->FixInputPort(0, Vector::Constant(1, force));
  Simulator sim(door, std::move(context));
  sim.Initialize();
  // Start at rest under the applied force (the hand's pull grows slowly in a try): pressed into
  // the frame by what the magnet holds beyond it, or just touching.
  sim.get_mutable_context().get_mutable_continuous_state()[0] =
      -std::max(o.holding_force - force, 0.0) / o.frame_stiffness;
  sim.AdvanceTo(t);
  return sim.get_context().get_continuous_state()[0];
}

// A two-link finger in the (u, w) plane: links 0.055 and 0.045 m from a base at the origin,
// q = (0.3, 0.6) measured from +w towards +u (the URDF's flexion).
Eigen::Matrix2d FingerJacobian() {
  const double q0 = 0.3, q1 = 0.6, l0 = 0.055, l1 = 0.045;
  Eigen::Matrix2d j;
  j << l0 * std::cos(q0) + l1 * std::cos(q0 + q1), l1 * std::cos(q0 + q1),
      -l0 * std::sin(q0) - l1 * std::sin(q0 + q1), -l1 * std::sin(q0 + q1);
  return j;
}

HandleGraspOptions OneFinger(bool hooked, double contact_angle) {
  HandleGraspOptions o;
  o.num_joints = 2;
  o.bar_centre = {0.03, 0.15};
  HandleGraspFinger f;
  f.name = hooked ? "index" : "thumb";
  f.jacobian = FingerJacobian();
  f.joints = {0, 1};
  const double reach = o.bar_radius + o.tip_radius;
  f.tip = o.bar_centre + reach * Eigen::Vector2d(std::cos(contact_angle), std::sin(contact_angle));
  f.hooked = hooked;
  o.fingers = {f};
  return o;
}

// One finger on a fixed bar (the door shut) with joint stiffnesses k_q, simulated.
struct OneFingerRun {
  HandleGrasp grasp;
  Simulator sim;
  OneFingerRun(const HandleGraspOptions& o, const Vector& k_q)
      : grasp(o), sim(grasp, Fixed(grasp, k_q)) {}
  static std::unique_ptr<Context> Fixed(const HandleGrasp& grasp, const Vector& k_q) {
    auto context = grasp.CreateDefaultContext();
    context->FixInputPort(0, k_q);
    context->FixInputPort(1, Vector::Zero(2));
    return context;
  }
};

}  // namespace

TEST_CASE("the magnet holds the door below F_door and lets it swing open above") {
  HingedMagneticDoorOptions o;
  o.holding_force = 11;
  // At rest the magnet presses the leaf into the frame: x = -F_door / k_f (the reset's state).
  {
    HingedMagneticDoor door(o);
    auto context = door.CreateDefaultContext();
    context->FixInputPort(0, Vector::Zero(1));
    Simulator sim(door, std::move(context));
    sim.AdvanceTo(0.5);
    CHECK(sim.get_context().get_continuous_state()[0] ==
          Approx(-11 / o.frame_stiffness).epsilon(1e-3));
  }
  // 2 % below F_door: still shut (the frame's seal gives 2.2e-6 m less compression).
  CHECK(DoorAfter(0.98 * 11, 1.0, o) < 0);
  // 2 % above: open. By hand, once off the frame the leaf (m = I / r^2 = 1.235 kg) is driven by
  // F - F_door / (1 + x/g)^2 >= 0.22 N, so it covers 10 mm in under sqrt(2 * 0.01 m * 1.235 kg /
  // 0.22 N) = 0.34 s, and the magnet's pull fades within the first millimetres.
  const double x = DoorAfter(1.02 * 11, 0.34, o);
  CHECK(x > 0.01);
  // Far from the magnet the leaf accelerates by F / m less the hinge's damping: between 0.34 and
  // 0.44 s it gains at most (F / m) * 0.1 s in speed.
  const double x2 = DoorAfter(1.02 * 11, 0.44, o);
  const double m = o.inertia / (o.handle_radius * o.handle_radius);
  CHECK(x2 > x);
  CHECK(x2 - x < 0.1 * (std::sqrt(2 * x * 1.02 * 11 / m) + 1.02 * 11 / m * 0.1) + 1e-3);
}

TEST_CASE("a finger pressed on the bar deflects by K_Cart^-1 F (eq 5)") {
  HandleGraspOptions o = OneFinger(false, 0.4);
  o.settle_time = 50;  // the palm stays put
  o.try_duration = 60;
  o.preload = 0.004;
  const Vector k_q = (Vector(2) << 0.8, 0.5).finished();
  OneFingerRun run(o, k_q);
  HandleGrasp& grasp = run.grasp;
  Simulator& sim = run.sim;
  sim.AdvanceTo(3.0);
  const ConstVectorView x = sim.get_context().get_continuous_state();
  const Eigen::Vector2d p(x[0], x[1]);
  // The bar's push on the tip, from the pad's penetration (the tip is at rest).
  const Eigen::Vector2d from_axis = p - o.bar_centre;
  const double pen = o.bar_radius + o.tip_radius - from_axis.norm();
  REQUIRE(pen > 0);
  const Eigen::Vector2d f = o.contact_stiffness * pen * from_axis.normalized();
  // Eq 5 in 3-D: the planar finger's (u, w) as (x, z).
  Eigen::MatrixXd j3 = Eigen::MatrixXd::Zero(3, 2);
  j3.row(0) = o.fingers[0].jacobian.row(0);
  j3.row(2) = o.fingers[0].jacobian.row(1);
  const Eigen::Matrix3d k = stiffness::EndpointStiffness(j3, k_q.asDiagonal().toDenseMatrix());
  const Eigen::Matrix2d k2 = (Eigen::Matrix2d() << k(0, 0), k(0, 2), k(2, 0), k(2, 2)).finished();
  const Eigen::Vector2d rest =
      o.fingers[0].tip - o.preload * (o.fingers[0].tip - o.bar_centre).normalized();
  const Eigen::Vector2d deflection = p - rest;
  const Eigen::Vector2d expected = k2.inverse() * f;
  CHECK((deflection - expected).norm() < 1e-3 * expected.norm() + 1e-7);
  CHECK(grasp.FingerStiffness(0, ConstVectorView(k_q.data(), 2)).isApprox(k2, 1e-9));
}

TEST_CASE("a hooked finger slips off the bar where its quasi-static equilibrium leaves it") {
  // The tip on the bar's door side, 0.5 rad above its horizontal diameter; the palm pulls +u.
  const double angle = M_PI - 0.5;
  HandleGraspOptions o = OneFinger(true, angle);
  o.preload = 0.002;
  o.pull_speed = 0.02;  // slow: quasi-static
  o.try_duration = 3.0;
  o.stroke = 0.04;
  const Vector k_q = (Vector(2) << 1.0, 0.6).finished();
  OneFingerRun run(o, k_q);
  HandleGrasp& grasp = run.grasp;
  Simulator& sim = run.sim;
  double t_slip = -1;
  for (double t = 0.001; t < 2.5; t += 0.001) {
    sim.AdvanceTo(t);
    // Slip-off (DoorTryMonitor's rule): the tip's centre passes the bar's equator.
    if (sim.get_context().get_continuous_state()[0] >= o.bar_centre[0]) {
      t_slip = t;
      break;
    }
  }
  REQUIRE(t_slip > 0);
  const double palm_at_slip = grasp.PalmTravel(sim.get_context(), t_slip);

  // The truth: the tip on the circle p(a) = c + R (cos a, sin a) minimises the finger's energy
  // (p - r)^T K (p - r) / 2 with r = r0 + s u; follow the local minimum from the grasp as s grows
  // until it reaches the equator (a = pi / 2) or disappears.
  const Eigen::Matrix2d k = grasp.FingerStiffness(0, ConstVectorView(k_q.data(), 2));
  const double reach = o.bar_radius + o.tip_radius;
  const Eigen::Vector2d r0 =
      o.fingers[0].tip + o.preload * (o.bar_centre - o.fingers[0].tip).normalized();
  auto energy = [&](double a, double s) {
    const Eigen::Vector2d p = o.bar_centre + reach * Eigen::Vector2d(std::cos(a), std::sin(a));
    const Eigen::Vector2d d = p - r0 - Eigen::Vector2d(s, 0);
    return 0.5 * d.dot(k * d);
  };
  double a = angle, s_slip = -1;
  for (double s = 0; s < 0.04 && s_slip < 0; s += 1e-5) {
    // Descend along the circle in steps of 1e-4 rad from the last minimum.
    for (int it = 0; it < 100000; ++it) {
      const double left = energy(a - 1e-4, s), here = energy(a, s), right = energy(a + 1e-4, s);
      if (left < here)
        a -= 1e-4;
      else if (right < here)
        a += 1e-4;
      else
        break;
      if (a <= M_PI / 2) break;
    }
    if (a <= M_PI / 2) s_slip = s;
  }
  REQUIRE(s_slip > 0);
  // The pad's give (about 0.2 mm at these forces) and the tip's lag at 20 mm/s shift it a little
  // (measured: 29.66 mm against 29.74 mm).
  CHECK(palm_at_slip == Approx(s_slip).margin(5e-4));
}

namespace {

// DoorTryMonitor on a handle opening at 10 mm/s from t = 0 and one hooked tip that moves at
// `tip_speed` [m/s] along the pull from 20 mm before the bar's axis; tries of 2 s.
struct MonitorRun {
  std::unique_ptr<Diagram> diagram;
  explicit MonitorRun(double tip_speed) {
    DiagramBuilder b;
    auto* handle_rate = b.AddNamedSystem<Constant>("handle_rate", Vector::Constant(1, 0.01));
    auto* handle = b.AddNamedSystem<Integrator>("handle", 1);
    auto* zero = b.AddNamedSystem<Constant>("zero", Vector::Zero(1));
    auto* both = b.AddNamedSystem<Mux>("both", std::vector<int>{1, 1});
    Vector rate = Vector::Zero(3);
    rate[0] = tip_speed;
    auto* tip_velocity = b.AddNamedSystem<Constant>("tip_velocity", rate);
    Vector start = Vector::Zero(3);
    start[0] = -0.02;
    auto* tip = b.AddNamedSystem<Integrator>("tip", start);
    DoorTryMonitorOptions o;
    o.hooked = {"index"};
    o.bar_x = 0;
    o.try_duration = 2;
    auto* monitor = b.AddNamedSystem<DoorTryMonitor>("monitor", o);
    b.Connect(*handle_rate, *handle);
    b.Connect(handle->get_output_port(0), both->get_input_port(0));
    b.Connect(zero->get_output_port(0), both->get_input_port(1));
    b.Connect(*both, "y", *monitor, "handle");
    b.Connect(*zero, "y", *monitor, "palm");
    b.Connect(*tip_velocity, *tip);
    b.Connect(*tip, "y", *monitor, "index_position");
    b.ExportOutput(monitor->get_output_port("outcome"), "outcome");
    b.ExportOutput(monitor->get_output_port("succeeded"), "succeeded");
    diagram = b.Build("monitor_run");
  }
};

}  // namespace

TEST_CASE("the try monitor: open before a slip succeeds, a slip first fails, both reset per try") {
  // The handle passes open_distance = 10 mm at 1 s. A tip at 10 mm/s reaches the bar's equator
  // at 2 s (after the opening: success); at 40 mm/s at 0.5 s (before it: failure).
  for (const double tip_speed : {0.01, 0.04}) {
    MonitorRun run(tip_speed);
    Simulator sim(*run.diagram);
    sim.AdvanceTo(1.5);
    const Vector outcome = run.diagram->get_output_port(0).Eval(sim.get_context());
    const bool slip_first = tip_speed > 0.02;
    CHECK(outcome[0] == (slip_first ? 0 : 1));                               // opened
    CHECK(outcome[1] == (slip_first ? 1 : 0));                               // slipped
    CHECK(run.diagram->get_output_port(1).Eval(sim.get_context())[0] == 0);  // no try ended yet
    sim.AdvanceTo(2.2);  // the first try has ended: its result is held, the flags start anew
    CHECK(run.diagram->get_output_port(1).Eval(sim.get_context())[0] == (slip_first ? 0 : 1));
    CHECK(run.diagram->get_output_port(0).Eval(sim.get_context()).isZero());
  }
}
