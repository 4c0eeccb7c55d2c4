// BerulFinger simulated: energy conservation, a pendulum's closed-form period, settling under
// gravity, stiction holding a small torque, and the outputs against hand computation.
#include "plants/berul/berul_finger.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "framework/simulator.h"

using namespace handsim;
using std::numbers::pi;

namespace {

SimulatorConfig Tight() {
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  return config;
}

BerulFingerParameters Frictionless(BerulFingerParameters p) {
  p.viscous = Vector();
  p.coulomb = Vector();
  p.stiction = Vector();
  return p;
}

double Energy(const BerulFinger& finger, const Context& context) {
  const berul::PlanarChain chain = finger.GetChain(context);
  const berul::JointVector q = finger.GetLinkAngles(context);
  const berul::JointVector qd =
      finger.GetCoupling(context) * context.get_continuous_state().tail(finger.num_dofs());
  return berul::KineticEnergy(chain, q, qd) + berul::PotentialEnergy(chain, q);
}

}  // namespace

TEST_CASE("the factory fingers have the documented shape and ports") {
  const BerulFinger index(IndexFingerParameters());
  CHECK(index.num_links() == 2);
  CHECK(index.num_dofs() == 2);
  const BerulFinger ring(RingFingerParameters());
  CHECK(ring.num_links() == 3);
  CHECK(ring.num_dofs() == 1);
  CHECK(ring.get_input_port(0).size() == 1);
  CHECK(ring.get_output_port("link_angles").size() == 3);
  CHECK(ring.get_output_port("r").size() == 1);
}

TEST_CASE("outputs: link angles, fingertip and r of the ring finger match hand computation") {
  BerulFingerParameters p = RingFingerParameters();
  p.theta0 = Vector::Constant(1, 0.5);
  p.theta_dot0 = Vector::Constant(1, -0.2);
  const BerulFinger ring(p);
  const auto context = ring.CreateDefaultContext();
  const double a1 = 0.5, a2 = a1 + 1.1 * 0.5, a3 = a2 + 0.8 * 0.5;  // absolute link angles
  const double x = 0.045 * std::cos(a1) + 0.030 * std::cos(a2) + 0.022 * std::cos(a3);
  const double y = 0.045 * std::sin(a1) + 0.030 * std::sin(a2) + 0.022 * std::sin(a3);
  CHECK(ring.get_output_port("q").Eval(*context)[0] == 0.5);
  CHECK(ring.get_output_port("qd").Eval(*context)[0] == -0.2);
  CHECK(ring.get_output_port("link_angles").Eval(*context)[2] == Approx(0.8 * 0.5));
  CHECK(ring.get_output_port("fingertip").Eval(*context)[0] == Approx(x));
  CHECK(ring.get_output_port("fingertip").Eval(*context)[1] == Approx(y));
  CHECK(ring.get_output_port("r").Eval(*context)[0] == Approx(std::hypot(x - 0.04, y - 0.035)));
}

TEST_CASE("an unforced frictionless finger conserves kinetic plus potential energy") {
  for (BerulFingerParameters p : {IndexFingerParameters(), RingFingerParameters()}) {
    p = Frictionless(p);
    const int d = static_cast<int>(p.coupling.cols());
    p.theta0 = Vector::LinSpaced(d, 0.3, 0.9);
    p.theta_dot0 = Vector::LinSpaced(d, 4.0, -3.0);
    const BerulFinger finger(p);
    auto context = finger.CreateDefaultContext();
    context->FixInputPort(0, Vector::Zero(d));
    Simulator sim(finger, std::move(context), Tight());
    const double e0 = Energy(finger, sim.get_context());
    const double u0 = berul::PotentialEnergy(finger.GetChain(sim.get_context()),
                                             finger.GetLinkAngles(sim.get_context()));
    double swing = 0;  // how much energy moves between kinetic and potential: the scale
    for (double t = 0.25; t <= 3.0; t += 0.25) {
      sim.AdvanceTo(t);
      const double e = Energy(finger, sim.get_context());
      CHECK(e == Approx(e0).epsilon(1e-6));
      const double u = berul::PotentialEnergy(finger.GetChain(sim.get_context()),
                                              finger.GetLinkAngles(sim.get_context()));
      swing = std::max(swing, std::abs(u - u0));
    }
    CHECK(swing > 1e-3 * std::abs(e0));  // the test is not trivial: the finger really moved
  }
}

TEST_CASE("a one-link finger swings with the small-angle period of a rod pendulum") {
  BerulFingerParameters p;
  const double l = 0.05, m = 0.03, g = 9.81, amplitude = 0.01;
  p.link_lengths = Vector::Constant(1, l);
  p.link_masses = Vector::Constant(1, m);
  p.coupling = Matrix::Identity(1, 1);
  p.gravity = g;
  p.gravity_angle = -pi / 2;
  p.theta0 = Vector::Constant(1, -pi / 2 + amplitude);
  const BerulFinger finger(p);
  auto context = finger.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(1));
  Simulator sim(finger, std::move(context), Tight());
  // Rod about its end: I = m l^2 / 3, restoring torque m g l/2 theta: T = 2 pi sqrt(2 l / (3 g)).
  const double period = 2 * pi * std::sqrt(2 * l / (3 * g));
  sim.AdvanceTo(period / 4);
  CHECK(finger.get_output_port("q").Eval(sim.get_context())[0] ==
        Approx(-pi / 2).margin(1e-4 * amplitude * 2 * pi));
  sim.AdvanceTo(period / 2);
  CHECK(finger.get_output_port("q").Eval(sim.get_context())[0] ==
        Approx(-pi / 2 - amplitude).margin(1e-5 * amplitude));
  sim.AdvanceTo(3 * period);
  CHECK(finger.get_output_port("q").Eval(sim.get_context())[0] ==
        Approx(-pi / 2 + amplitude).margin(1e-4 * amplitude));
}

TEST_CASE("with viscous damping and no torque the index finger settles hanging along gravity") {
  BerulFingerParameters p = Frictionless(IndexFingerParameters());
  p.viscous = Vector::Constant(2, 5e-4);
  p.gravity_angle = -pi / 2;
  p.theta0 = Eigen::Vector2d(0.4, 0.6);
  const BerulFinger finger(p);
  auto context = finger.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(2));
  Simulator sim(finger, std::move(context));
  sim.AdvanceTo(8.0);
  const ConstVectorView q = finger.get_output_port("q").Eval(sim.get_context());
  CHECK(q[0] == Approx(-pi / 2).margin(1e-4));
  CHECK(q[1] == Approx(0).margin(1e-4));
  const ConstVectorView tip = finger.get_output_port("fingertip").Eval(sim.get_context());
  CHECK(tip[0] == Approx(0).margin(1e-5));
  CHECK(tip[1] == Approx(-0.07).margin(1e-5));
  CHECK(finger.get_output_port("r").Eval(sim.get_context())[0] ==
        Approx(std::hypot(0.035, 0.1)).margin(1e-5));
}

TEST_CASE("smooth stiction holds a torque below Fs with only a slow creep, and breaks away above") {
  BerulFingerParameters p;
  p.link_lengths = Vector::Constant(1, 0.045);
  p.link_masses = Vector::Constant(1, 0.025);
  p.coupling = Matrix::Identity(1, 1);
  p.gravity = 0;
  p.coulomb = Vector::Constant(1, 3e-3);
  p.stiction = Vector::Constant(1, 4e-3);
  p.stribeck_velocity = 0.1;
  p.smoothing_velocity = 1e-3;
  const BerulFinger finger(p);
  const double inertia = 0.025 * 0.045 * 0.045 / 3;
  SECTION("below Fs: creep at eps atanh(tau / Fs)") {
    const double tau = 0.5 * 4e-3;
    auto context = finger.CreateDefaultContext();
    context->FixInputPort(0, Vector::Constant(1, tau));
    Simulator sim(finger, std::move(context));
    sim.AdvanceTo(1.0);
    // Creep: Fs tanh(v / eps) = tau while v << vs (the Stribeck term is then ~1).
    const double creep = 1e-3 * std::atanh(0.5);
    CHECK(finger.get_output_port("qd").Eval(sim.get_context())[0] == Approx(creep).epsilon(1e-2));
    const double moved = finger.get_output_port("q").Eval(sim.get_context())[0];
    CHECK(moved < 1.01 * creep * 1.0);
    CHECK(moved < 1e-4 * (0.5 * tau / inertia));  // frictionless, it would turn tau t^2 / 2I
  }
  SECTION("above Fs: the finger breaks away and accelerates") {
    auto context = finger.CreateDefaultContext();
    context->FixInputPort(0, Vector::Constant(1, 1.2 * 4e-3));
    Simulator sim(finger, std::move(context));
    sim.AdvanceTo(0.2);
    // Once sliding, friction is ~Fc: the speed grows at about (tau - Fc) / I.
    CHECK(finger.get_output_port("qd").Eval(sim.get_context())[0] >
          0.5 * (1.2 * 4e-3 - 3e-3) / inertia * 0.2);
  }
}

TEST_CASE("bad finger parameters are rejected with the block's name") {
  BerulFingerParameters p = IndexFingerParameters();
  p.stiction = Vector::Constant(2, 1e-3);  // below Coulomb
  CHECK_THROWS_WITH(BerulFinger(p), Catch::Contains("BerulFinger") && Catch::Contains("stiction"));
  p = IndexFingerParameters();
  p.link_masses = Vector::Constant(3, 0.02);
  CHECK_THROWS_WITH(BerulFinger(p), Catch::Contains("link_masses"));
  p = IndexFingerParameters();
  p.coupling = Matrix::Zero(2, 1);
  CHECK_THROWS_WITH(BerulFinger(p), Catch::Contains("rank"));
  p = IndexFingerParameters();
  p.link_lengths = Eigen::Vector2d(0.045, -0.01);
  CHECK_THROWS_AS(BerulFinger(p), DiagramError);
}

TEST_CASE("the finger's r_dot is the time derivative of r along its motion") {
  for (BerulFingerParameters p : {IndexFingerParameters(), RingFingerParameters()}) {
    const int d = static_cast<int>(p.coupling.cols());
    p.theta0 = Vector::LinSpaced(d, 0.4, 0.8);
    p.theta_dot0 = Vector::LinSpaced(d, 1.5, -2.0);
    const BerulFinger finger(p);
    // Central difference of r at theta -/+ h theta_dot (r is smooth away from the centre).
    const double h = 1e-6;
    auto r_at = [&](double sign) {
      BerulFingerParameters shifted = p;
      shifted.theta0 = p.theta0 + sign * h * p.theta_dot0;
      const BerulFinger f(shifted);
      return f.get_output_port("r").Eval(*f.CreateDefaultContext())[0];
    };
    const double fd = (r_at(+1) - r_at(-1)) / (2 * h);
    const auto context = finger.CreateDefaultContext();
    CHECK(finger.get_output_port("r_dot").Eval(*context)[0] == Approx(fd).epsilon(1e-7));
    CHECK(std::abs(fd) > 1e-3);  // a real motion, not 0 = 0
  }
}

TEST_CASE("a constant contact force along r does the work f * (r - r0) on a frictionless finger") {
  // Power balance: dE/dt = f r_dot, so E - f r is conserved for constant f (an independent law:
  // it does not use the Jacobian the block applies the force through).
  for (BerulFingerParameters p : {IndexFingerParameters(), RingFingerParameters()}) {
    p = Frictionless(p);
    p.contact_force_input = true;
    const int d = static_cast<int>(p.coupling.cols());
    p.theta0 = Vector::LinSpaced(d, 0.5, 0.9);
    const BerulFinger finger(p);
    auto context = finger.CreateDefaultContext();
    const double f = 0.3;  // [N]
    context->FixInputPort(0, Vector::Zero(d));
    context->FixInputPort(1, Vector::Constant(1, f));
    Simulator sim(finger, std::move(context), Tight());
    const auto& r_port = finger.get_output_port("r");
    const double r0 = r_port.Eval(sim.get_context())[0];
    const double e0 = Energy(finger, sim.get_context());
    double moved = 0;
    for (double t = 0.05; t <= 0.5; t += 0.05) {
      sim.AdvanceTo(t);
      const double r = r_port.Eval(sim.get_context())[0];
      CHECK(Energy(finger, sim.get_context()) - f * r == Approx(e0 - f * r0).epsilon(1e-6));
      moved = std::max(moved, std::abs(r - r0));
    }
    CHECK(moved > 1e-3);  // the force and gravity really moved the finger [m]
  }
}

TEST_CASE("a one-link finger with actuator inertia swings with the period of rod plus rotor") {
  BerulFingerParameters p;
  const double l = 0.05, m = 0.03, g = 9.81, amplitude = 0.01, rotor = 4e-5;
  p.link_lengths = Vector::Constant(1, l);
  p.link_masses = Vector::Constant(1, m);
  p.coupling = Matrix::Identity(1, 1);
  p.gravity = g;
  p.gravity_angle = -pi / 2;
  p.actuator_inertia = Vector::Constant(1, rotor);
  p.theta0 = Vector::Constant(1, -pi / 2 + amplitude);
  const BerulFinger finger(p);
  auto context = finger.CreateDefaultContext();
  context->FixInputPort(0, Vector::Zero(1));
  Simulator sim(finger, std::move(context), Tight());
  // I = m l^2 / 3 + rotor (1.6 times the rod's alone), restoring torque m g l / 2 per rad.
  const double period = 2 * pi * std::sqrt((m * l * l / 3 + rotor) / (m * g * l / 2));
  sim.AdvanceTo(period / 2);
  CHECK(finger.get_output_port("q").Eval(sim.get_context())[0] ==
        Approx(-pi / 2 - amplitude).margin(1e-5 * amplitude));
  sim.AdvanceTo(2 * period);
  CHECK(finger.get_output_port("q").Eval(sim.get_context())[0] ==
        Approx(-pi / 2 + amplitude).margin(1e-4 * amplitude));
}
