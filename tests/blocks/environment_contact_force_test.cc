// EnvironmentContactForce against paper 000's eq 17-20 (as corrected in the errata) computed by
// hand: 0 at the centre, b sqrt(3) / 2 at half the radius, F_C on the surface, continuity at
// r = a, every edge value on the ellipse of eq 17; the groove ramp at the centre and its period;
// friction opposite the velocity with magnitude mu F, and the paper's fixed torsor.
#include "blocks/assembly/environment_contact_force.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace handsim;
using namespace handsim::assembly;
using Catch::Contains;

namespace {

constexpr double kPi = std::numbers::pi;

struct Probe {
  EnvironmentContactForce block;
  std::unique_ptr<Context> context;

  explicit Probe(const HoleContactParameters& p) : block(p), context(block.CreateDefaultContext()) {
    Set(0, 0, 0, 0, 0);
  }
  void Set(double x, double y, double rotation, double vx, double vy) {
    context->FixInputPort(0, Eigen::Vector2d(x, y));
    context->FixInputPort(1, Vector::Constant(1, rotation));
    context->FixInputPort(2, Eigen::Vector2d(vx, vy));
  }
  double Force() const { return block.get_output_port("force").Eval(*context)[0]; }
  Vector Wrench() const { return block.get_output_port("wrench").Eval(*context); }
  double Centred() const { return block.get_output_port("centred").Eval(*context)[0]; }
};

HoleContactParameters Hole() {
  HoleContactParameters p;
  p.pressing_force = 12.0;  // b
  p.hole_radius = 4e-3;     // a
  p.friction_coefficient = 0.3;
  p.centring_tolerance = 1e-4;
  p.groove_count = 3;
  p.groove_angle = 0.2;
  p.alignment_tolerance = 0.04;
  p.slip_velocity = 1e-4;
  return p;
}

}  // namespace

TEST_CASE("eq 20 gives 0 at the centre, b sqrt(3)/2 at half the radius and F_C on the surface") {
  const HoleContactParameters p = Hole();
  const double a = p.hole_radius, b = p.pressing_force;
  CHECK(EdgeContactForce(b, a, 0.0) == 0.0);
  // (b / a) sqrt(a/2 * (2a - a/2)) = (b / a) sqrt(3 a^2 / 4) = b sqrt(3) / 2.
  CHECK(EdgeContactForce(b, a, a / 2) == Approx(b * std::sqrt(3.0) / 2).epsilon(1e-14));
  CHECK(EdgeContactForce(b, a, a) == b);
  CHECK(EdgeContactForce(b, a, 1.7 * a) == b);
  CHECK(EdgeContactForce(b, a, 1.0) == b);

  // The block, with the grooves aligned so that only eq 20 acts; the position split over x and y.
  Probe probe(p);
  probe.Set(0, 0, p.groove_angle, 0, 0);
  CHECK(probe.Force() == 0.0);
  probe.Set(a / 2 * std::cos(1.0), a / 2 * std::sin(1.0), p.groove_angle, 0, 0);
  CHECK(probe.Force() == Approx(b * std::sqrt(3.0) / 2).epsilon(1e-12));
  probe.Set(-3 * a, 2 * a, 1.3, 0, 0);  // on the surface the rotation does not matter
  CHECK(probe.Force() == b);
}

TEST_CASE("the edge force is continuous at r = a from both sides") {
  const double a = 4e-3, b = 12.0;
  // Left: F_z(a (1 - e)) = b sqrt(1 - e^2) = b (1 - e^2 / 2 + ...).
  for (double e : {1e-3, 1e-5, 1e-7}) {
    CHECK(EdgeContactForce(b, a, a * (1 - e)) == Approx(b * std::sqrt(1 - e * e)).epsilon(1e-12));
    CHECK(b - EdgeContactForce(b, a, a * (1 - e)) <= b * e * e);
  }
  // Right: exactly F_C.
  CHECK(EdgeContactForce(b, a, a * (1 + 1e-12)) == b);
  CHECK(EdgeContactForce(b, a, std::nextafter(a, 1.0)) == b);
  CHECK(EdgeContactForce(b, a, std::nextafter(a, 0.0)) == Approx(b).epsilon(1e-15));
}

TEST_CASE("every edge force lies on the ellipse (a - r)^2 / a^2 + F^2 / b^2 = 1 of eq 17") {
  const HoleContactParameters p = Hole();
  const double a = p.hole_radius, b = p.pressing_force;
  Probe probe(p);
  for (int k = 1; k < 40; ++k) {
    const double r = a * k / 40.0;
    const double angle = 0.37 * k;
    probe.Set(r * std::cos(angle), r * std::sin(angle), p.groove_angle, 0, 0);
    const double force = probe.Force();
    INFO("r = " << r);
    CHECK((a - r) * (a - r) / (a * a) + force * force / (b * b) == Approx(1.0).epsilon(1e-13));
    CHECK(force > 0);
    CHECK(force < b);
  }
}

TEST_CASE("a centred bolt whose grooves do not match is held up at F_C, every 2 pi / n") {
  const HoleContactParameters p = Hole();
  const double b = p.pressing_force, tol = p.alignment_tolerance, period = 2 * kPi / 3;
  Probe probe(p);
  for (int k = -2; k <= 2; ++k) {
    INFO("period " << k);
    const double aligned = p.groove_angle + k * period;
    probe.Set(0, 0, aligned, 0, 0);
    CHECK(probe.Force() == Approx(0.0).margin(1e-12));
    probe.Set(0, 0, aligned + 0.3, 0, 0);  // 0.3 rad > tol: the keys rest on the rim
    CHECK(probe.Force() == b);
    probe.Set(0, 0, aligned - tol, 0, 0);  // the end of the ramp
    CHECK(probe.Force() == Approx(b).epsilon(1e-12));
    // Half way up the ramp: SmoothStep(1/2) = 3/4 - 2/8 = 1/2.
    probe.Set(0, 0, aligned + tol / 2, 0, 0);
    CHECK(probe.Force() == Approx(b / 2).epsilon(1e-9));
    // A quarter: 3/16 - 2/64 = 5/32.
    probe.Set(0, 0, aligned - tol / 4, 0, 0);
    CHECK(probe.Force() == Approx(b * 5.0 / 32.0).epsilon(1e-9));
  }
  // The worst misalignment is half a period away from both neighbouring grooves.
  CHECK(GrooveMisalignment(p.groove_angle + period / 2 - 1e-9, p.groove_angle, 3) ==
        Approx(period / 2).epsilon(1e-8));
  CHECK(GrooveMisalignment(p.groove_angle + period / 2 + 1e-9, p.groove_angle, 3) ==
        Approx(-period / 2).epsilon(1e-8));
  CHECK(GrooveMisalignment(p.groove_angle - 7 * period + 0.01, p.groove_angle, 3) ==
        Approx(0.01).epsilon(1e-9));
}

TEST_CASE("off centre, the groove force blends into eq 20 and vanishes at the centring tolerance") {
  const HoleContactParameters p = Hole();
  const double a = p.hole_radius, b = p.pressing_force, rc = p.centring_tolerance;
  Probe probe(p);
  const double misaligned = p.groove_angle + 0.5;
  // r = rc / 2: centred weight 1 - 1/2; F = F_z + (b - F_z) / 2.
  const double r = rc / 2;
  const double fz = b / a * std::sqrt(r * (2 * a - r));
  probe.Set(0, r, misaligned, 0, 0);
  CHECK(probe.Force() == Approx(fz + (b - fz) / 2).epsilon(1e-12));
  CHECK(probe.Centred() == 1.0);
  // At and beyond rc the grooves no longer matter, and the bolt is not centred.
  const double at = b / a * std::sqrt(rc * (2 * a - rc));
  probe.Set(rc, 0, misaligned, 0, 0);
  CHECK(probe.Force() == Approx(at).epsilon(1e-12));
  CHECK(probe.Centred() == 0.0);
  // Just inside rc the force is still continuous with that value.
  probe.Set(rc * (1 - 1e-7), 0, misaligned, 0, 0);
  CHECK(probe.Force() == Approx(at).epsilon(1e-6));
}

TEST_CASE("friction opposes the sliding velocity with magnitude mu F and no moment") {
  const HoleContactParameters p = Hole();
  const double mu = p.friction_coefficient;
  Probe probe(p);
  // On the surface, sliding at 5 mm/s along (0.6, -0.8).
  probe.Set(0.01, 0, 0, 3e-3, -4e-3);
  const double force = p.pressing_force;
  Vector w = probe.Wrench();
  REQUIRE(w.size() == 6);
  CHECK(w[0] == Approx(-mu * force * 0.6).epsilon(1e-14));
  CHECK(w[1] == Approx(mu * force * 0.8).epsilon(1e-14));
  CHECK(w[2] == force);
  CHECK(w.tail(3).isZero(0.0));
  CHECK(std::hypot(w[0], w[1]) == Approx(mu * force).epsilon(1e-14));
  CHECK(w[0] * 3e-3 + w[1] * -4e-3 < 0);
  // On the edge the friction scales with the edge force.
  const double r = p.hole_radius / 2;
  probe.Set(0, -r, p.groove_angle, -1.0, 0);
  w = probe.Wrench();
  const double edge = force * std::sqrt(3.0) / 2;
  CHECK(w[2] == Approx(edge).epsilon(1e-12));
  CHECK(w[0] == Approx(mu * edge).epsilon(1e-12));
  CHECK(w[1] == 0.0);
  // Below v_eps it falls linearly: half v_eps, half the friction; at rest, none.
  probe.Set(0.01, 0, 0, 0, p.slip_velocity / 2);
  CHECK(probe.Wrench()[1] == Approx(-mu * force / 2).epsilon(1e-14));
  probe.Set(0.01, 0, 0, 0, 0);
  CHECK(probe.Wrench().head(2).isZero(0.0));
}

TEST_CASE("sliding along +y reproduces the paper's torsor (0, -mu F_C, F_C, 0, 0, 0)") {
  const double mu = 0.3, fc = 12.0;
  Wrench expected;
  expected << 0, -mu * fc, fc, 0, 0, 0;
  CHECK(PaperContactWrench(fc, mu) == expected);
  const Wrench w = ContactWrench(fc, mu, Eigen::Vector2d(0, 0.02), 1e-4);
  CHECK((w - expected).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("the contact block declares its ports and parameters and rejects bad parameters") {
  EnvironmentContactForce block;
  CHECK(block.get_input_port("position").size() == 2);
  CHECK(block.get_input_port("rotation").size() == 1);
  CHECK(block.get_input_port("velocity").size() == 2);
  CHECK(block.get_output_port("force").size() == 1);
  CHECK(block.get_output_port("wrench").size() == 6);
  CHECK(block.get_output_port("centred").size() == 1);
  CHECK(block.get_parameter_spec(block.GetParameterIndex("pressing_force")).unit == "N");
  CHECK(block.get_parameter_spec(block.GetParameterIndex("hole_radius")).unit == "m");
  CHECK(block.get_parameter_spec(block.GetParameterIndex("groove_angle")).unit == "rad");

  // A parameter changed in the context changes the force: F_C doubled on the surface.
  auto context = block.CreateDefaultContext();
  context->FixInputPort(0, Eigen::Vector2d(1.0, 0));
  context->FixInputPort(1, Vector::Zero(1));
  context->FixInputPort(2, Vector::Zero(2));
  context->SetNumericParameter(block.GetParameterIndex("pressing_force"), 20.0);
  CHECK(block.get_output_port("force").Eval(*context)[0] == 20.0);

  HoleContactParameters p;
  p.pressing_force = -1;
  CHECK_THROWS_WITH(EnvironmentContactForce(p), Contains("pressing_force"));
  p = {};
  p.groove_count = 4;
  p.alignment_tolerance = 1.0;  // > pi / 4
  CHECK_THROWS_WITH(EnvironmentContactForce(p), Contains("alignment_tolerance"));
  p = {};
  p.centring_tolerance = 2 * p.hole_radius;
  CHECK_THROWS_WITH(EnvironmentContactForce(p), Contains("centring_tolerance"));
}
