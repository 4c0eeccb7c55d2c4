// BoltOnSurface against closed forms: the steady lag of a bolt dragged over the surface
// ((mu F + D v) / K), the Coulomb stopping distance of a free bolt, and the rule that the bolt
// drops into the hole only when centred with its groove aligned (then at F / insertion_damping);
// with the environment's force and wrench as inputs, the same closed forms with a constant
// environment force, and the drop when that force falls below a fraction of the pressing force.
#include "plants/assembly/bolt_on_surface.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/continuous/integrator.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"

using namespace handsim;
using namespace handsim::assembly;

namespace {

SimulatorConfig Tight() {
  SimulatorConfig c;
  c.rtol = 1e-9;
  c.atol = 1e-12;
  return c;
}

ParameterIndex Param(const BoltOnSurface& plant, const std::string& name) {
  for (ParameterIndex i(0); i.value() < plant.num_parameters(); ++i)
    if (plant.get_parameter_spec(i).name == name) return i;
  FAIL("no parameter " << name);
  return ParameterIndex();
}

void Fix(Context* c, const Eigen::Vector2d& position, double rotation, double force) {
  c->FixInputPort(0, Vector(position));
  c->FixInputPort(1, Vector::Constant(1, rotation));
  c->FixInputPort(2, Vector::Constant(1, force));
}

}  // namespace

TEST_CASE("a bolt dragged over the flat surface lags its command by (mu F + D v) / K") {
  BoltOnSurfaceOptions o;
  o.hole_position = Eigen::Vector2d(1, 1);  // far away: flat surface, F_N = F_cmd
  const double v = 0.02, f = 10, mu = o.contact.friction_coefficient, k = 2000, m = 0.1;
  const double zeta = 0.5;
  DiagramBuilder b;
  auto* speed = b.AddSystem<Constant>(Vector(Eigen::Vector2d(v, 0)));
  auto* ramp = b.AddSystem<Integrator>(2);
  auto* plant = b.AddNamedSystem<BoltOnSurface>("bolt", o);
  auto* zero = b.AddSystem<Constant>(0.0);
  auto* force = b.AddSystem<Constant>(f);
  b.Connect(*speed, *ramp);
  b.Connect(ramp->get_output_port(0), plant->get_input_port("position_command"));
  b.Connect(zero->get_output_port(0), plant->get_input_port("rotation_command"));
  b.Connect(force->get_output_port(0), plant->get_input_port("force_command"));
  auto d = b.Build();
  Simulator sim(*d, nullptr, Tight());
  Context& pc = sim.get_mutable_context().GetMutableSubsystemContext(*plant);
  pc.SetNumericParameter(Param(*plant, "damping_ratio"), zeta);
  pc.SetNumericParameter(Param(*plant, "mass"), m);
  sim.AdvanceTo(0.5);  // the transient (decay rate zeta omega = 70 /s) is gone
  const Context& c = sim.get_context();
  const double lag =
      v * 0.5 - plant->get_output_port("position").Eval(c.GetSubsystemContext(*plant))[0];
  const double expected = (mu * f + 2 * zeta * std::sqrt(k * m) * v) / k;
  CHECK(lag == Approx(expected).epsilon(1e-5));
  CHECK(std::abs(plant->get_output_port("position").Eval(c.GetSubsystemContext(*plant))[1]) <
        1e-12);
  CHECK(plant->get_output_port("force").Eval(c.GetSubsystemContext(*plant))[0] == Approx(f));
}

TEST_CASE("a free bolt sliding on the surface stops after m v0^2 / (2 mu F)") {
  BoltOnSurfaceOptions o;
  o.hole_position = Eigen::Vector2d(1, 1);
  BoltOnSurface plant(o);
  Simulator sim(plant, nullptr, Tight());
  Context& c = sim.get_mutable_context();
  c.SetNumericParameter(Param(plant, "stiffness"), Matrix::Zero(2, 1));  // no grasp spring
  Fix(&c, Eigen::Vector2d::Zero(), 0, 10);
  Vector x0 = Vector::Zero(6);
  const double v0 = 0.1, m = 0.1, f = 10, mu = 0.2, v_eps = o.contact.slip_velocity;
  x0[BoltOnSurface::kVx] = v0;
  c.SetContinuousState(x0);
  sim.AdvanceTo(0.05);  // stops after v0 / a = 5 ms
  // Constant deceleration a = mu F / m down to v_eps, then (regularised) exponential decay with
  // time constant v_eps / a, which adds v_eps^2 / a: (v0^2 - v_eps^2) / 2a + v_eps^2 / a.
  const double a = mu * f / m;
  const double expected = (v0 * v0 + v_eps * v_eps) / (2 * a);
  CHECK(sim.get_context().get_continuous_state()[BoltOnSurface::kX] ==
        Approx(expected).epsilon(1e-6));
  CHECK(std::abs(sim.get_context().get_continuous_state()[BoltOnSurface::kVx]) < 1e-9);
}

TEST_CASE("the bolt drops into the hole only when centred with its groove aligned") {
  BoltOnSurfaceOptions o;  // hole at the origin, groove at 0 rad, one groove
  const double f = 10, c_z = 200;
  SECTION("centred, misaligned: stays on the surface, feeling the full force") {
    BoltOnSurface plant(o);
    Simulator sim(plant, nullptr, Tight());
    Fix(&sim.get_mutable_context(), Eigen::Vector2d::Zero(), 0.5, f);
    Vector x0 = Vector::Zero(6);
    x0[BoltOnSurface::kRotation] = 0.5;
    sim.get_mutable_context().SetContinuousState(x0);
    sim.AdvanceTo(0.2);
    CHECK(sim.get_context().get_continuous_state()[BoltOnSurface::kDepth] == 0.0);
    CHECK(plant.get_output_port("force").Eval(sim.get_context())[0] == Approx(f));
  }
  SECTION("aligned but 1 mm off the centre (no edge push): stays on the surface") {
    BoltOnSurface plant(o);
    Simulator sim(plant, nullptr, Tight());
    Context& c = sim.get_mutable_context();
    c.SetNumericParameter(Param(plant, "edge_depth"), 0.0);  // a sharp edge
    Fix(&c, Eigen::Vector2d(1e-3, 0), 0, f);
    Vector x0 = Vector::Zero(6);
    x0[BoltOnSurface::kX] = 1e-3;
    c.SetContinuousState(x0);
    sim.AdvanceTo(0.2);
    CHECK(sim.get_context().get_continuous_state()[BoltOnSurface::kDepth] == 0.0);
    // On the edge: eq 19, F = (F / a) sqrt(r (2a - r)).
    const double a = o.contact.hole_radius, r = 1e-3;
    CHECK(plant.get_output_port("force").Eval(sim.get_context())[0] ==
          Approx(f / a * std::sqrt(r * (2 * a - r))));
  }
  SECTION("centred and aligned: goes in at F / insertion_damping, with no surface force") {
    BoltOnSurface plant(o);
    Simulator sim(plant, nullptr, Tight());
    Fix(&sim.get_mutable_context(), Eigen::Vector2d::Zero(), 0, f);
    CHECK(plant.get_output_port("force").Eval(sim.get_context())[0] == Approx(0).margin(1e-12));
    sim.AdvanceTo(0.01);
    CHECK(sim.get_context().get_continuous_state()[BoltOnSurface::kDepth] ==
          Approx(f / c_z * 0.01).epsilon(1e-6));
  }
  SECTION("aligned, 1 mm off, soft grasp: the edge pushes it to the centre and it goes in") {
    BoltOnSurface plant(o);
    Simulator sim(plant, nullptr, Tight());
    Context& c = sim.get_mutable_context();
    c.SetNumericParameter(Param(plant, "stiffness"), Matrix::Constant(2, 1, 200.0));
    Fix(&c, Eigen::Vector2d(1e-3, 0), 0, f);
    Vector x0 = Vector::Zero(6);
    x0[BoltOnSurface::kX] = 1e-3;
    c.SetContinuousState(x0);
    sim.AdvanceTo(0.7);  // the wall's lightly damped ringing (decay rate ~31 /s) has died out
    const ConstVectorView s = sim.get_context().get_continuous_state();
    CHECK(s[BoltOnSurface::kDepth] > 5e-3);
    // Held by the wall (1e4 N/m) against the grasp spring pulling 1 mm away (200 N/m): the
    // equilibrium 200 * 1e-3 / (1e4 + 200) from the centre.
    CHECK(s[BoltOnSurface::kX] == Approx(200 * 1e-3 / (1e4 + 200)).epsilon(1e-3));
  }
}

TEST_CASE("the edge pushes the bolt to the centre by the slope of eq 17's ellipse") {
  // The bolt at rest on the edge, at distance r from the hole centre along (0.6, 0.8), its
  // position command where it is (no spring force, no friction at rest): its acceleration is the
  // edge's push over the mass, -s(r) (F - F_N) (0.6, 0.8) / m, with the profile
  // (a - r)^2 / a^2 + z^2 / h^2 = 1 (a = 5 mm, h = 2 mm here): s = dz/dr = (h / a)(a - r) /
  // sqrt(r (2a - r)), and eq 19's F_N = (F / a) sqrt(r (2a - r)). By hand, with q = h / a = 0.4:
  //   r = a/5:  sqrt(r (2a - r)) = 3a/5,        s = 4q/3,          F_N = 3F/5: push (8/15) q F
  //   r = a/2:  sqrt(r (2a - r)) = sqrt(3) a/2, s = q / sqrt(3),   F_N = sqrt(3) F/2:
  //             push q F (1/sqrt(3) - 1/2)
  //   r = 4a/5: sqrt(r (2a - r)) = 2 sqrt(6) a/5, s = q / (2 sqrt(6)), F_N = 2 sqrt(6) F/5:
  //             push q F (1 - 2 sqrt(6)/5) / (2 sqrt(6))
  //   r = 6/5 a: on the flat surface, no push.
  BoltOnSurfaceOptions o;
  const double a = o.contact.hole_radius, h = 2e-3, q = h / a, f = 10, m = 0.1;
  REQUIRE(a == 5e-3);
  BoltOnSurface plant(o);
  auto context = plant.CreateDefaultContext();
  context->SetNumericParameter(Param(plant, "edge_depth"), h);
  struct Case {
    double r, push;
  };
  const double s6 = std::sqrt(6.0);
  for (const Case& k :
       {Case{a / 5, 8.0 / 15 * q * f}, Case{a / 2, q * f * (1 / std::sqrt(3.0) - 0.5)},
        Case{4 * a / 5, q * f * (1 - 2 * s6 / 5) / (2 * s6)}, Case{1.2 * a, 0.0}}) {
    INFO("r = " << k.r << " m, push " << k.push << " N");
    const Eigen::Vector2d p = k.r * Eigen::Vector2d(0.6, 0.8);
    Fix(context.get(), p, 0, f);
    Vector x0 = Vector::Zero(6);
    x0[BoltOnSurface::kX] = p.x();
    x0[BoltOnSurface::kY] = p.y();
    context->SetContinuousState(x0);
    Vector xdot = Vector::Zero(6);
    plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 6));
    CHECK(m * xdot[BoltOnSurface::kVx] == Approx(-0.6 * k.push).margin(1e-12));
    CHECK(m * xdot[BoltOnSurface::kVy] == Approx(-0.8 * k.push).margin(1e-12));
  }
  // The slope itself at r = a/5 (radial over axial component of the ellipse's normal), and a
  // sharp edge (h = 0) that pushes nothing.
  CHECK(EdgeSlope(a, h, a / 5) == Approx(4 * q / 3));
  CHECK(EdgeSlope(a, 0.0, a / 5) == 0.0);
}

TEST_CASE("with the grasp stiffness input the bolt uses G(0,0), G(1,1) and G(5,5)") {
  BoltOnSurfaceOptions o;
  o.grasp_stiffness_input = true;
  o.hole_position = Eigen::Vector2d(1, 1);
  BoltOnSurface plant(o);
  Simulator sim(plant, nullptr, Tight());
  Context& c = sim.get_mutable_context();
  c.SetNumericParameter(Param(plant, "friction_coefficient"), 0.0);
  Fix(&c, Eigen::Vector2d(1e-3, 2e-3), 0.3, 10);
  Eigen::Matrix<double, 36, 1> g = Eigen::Matrix<double, 36, 1>::Zero();
  g[0] = 500;
  g[7] = 5000;
  g[35] = 0.1;
  c.FixInputPort(3, Vector(g));
  sim.AdvanceTo(0.5);
  const ConstVectorView s = sim.get_context().get_continuous_state();
  // No friction: the springs bring the bolt to its command exactly.
  CHECK(s[BoltOnSurface::kX] == Approx(1e-3).epsilon(1e-6));
  CHECK(s[BoltOnSurface::kY] == Approx(2e-3).epsilon(1e-6));
  // Rotation: first order with time constant D / K = 5e-4 / 0.1 = 5 ms: settled.
  CHECK(s[BoltOnSurface::kRotation] == Approx(0.3).epsilon(1e-6));
}

namespace {

// The plant with the environment inputs, hole far away, fixed commands and a constant
// environment force and wrench.
void FixEnvironment(const BoltOnSurface& plant, Context* c, double force,
                    const Eigen::Vector2d& planar_wrench) {
  Wrench w = Wrench::Zero();
  w.head<2>() = planar_wrench;
  w[2] = force;
  c->FixInputPort(plant.get_input_port("environment_force").index(), Vector::Constant(1, force));
  c->FixInputPort(plant.get_input_port("environment_wrench").index(), Vector(w));
}

}  // namespace

TEST_CASE("with a constant environment friction force a free bolt slows as with eq 20's") {
  // Both plants start at v0 along +x on the flat surface: the internal law's friction is
  // mu F_cmd = 2 N against the motion (v >> v_eps), the external one a constant input of 2 N.
  // While the bolt still moves, x(t) = v0 t - (mu F / m) t^2 / 2 for both.
  const double v0 = 0.1, m = 0.1, f = 10, mu = 0.2, t = 4e-3;
  for (const bool external : {false, true}) {
    INFO((external ? "environment inputs" : "internal eq 20"));
    BoltOnSurfaceOptions o;
    o.hole_position = Eigen::Vector2d(1, 1);
    o.environment_force_input = external;
    BoltOnSurface plant(o);
    Simulator sim(plant, nullptr, Tight());
    Context& c = sim.get_mutable_context();
    c.SetNumericParameter(Param(plant, "stiffness"), Matrix::Zero(2, 1));
    Fix(&c, Eigen::Vector2d::Zero(), 0, f);
    if (external) FixEnvironment(plant, &c, f, Eigen::Vector2d(-mu * f, 0));
    Vector x0 = Vector::Zero(6);
    x0[BoltOnSurface::kVx] = v0;
    c.SetContinuousState(x0);
    sim.AdvanceTo(t);
    const ConstVectorView s = sim.get_context().get_continuous_state();
    const double a = mu * f / m;
    CHECK(s[BoltOnSurface::kX] == Approx(v0 * t - 0.5 * a * t * t).epsilon(1e-6));
    CHECK(s[BoltOnSurface::kVx] == Approx(v0 - a * t).epsilon(1e-6));
    CHECK(s[BoltOnSurface::kDepth] == 0.0);
    CHECK(plant.get_output_port("force").Eval(sim.get_context())[0] == Approx(f));
  }
}

TEST_CASE("a bolt dragged against a constant environment friction lags by (mu F + D v) / K") {
  BoltOnSurfaceOptions o;
  o.hole_position = Eigen::Vector2d(1, 1);
  o.environment_force_input = true;
  const double v = 0.02, f = 10, mu = 0.2, k = 2000, m = 0.1, zeta = 0.5;
  DiagramBuilder b;
  auto* speed = b.AddSystem<Constant>(Vector(Eigen::Vector2d(v, 0)));
  auto* ramp = b.AddSystem<Integrator>(2);
  auto* plant = b.AddNamedSystem<BoltOnSurface>("bolt", o);
  auto* zero = b.AddSystem<Constant>(0.0);
  auto* force = b.AddSystem<Constant>(f);
  Wrench w = Wrench::Zero();
  w[0] = -mu * f;  // the friction of a bolt sliding along +x
  w[2] = f;
  auto* wrench = b.AddSystem<Constant>(Vector(w));
  b.Connect(*speed, *ramp);
  b.Connect(ramp->get_output_port(0), plant->get_input_port("position_command"));
  b.Connect(zero->get_output_port(0), plant->get_input_port("rotation_command"));
  b.Connect(force->get_output_port(0), plant->get_input_port("force_command"));
  b.Connect(force->get_output_port(0), plant->get_input_port("environment_force"));
  b.Connect(wrench->get_output_port(0), plant->get_input_port("environment_wrench"));
  auto d = b.Build();
  Simulator sim(*d, nullptr, Tight());
  Context& pc = sim.get_mutable_context().GetMutableSubsystemContext(*plant);
  pc.SetNumericParameter(Param(*plant, "damping_ratio"), zeta);
  sim.AdvanceTo(0.5);
  const Context& c = sim.get_context().GetSubsystemContext(*plant);
  const double lag = v * 0.5 - plant->get_output_port("position").Eval(c)[0];
  CHECK(lag == Approx((mu * f + 2 * zeta * std::sqrt(k * m) * v) / k).epsilon(1e-5));
}

TEST_CASE("with environment inputs the bolt drops in when the force falls below the ratio") {
  BoltOnSurfaceOptions o;  // hole at the origin: the plant's own centring rule would let it in
  o.environment_force_input = true;
  const double f = 10, c_z = 200;
  BoltOnSurface plant(o);
  // The ports: state-only outputs for the environment, force from the environment input.
  for (const char* name : {"position", "velocity", "rotation"}) {
    const DependsOn& reads = plant.get_output_port(name).depends_on();
    CHECK((!reads.all() && reads.names().empty()));
  }
  auto context = plant.CreateDefaultContext();
  Fix(context.get(), Eigen::Vector2d::Zero(), 0, f);
  Vector xdot = Vector::Zero(6);
  // depth rate = (1 - SmoothStep(F_env / (0.5 F_cmd))) F_cmd / c_z on the surface (e = 0).
  struct Case {
    double environment_force, unsupported;
  };
  for (const Case& k : {Case{f, 0.0}, Case{0.6 * f, 0.0}, Case{0.25 * f, 0.5}, Case{0.0, 1.0}}) {
    INFO("environment force " << k.environment_force);
    FixEnvironment(plant, context.get(), k.environment_force, Eigen::Vector2d::Zero());
    plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 6));
    CHECK(xdot[BoltOnSurface::kDepth] == Approx(k.unsupported * f / c_z).margin(1e-15));
    CHECK(plant.get_output_port("force").Eval(*context)[0] == Approx(k.environment_force));
  }
  // drop_force_ratio moves the threshold: at 0.25 the bolt is unsupported below 0.25 F_cmd, half
  // so at 0.125 F_cmd (SmoothStep(1/2) = 1/2), and 0.6 F_cmd, which held it, still does.
  context->SetNumericParameter(Param(plant, "drop_force_ratio"), 0.25);
  for (const Case& k : {Case{0.25 * f, 0.0}, Case{0.125 * f, 0.5}, Case{0.0625 * f, 0.84375}}) {
    INFO("drop_force_ratio 0.25, environment force " << k.environment_force);
    FixEnvironment(plant, context.get(), k.environment_force, Eigen::Vector2d::Zero());
    plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 6));
    CHECK(xdot[BoltOnSurface::kDepth] == Approx(k.unsupported * f / c_z).margin(1e-15));
  }
  context->SetNumericParameter(Param(plant, "drop_force_ratio"), 0.5);
  SECTION("no force: in at F / insertion_damping, the force output fading with the depth") {
    Simulator sim(plant, nullptr, Tight());
    Fix(&sim.get_mutable_context(), Eigen::Vector2d::Zero(), 0, f);
    FixEnvironment(plant, &sim.get_mutable_context(), 0.0, Eigen::Vector2d::Zero());
    sim.AdvanceTo(0.01);
    CHECK(sim.get_context().get_continuous_state()[BoltOnSurface::kDepth] ==
          Approx(f / c_z * 0.01).epsilon(1e-6));
  }
  SECTION("full force at the hole centre: stays on the surface") {
    Simulator sim(plant, nullptr, Tight());
    Fix(&sim.get_mutable_context(), Eigen::Vector2d::Zero(), 0, f);
    FixEnvironment(plant, &sim.get_mutable_context(), f, Eigen::Vector2d::Zero());
    sim.AdvanceTo(0.1);
    CHECK(sim.get_context().get_continuous_state()[BoltOnSurface::kDepth] == 0.0);
  }
}
