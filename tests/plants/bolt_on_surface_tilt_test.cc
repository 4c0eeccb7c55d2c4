// BoltOnSurface's tilt mode against hand-solved statics: a bolt dragged over the flat surface
// feels a constant friction -mu F at its tip, and settles where the 6 x 6 grasp stiffness
// balances the wrench at the grasp centre (the friction, its moment L cos(theta) F about y, the
// grasp's damping D v) -- for a diagonal K (tilt ~ -L mu F / K_ry) and for a K whose compliance
// centre is at the tip (K = T' K_tip T: the tip friction tilts nothing, only the grasp's damping
// does). The tip's lever is L cos(theta) (the plant's tip geometry, see its header): the closed
// forms are solved for theta by fixed-point iteration, and compared with their small-angle forms.
// The signs (a +x push at the tip tilts the tip towards +x), the hole felt at the tip, and the
// tilt gate (a tilted bolt does not drop in) are checked on the derivatives.
#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/continuous/integrator.h"
#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/assembly/bolt_on_surface.h"

using namespace handsim;
using namespace handsim::assembly;

namespace {

using Stiffness = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;

SimulatorConfig Tight() {
  SimulatorConfig c;
  c.rtol = 1e-9;
  c.atol = 1e-12;
  return c;
}

Vector Rows(const Stiffness& k) { return Vector(Eigen::Map<const Vector>(k.data(), 36)); }

BoltOnSurfaceOptions TiltOptions() {
  BoltOnSurfaceOptions o;
  o.grasp_stiffness_input = true;
  o.tilt = true;
  return o;
}

// diag(k, k, k_z, kr, kr, k_psi) about the point (0, 0, L) of the bolt axis, seen at the grasp
// centre. The tip moves by (x + L ry, y - L rx): T has those two rows, so T' K_tip T adds
// K(0,4) = K(4,0) = k L, K(1,3) = K(3,1) = -k L and k L^2 to K(3,3), K(4,4) (by hand).
Stiffness AboutPointOnAxis(double k, double kr, double l) {
  Stiffness s = Stiffness::Zero();
  s.diagonal() << k, k, 2000, kr + k * l * l, kr + k * l * l, 0.05;
  s(0, 4) = s(4, 0) = k * l;
  s(1, 3) = s(3, 1) = -k * l;
  return s;
}

struct Steady {
  double lag, tilt_y, tilt_x, y;
};

// The bolt dragged along +x at speed v over the flat surface (hole far away) for 20 s.
Steady Drag(const Stiffness& k, double v, double f) {
  BoltOnSurfaceOptions o = TiltOptions();
  o.hole_position = Eigen::Vector2d(1, 1);
  o.contact.slip_velocity = 1e-6;
  DiagramBuilder b;
  auto* speed = b.AddSystem<Constant>(Vector(Eigen::Vector2d(v, 0)));
  auto* ramp = b.AddSystem<Integrator>(2);
  auto* plant = b.AddNamedSystem<BoltOnSurface>("bolt", o);
  auto* zero = b.AddSystem<Constant>(0.0);
  auto* force = b.AddSystem<Constant>(f);
  auto* stiffness = b.AddSystem<Constant>(Rows(k));
  b.Connect(*speed, *ramp);
  b.Connect(ramp->get_output_port(0), plant->get_input_port("position_command"));
  b.Connect(zero->get_output_port(0), plant->get_input_port("rotation_command"));
  b.Connect(force->get_output_port(0), plant->get_input_port("force_command"));
  b.Connect(stiffness->get_output_port(0), plant->get_input_port("grasp_stiffness"));
  auto d = b.Build();
  Simulator sim(*d, nullptr, Tight());
  // The tip sticks until the dragged springs carry mu F: (1 / k + L^2 / K_ry) mu F = 7.6 mm of
  // travel (7.6 s) for the diagonal K; then the slowest mode (overdamped) decays at ~4 /s.
  const double t = 20.0;
  sim.AdvanceTo(t);
  const Context& c = sim.get_context().GetSubsystemContext(*plant);
  const ConstVectorView s = c.get_continuous_state();
  return {v * t - s[BoltOnSurface::kX], s[BoltOnSurface::kTiltY], s[BoltOnSurface::kTiltX],
          s[BoltOnSurface::kY]};
}

}  // namespace

TEST_CASE("a dragged tilting bolt settles at the hand-solved K^-1 wrench of its tip friction") {
  // Steady sliding: the tip friction -mu F along x, its moment about the grasp centre
  // (0, 0, L cos theta) x (-mu F, 0, 0) = (0, -L cos(theta) mu F, 0) (r x F = -L mu F for small
  // angles), the grasp's damping -D v at the centre (D = 2 zeta sqrt(K(0,0) m)). With only x and
  // ry coupled, K2 = [a b; b c] on (x, ry):
  //   K2 (dx, theta_y) = (-mu F - D v, -L cos(theta_y) mu F),  dx = -lag.
  const double f = 10, mu = 0.2, m = 0.1, zeta = 0.7, l = 0.04, v = 1e-3;
  const double k = 500, kr = 0.1;
  const auto solve = [&](const Stiffness& s) {
    const double a = s(0, 0), b = s(0, 4), c = s(4, 4), det = a * c - b * b;
    const double fx = -mu * f - 2 * zeta * std::sqrt(a * m) * v;
    double theta = 0, my = 0;
    for (int i = 0; i < 100; ++i) {  // contracts: |d/dtheta| ~ L mu F theta / c << 1
      my = -l * std::cos(theta) * mu * f;
      theta = (a * my - b * fx) / det;
    }
    return std::pair{-(c * fx - b * my) / det, theta};  // lag, theta_y
  };
  SECTION("compliance centre at the grasp (diagonal K): tilt -L mu F / K_ry") {
    Stiffness s = AboutPointOnAxis(k, kr, l);
    s(0, 4) = s(4, 0) = s(1, 3) = s(3, 1) = 0;  // the coupling zeroed: centre at the grasp
    const Steady out = Drag(s, v, f);
    const double k_ry = kr + k * l * l;
    CHECK(out.tilt_y == Approx(-l * mu * f / k_ry).epsilon(5e-3));  // small angles: 0.089 rad
    CHECK(out.lag == Approx((mu * f + 2 * zeta * std::sqrt(k * m) * v) / k).epsilon(1e-6));
    CHECK(out.tilt_y == Approx(solve(s).second).epsilon(1e-6));
    CHECK(std::abs(out.tilt_x) < 1e-12);
    CHECK(std::abs(out.y) < 1e-12);
  }
  SECTION("compliance centre at the tip: the tip friction tilts nothing, the damping a little") {
    const Stiffness s = AboutPointOnAxis(k, kr, l);
    const Steady out = Drag(s, v, f);
    // By hand: det = k kr; the friction's terms cancel but for mu F (1 - cos theta), theta_y =
    // L (D v + mu F (1 - cos theta)) / kr ~ L D v / kr (the damping acts at the grasp centre, L
    // above the compliance centre); the lag is then mu F / k + D v (1 / k + L^2 / kr).
    const double d = 2 * zeta * std::sqrt(k * m);
    CHECK(out.tilt_y == Approx(l * d * v / kr).epsilon(5e-3));
    CHECK(out.tilt_y == Approx(solve(s).second).epsilon(1e-6));
    CHECK(out.lag == Approx(solve(s).first).epsilon(1e-6));
    CHECK(out.lag == Approx(mu * f / k + d * v * (1 / k + l * l / kr)).epsilon(1e-4));
    // The diagonal K of the section above tilts 0.089 rad the other way; this one 0.004 rad.
    CHECK(std::abs(out.tilt_y) < 0.05 * l * mu * f / (kr + k * l * l));
  }
}

TEST_CASE("a push at the tip in +x tilts the bolt so that the tip moves towards +x") {
  // The tip on the hole's edge 2 mm to the -x side of the centre, at rest, its command where it
  // is: the edge pushes the tip towards the centre (+x), so omega_y' = L F_x / I > 0, and the
  // tip's displacement L theta_y grows along +x. Rotating the same case by 90 deg (hole on +y):
  // a +y push gives omega_x' = -L F_y / I < 0, the tip's -L theta_x again along the push.
  for (const bool along_y : {false, true}) {
    INFO((along_y ? "push along +y" : "push along +x"));
    BoltOnSurfaceOptions o = TiltOptions();
    o.hole_position = along_y ? Eigen::Vector2d(0, 2e-3) : Eigen::Vector2d(2e-3, 0);
    BoltOnSurface plant(o);
    auto context = plant.CreateDefaultContext();
    context->FixInputPort(0, Vector(Eigen::Vector2d::Zero()));
    context->FixInputPort(1, Vector::Constant(1, 0.0));
    context->FixInputPort(2, Vector::Constant(1, 10.0));
    const Stiffness s = AboutPointOnAxis(500, 0.1, 0);  // diagonal
    context->FixInputPort(3, Rows(s));
    Vector xdot = Vector::Zero(10);
    plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 10));
    const double l = 0.04, inertia = 5e-5;
    if (along_y) {
      CHECK(xdot[BoltOnSurface::kVy] > 0);
      CHECK(xdot[BoltOnSurface::kTiltRateX] ==
            Approx(-l * 0.1 * xdot[BoltOnSurface::kVy] / inertia));  // F_y = m a_y, m = 0.1
    } else {
      CHECK(xdot[BoltOnSurface::kVx] > 0);
      CHECK(xdot[BoltOnSurface::kTiltRateY] ==
            Approx(l * 0.1 * xdot[BoltOnSurface::kVx] / inertia));
    }
    // Let it move for 5 ms: the tip (output tip_position) ahead of the grasp centre along the push.
    Simulator sim(plant, nullptr, Tight());
    Context& c = sim.get_mutable_context();
    c.FixInputPort(0, Vector(Eigen::Vector2d::Zero()));
    c.FixInputPort(1, Vector::Constant(1, 0.0));
    c.FixInputPort(2, Vector::Constant(1, 10.0));
    c.FixInputPort(3, Rows(s));
    sim.AdvanceTo(5e-3);
    const ConstVectorView tip = plant.get_output_port("tip_position").Eval(sim.get_context());
    const ConstVectorView centre = plant.get_output_port("position").Eval(sim.get_context());
    const ConstVectorView tilt = plant.get_output_port("tilt").Eval(sim.get_context());
    if (along_y) {
      CHECK(tip[1] - centre[1] > 0);
      CHECK(tilt[0] < 0);
      CHECK(tip[1] - centre[1] == Approx(-l * std::sin(tilt[0])));  // -L theta_x, small
    } else {
      CHECK(tip[0] - centre[0] > 0);
      CHECK(tilt[1] > 0);
      CHECK(tip[0] - centre[0] == Approx(l * std::sin(tilt[1])));  // L theta_y, small
    }
  }
}

TEST_CASE("the tilting bolt feels the hole at its tip and a tilted bolt does not drop in") {
  BoltOnSurfaceOptions o = TiltOptions();  // hole at the origin, groove at 0 rad
  BoltOnSurface plant(o);
  auto context = plant.CreateDefaultContext();
  const double f = 10, c_z = 200, l = 0.04, a = o.contact.hole_radius;
  context->FixInputPort(0, Vector(Eigen::Vector2d::Zero()));
  context->FixInputPort(1, Vector::Constant(1, 0.0));
  context->FixInputPort(2, Vector::Constant(1, f));
  context->FixInputPort(3, Rows(AboutPointOnAxis(500, 0.1, 0)));
  Vector x0 = Vector::Zero(10), xdot = Vector::Zero(10);
  SECTION("grasp centre over the hole, tip 1 mm off it by the tilt: eq 19 at r = 1 mm") {
    x0[BoltOnSurface::kTiltY] = std::asin(1e-3 / l);  // L sin theta_y = 1 mm along +x
    context->SetContinuousState(x0);
    const double r = 1e-3;
    CHECK(plant.get_output_port("force").Eval(*context)[0] ==
          Approx(f / a * std::sqrt(r * (2 * a - r))));
    plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 10));
    CHECK(xdot[BoltOnSurface::kDepth] == 0.0);  // not centred
    // ... and the same tip position reached by translation (x = 1 mm, no tilt) feels the same.
    x0[BoltOnSurface::kTiltY] = 0;
    x0[BoltOnSurface::kX] = r;
    context->SetContinuousState(x0);
    CHECK(plant.get_output_port("force").Eval(*context)[0] ==
          Approx(f / a * std::sqrt(r * (2 * a - r))));
  }
  SECTION("tip centred, groove aligned: in at upright(theta) F / c_z") {
    // The tilt moves the tip; the grasp centre is moved back so that the tip stays centred.
    struct Case {
      double tilt, upright;
    };
    const double tolerance = 0.1;
    for (const Case& k :
         {Case{0, 1.0}, Case{tolerance / 2, 0.5}, Case{tolerance, 0.0}, Case{2 * tolerance, 0.0}}) {
      INFO("tilt " << k.tilt);
      const double tx = k.tilt * 0.6, ty = k.tilt * 0.8;
      x0[BoltOnSurface::kTiltX] = tx;
      x0[BoltOnSurface::kTiltY] = ty;
      x0[BoltOnSurface::kX] = -l * std::sin(ty);  // tip = (x + L sin ty, y - L cos ty sin tx)
      x0[BoltOnSurface::kY] = l * std::cos(ty) * std::sin(tx);
      context->SetContinuousState(x0);
      plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 10));
      CHECK(xdot[BoltOnSurface::kDepth] == Approx(k.upright * f / c_z).margin(1e-12));
    }
    // tilt_tolerance moves the threshold: at 0.2 rad, 0.1 rad is half way.
    context->SetNumericParameter(plant.GetParameterIndex("tilt_tolerance"), 0.2);
    plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 10));  // the last case, 0.2
    CHECK(xdot[BoltOnSurface::kDepth] == Approx(0.0).margin(1e-12));
    x0[BoltOnSurface::kTiltX] = 0.06;
    x0[BoltOnSurface::kTiltY] = 0.08;
    x0[BoltOnSurface::kX] = -l * std::sin(0.08);
    x0[BoltOnSurface::kY] = l * std::cos(0.08) * std::sin(0.06);
    context->SetContinuousState(x0);
    plant.CalcTimeDerivatives(*context, VectorView(xdot.data(), 10));
    CHECK(xdot[BoltOnSurface::kDepth] == Approx(0.5 * f / c_z).margin(1e-12));
  }
}

TEST_CASE("tilt needs the grasp stiffness input and refuses the environment inputs") {
  BoltOnSurfaceOptions o;
  o.tilt = true;
  CHECK_THROWS_AS(BoltOnSurface(o), DiagramError);
  o.grasp_stiffness_input = true;
  o.environment_force_input = true;
  CHECK_THROWS_AS(BoltOnSurface(o), DiagramError);
  o.environment_force_input = false;
  const BoltOnSurface plant(o);
  CHECK(plant.get_output_port("tilt").size() == 2);
  CHECK(plant.get_output_port("tip_position").size() == 2);
}

TEST_CASE("each tilt parameter changes the tilting bolt's run") {
  // 20 ms of the bolt on the edge of a hole 2 mm along +x (the edge pushes the tip, which tilts
  // it), centred over it after the push: each of tip_offset, tilt_inertia and tilt_tolerance
  // doubled gives another state. tilt_tolerance acts through the drop: here the tip starts
  // centred over the hole with the groove aligned and a tilt of 0.07 rad.
  const auto run = [](const std::string& name, double factor) {
    BoltOnSurfaceOptions o = TiltOptions();
    o.hole_position = Eigen::Vector2d(2e-3, 0);
    BoltOnSurface plant(o);
    Simulator sim(plant, nullptr, Tight());
    Context& c = sim.get_mutable_context();
    c.FixInputPort(0, Vector(Eigen::Vector2d::Zero()));
    c.FixInputPort(1, Vector::Constant(1, 0.0));
    c.FixInputPort(2, Vector::Constant(1, 10.0));
    c.FixInputPort(3, Rows(AboutPointOnAxis(500, 0.1, 0)));
    if (!name.empty()) {
      const ParameterIndex p = plant.GetParameterIndex(name);
      c.SetNumericParameter(p, factor * c.get_numeric_parameter_scalar(p));
    }
    Vector x0 = Vector::Zero(10);
    x0[BoltOnSurface::kTiltY] = 0.07;
    x0[BoltOnSurface::kX] =
        2e-3 - c.get_numeric_parameter_scalar(plant.GetParameterIndex("tip_offset")) *
                   std::sin(0.07);  // the tip over the hole centre
    c.SetContinuousState(x0);
    sim.AdvanceTo(0.02);
    return Vector(sim.get_context().get_continuous_state());
  };
  const Vector base = run("", 1);
  for (const char* name : {"tip_offset", "tilt_inertia", "tilt_tolerance"}) {
    INFO(name);
    CHECK((run(name, 2) - base).norm() > 1e-9);
  }
}
