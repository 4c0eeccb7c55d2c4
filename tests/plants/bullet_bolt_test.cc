// The grooved bolt and keyed plate of paper 000 from Bullet contact geometry: size checks, the
// plate's convex pieces against a direct point-in-region predicate, the key's alignment window
// against its hand-computed angle, insertion only with the key aligned, and the pressing force
// map against eq 20 (our own few-line copy of the errata's formula, not the analytic block).
#include <catch2/catch.hpp>
#include <cmath>
#include <tuple>

#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/bullet/bullet_bolt_contact.h"

using namespace handsim;

namespace {

// Paper 000, eq 20 with the errata's eq 19: F_C on the surface (r >= a), the ellipse
// (F_C / a) sqrt(r (2a - r)) at the edge, 0 when centred. Written here so that the comparison
// does not depend on the analytic EnvironmentContactForce block.
double Eq20(double r, double a, double f_c) {
  if (r >= a) return f_c;
  if (r <= 0) return 0;
  return f_c / a * std::sqrt(r * (2 * a - r));
}

// Whether a point of the plate's top face is plate material: inside the square, outside the hole
// polygon (the regular N-gon whose edges touch the hole circle, one edge centred on +x) and
// outside the slot. Written from the geometry's definition, independently of the clipper.
bool IsPlate(const BoltPlateGeometry& g, const Eigen::Vector2d& p) {
  if (std::abs(p.x()) > g.plate_half_width || std::abs(p.y()) > g.plate_half_width) return false;
  bool in_hole = true;
  for (int i = 0; i < g.segments; ++i) {
    const double a = 2 * M_PI * i / g.segments;
    if (std::cos(a) * p.x() + std::sin(a) * p.y() > g.hole_radius) in_hole = false;
  }
  const bool in_slot =
      p.x() >= 0 && p.x() <= g.hole_radius + g.slot_depth && std::abs(p.y()) <= 0.5 * g.slot_width;
  return !in_hole && !in_slot;
}

// Whether p lies strictly inside the footprint of a prism piece (its vertices come in top/bottom
// pairs; the footprint is their convex polygon, in either winding).
int CountPiecesAt(const Shape& plate, const Eigen::Vector2d& p) {
  int count = 0;
  for (const ShapePiece& piece : plate.pieces) {
    std::vector<Eigen::Vector2d> poly;
    for (size_t k = 0; k < piece.vertices.size(); k += 2)
      poly.emplace_back(piece.vertices[k].x(), piece.vertices[k].y());
    int positive = 0, negative = 0;
    for (size_t k = 0; k < poly.size(); ++k) {
      const Eigen::Vector2d e = poly[(k + 1) % poly.size()] - poly[k];
      const Eigen::Vector2d d = p - poly[k];
      const double cross = e.x() * d.y() - e.y() * d.x();
      if (cross > 1e-12) ++positive;
      if (cross < -1e-12) ++negative;
    }
    if (positive == static_cast<int>(poly.size()) || negative == static_cast<int>(poly.size()))
      ++count;
  }
  return count;
}

CompliantContactParameters Law() {
  CompliantContactParameters law;
  law.stiffness = 1e5;
  law.damping = 20;
  law.friction = 0.3;
  law.slip_speed = 1e-4;
  return law;
}

}  // namespace

TEST_CASE("bad bolt and plate sizes are refused with a message naming the size") {
  const auto refused = [](auto change, const char* words) {
    BoltPlateGeometry g;
    change(g);
    CHECK_THROWS_WITH(BulletBoltContact(g), Catch::Contains(words));
  };
  refused([](BoltPlateGeometry& g) { g.bolt_radius = 0; }, "bolt_radius");
  refused([](BoltPlateGeometry& g) { g.bolt_length = -0.01; }, "bolt_length");
  refused([](BoltPlateGeometry& g) { g.plate_thickness = NAN; }, "plate_thickness");
  refused([](BoltPlateGeometry& g) { g.key_height = -1e-3; }, "key_height");
  refused([](BoltPlateGeometry& g) { g.key_width = 0.011; }, "narrower than the bolt");
  refused([](BoltPlateGeometry& g) { g.bolt_radius = 0.006; }, "narrower than the hole");
  refused([](BoltPlateGeometry& g) { g.slot_width = 0.0019; }, "narrower than the slot");
  refused([](BoltPlateGeometry& g) { g.slot_depth = 0.0005; }, "slot must reach beyond the key");
  refused([](BoltPlateGeometry& g) { g.key_height = 0.0004; }, "reach beyond the hole");
  refused([](BoltPlateGeometry& g) { g.plate_half_width = 0.01; }, "plate_half_width");
  refused([](BoltPlateGeometry& g) { g.segments = 4; }, "segments");
  CHECK_NOTHROW(BulletBoltContact(BoltPlateGeometry()));
}

TEST_CASE("the plate's convex pieces cover the square minus the keyed hole exactly once") {
  BoltPlateGeometry g;
  const Shape plate = MakePlateShape(g);
  CHECK(plate.pieces.size() >= static_cast<size_t>(2 * g.segments));
  int wrong = 0, samples = 0;
  // A grid offset from every symmetry line so that no sample lies on a piece boundary.
  for (int i = 0; i < 151; ++i)
    for (int j = 0; j < 151; ++j) {
      const Eigen::Vector2d p(-0.0299 + 0.0598 * (i + 0.37) / 151,
                              -0.0299 + 0.0598 * (j + 0.61) / 151);
      ++samples;
      if (CountPiecesAt(plate, p) != (IsPlate(g, p) ? 1 : 0)) ++wrong;
    }
  // And densely around the hole and slot, where the cuts are.
  for (int i = 0; i < 121; ++i)
    for (int j = 0; j < 121; ++j) {
      const Eigen::Vector2d p(-0.0081 + 0.0162 * (i + 0.29) / 121,
                              -0.0081 + 0.0162 * (j + 0.53) / 121);
      ++samples;
      if (CountPiecesAt(plate, p) != (IsPlate(g, p) ? 1 : 0)) ++wrong;
    }
  CHECK(wrong == 0);
  CHECK(samples > 30000);
  // The bolt: its cylinder and its key, reaching bolt_radius + key_height along +x.
  const Shape bolt = MakeBoltShape(g);
  REQUIRE(bolt.pieces.size() == 2);
  const ShapePiece& key = bolt.pieces[1];
  CHECK(key.pose.position.x() + key.half_extents.x() == Approx(g.key_reach()));
  CHECK(2 * key.half_extents.y() == Approx(g.key_width));
}

TEST_CASE("BulletBoltContact has the analytic block's ports") {
  BulletBoltContact pressing;
  CHECK(pressing.get_input_port("position").size() == 2);
  CHECK(pressing.get_input_port("rotation").size() == 1);
  CHECK(pressing.get_input_port("velocity").size() == 2);
  CHECK(pressing.get_output_port("force").size() == 1);
  CHECK(pressing.get_output_port("wrench").size() == 6);
  CHECK(pressing.get_output_port("height").size() == 1);
  CHECK(pressing.num_input_ports() == 3);
  BulletBoltContact height(BoltPlateGeometry(), BoltContactMode::kHeightInput);
  CHECK(height.get_input_port("height").size() == 1);
  CHECK(height.get_input_port("height_rate").size() == 1);
  CHECK(pressing.get_parameter_spec(pressing.GetParameterIndex("pressing_force")).unit == "N");
}

TEST_CASE("a centred bolt pressed with F_C stays up until the key clears the slot edge") {
  const BoltPlateGeometry g;
  const BoltPlateContact model(g);
  const CompliantContactParameters law = Law();
  const double f_c = 10;
  // Hand computation: the key's outer corner (key_reach, key_width / 2), turned by theta, must
  // stay within the slot: key_reach sin(theta) + key_width / 2 cos(theta) <= slot_width / 2.
  const double rho = std::hypot(g.key_reach(), 0.5 * g.key_width);
  const double phi = std::atan2(0.5 * g.key_width, g.key_reach());
  const double theta_max = std::asin(0.5 * g.slot_width / rho) - phi;  // 0.0503 rad
  // With a penalty contact the corner must overlap the edge by more than the resting depth
  // F_C / k before the minimal translation turns vertical: the threshold moves out by about
  // (F_C / k) / (rho cos(theta + phi)).
  const double shift = f_c / law.stiffness / (rho * std::cos(theta_max + phi));
  BoltState s;
  const auto carried = [&](double theta) {
    s.rotation = theta;
    return model.Pressed(s, f_c, law);
  };
  CHECK(carried(0).force == 0);
  CHECK(!carried(0).supported);
  CHECK(carried(0).height == -g.plate_thickness);
  CHECK(carried(0.3).force == Approx(f_c).epsilon(1e-9));
  CHECK(carried(-0.3).force == Approx(f_c).epsilon(1e-9));
  CHECK(carried(M_PI).force == Approx(f_c).epsilon(1e-9));
  double lo = 0, hi = 0.3;  // dropped at lo, carried at hi
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (carried(mid).supported ? hi : lo) = mid;
  }
  INFO("theta_max = " << theta_max << ", measured threshold " << hi << ", shift " << shift);
  CHECK(hi > theta_max);
  CHECK(hi < theta_max + 2 * shift);
  // Turning the other way gives the same window.
  CHECK(!carried(-0.9 * theta_max).supported);
  CHECK(carried(-(hi + 0.01)).supported);
}

namespace {
// A 50 g bolt pushed down by 10 N: m z'' = force - 10 N, started 0.5 mm above the plate.
class PressedBolt final : public LeafSystem {
 public:
  PressedBolt() {
    DeclareVectorInputPort("force", 1);
    DeclareContinuousState(Eigen::Vector2d(0.0005, 0));
    DeclareVectorOutputPort("height", 1, &PressedBolt::Height, DependsOn::NoInputs());
    DeclareVectorOutputPort("height_rate", 1, &PressedBolt::Rate, DependsOn::NoInputs());
  }
  void DoCalcTimeDerivatives(const Context& c, VectorView xdot) const override {
    xdot[0] = c.get_continuous_state()[1];
    xdot[1] = (EvalVectorInput(c, InputPortIndex{0})[0] - 10.0) / 0.05;
  }

 private:
  void Height(const Context& c, VectorView y) const { y[0] = c.get_continuous_state()[0]; }
  void Rate(const Context& c, VectorView y) const { y[0] = c.get_continuous_state()[1]; }
};
}  // namespace

TEST_CASE("the bolt cannot enter with the key misaligned and drops in when aligned") {
  const BoltPlateGeometry g;
  for (const double rotation : {0.0, 0.4}) {
    INFO("rotation " << rotation);
    DiagramBuilder b;
    auto* bolt = b.AddNamedSystem<PressedBolt>("bolt");
    auto* contact =
        b.AddNamedSystem<BulletBoltContact>("contact", g, BoltContactMode::kHeightInput, Law());
    auto* position = b.AddNamedSystem<Constant>("position", Vector::Zero(2), "m");
    auto* turn = b.AddNamedSystem<Constant>("rotation", rotation, "rad");
    auto* velocity = b.AddNamedSystem<Constant>("velocity", Vector::Zero(2), "m/s");
    b.Connect(*position, "y", *contact, "position");
    b.Connect(*turn, "y", *contact, "rotation");
    b.Connect(*velocity, "y", *contact, "velocity");
    b.Connect(*bolt, "height", *contact, "height");
    b.Connect(*bolt, "height_rate", *contact, "height_rate");
    b.Connect(*contact, "force", *bolt, "force");
    auto diagram = b.Build("insertion");
    // The contact layer is a fraction of a millimetre thick: an unbounded step could jump over it.
    SimulatorConfig config;
    config.max_step = 1e-4;
    Simulator sim(*diagram, nullptr, config);
    // Free fall through the 8 mm plate under 200 m/s^2 takes about 9.5 ms.
    sim.AdvanceTo(0.02);
    const Context& c = sim.get_context().GetSubsystemContext(*bolt);
    const double height = c.get_continuous_state()[0];
    if (rotation == 0) {
      CHECK(height < -g.plate_thickness);
    } else {
      // Resting on the key: a few resting depths F / k below the surface, carrying 10 N.
      CHECK(height < 0);
      CHECK(height > -3 * 10.0 / Law().stiffness);
      CHECK(contact->get_output_port("force").Eval(
                sim.get_context().GetSubsystemContext(*contact))[0] == Approx(10).epsilon(1e-3));
    }
  }
}

TEST_CASE(
    "the pressing force map agrees with eq 20 on the surface and centred but not at the edge") {
  // The bolt at rest, key aligned, pressed with F_C = 10 N, along eight radial directions;
  // eq 20 with a = the hole's diameter (paper 000: a = D_a), which for a bolt nearly as wide as
  // the hole is the offset at which the bolt first overhangs the hole.
  //
  // Measured (default geometry: bolt radius 5 mm, hole 5.5 mm, key 2 x 1 mm, slot 2.6 x 1.5 mm,
  // 32 segments; k = 1e5 N/m; bench/bullet_contact, 0.05 mm steps): Bullet's geometric contact
  // gives a step, not an ellipse. The plate carries the whole F_C wherever the bolt's footprint
  // rests on it and nothing where the aligned bolt fits the hole: the force jumps from 0 to F_C
  // within one 0.05 mm step, between r = 0.50 and 0.60 mm along most directions (the radial
  // clearance is 0.5 mm) and between 0.40 and 0.45 mm sideways (the key meets the slot's side at
  // 0.3 mm). The extra ~0.1 mm is the penalty law's: an overlap sliver narrower than the resting
  // depth F_C / k = 0.1 mm pushes sideways instead of carrying. Eq 20 instead rises smoothly from 0
  // at r = 0 to F_C at r = a = 11 mm. They agree for r >= a (both F_C, within 3e-12 N) and at r = 0
  // (both 0). In between Bullet is higher outside the drop region, by up to 7.2 N (0.72 F_C) just
  // outside it, 5.8 N at r = 1 mm, 4.3 N at 2 mm, 1.6 N at 5 mm, 0.4 N at 8 mm; inside it eq 20
  // gives up to 3.1 N where Bullet gives 0. RMS difference over 0 < r < a: 0.26 F_C uniform in r
  // (0.16 F_C weighted by area); 0.35 F_C on this test's coarser grid, whose largest difference is
  // 0.64 F_C, at r = 0.75 mm. Read with a = the hole's radius (5.5 mm, as the analytic block
  // does), the picture is the same: RMS 0.24 F_C, largest 6.0 N.
  BoltPlateGeometry g;
  const BoltPlateContact model(g);
  const double f_c = 10, a = 2 * g.hole_radius;
  const CompliantContactParameters law = Law();
  BoltState s;
  double worst_far = 0, sum_sq = 0, largest = 0;
  int edge_samples = 0;
  for (int d = 0; d < 8; ++d) {
    const double angle = 2 * M_PI * d / 8 + 0.1;
    for (const double r : {0.0, 0.25e-3, 0.75e-3, 1e-3, 2e-3, 3.5e-3, 5e-3, 7e-3, 9e-3, 10.5e-3,
                           11e-3, 12e-3, 14e-3}) {
      s.x = r * std::cos(angle);
      s.y = r * std::sin(angle);
      const double bullet = model.Pressed(s, f_c, law).force;
      const double analytic = Eq20(r, a, f_c);
      if (r >= a) worst_far = std::max(worst_far, std::abs(bullet - analytic));
      if (r == 0) CHECK(bullet == 0);
      if (r > 0 && r < a) {
        sum_sq += (bullet - analytic) * (bullet - analytic);
        ++edge_samples;
        largest = std::max(largest, bullet - analytic);
        // Outside the drop region Bullet carries F_C; inside it nothing.
        if (r >= 0.75e-3) CHECK(bullet == Approx(f_c).epsilon(1e-9));
        if (r <= 0.25e-3) CHECK(bullet == 0);
      }
    }
  }
  CHECK(worst_far < 1e-8 * f_c);  // on the surface both give F_C
  const double rms = std::sqrt(sum_sq / edge_samples);
  INFO("edge RMS difference " << rms / f_c << " F_C, largest " << largest / f_c << " F_C");
  CHECK(rms > 0.2 * f_c);  // the shapes differ at the edge: a step against an ellipse
  CHECK(largest > 0.6 * f_c);
  // The grid function gives the same numbers.
  const Matrix map = BoltForceMap(model, Vector::LinSpaced(3, -0.012, 0.012),
                                  Vector::LinSpaced(3, -0.012, 0.012), 0, f_c, law);
  CHECK(map(1, 1) == 0);
  CHECK(map(0, 0) == Approx(f_c).epsilon(1e-9));
  CHECK(map(2, 1) == Approx(f_c).epsilon(1e-9));
}

TEST_CASE("the block's outputs are the model's pressing result for every input") {
  BulletBoltContact block(BoltPlateGeometry(), BoltContactMode::kPressingForce, Law(), 12.0);
  auto context = block.CreateDefaultContext();
  const auto set = [&](double x, double y, double theta, double vx) {
    context->FixInputPort(0, Eigen::Vector2d(x, y));
    context->FixInputPort(1, Vector::Constant(1, theta));
    context->FixInputPort(2, Eigen::Vector2d(vx, 0));
  };
  for (const auto& [x, y, theta, vx] :
       {std::tuple{0.003, 0.001, 0.2, 0.01}, std::tuple{0.0, 0.0, 0.0, 0.0},
        std::tuple{0.003, 0.001, 0.2, 0.01}, std::tuple{-0.006, 0.002, 1.0, -0.02}}) {
    set(x, y, theta, vx);
    BoltState s;
    s.x = x;
    s.y = y;
    s.rotation = theta;
    s.vx = vx;
    const BoltContactResult expected = block.model().Pressed(s, 12.0, Law());
    CHECK(block.get_output_port("force").Eval(*context)[0] == expected.force);
    CHECK(Vector(block.get_output_port("wrench").Eval(*context)) == Vector(expected.wrench));
    CHECK(block.get_output_port("height").Eval(*context)[0] == expected.height);
  }
  // Friction opposes the slip: mu F_C against +x for a bolt sliding along +x on the surface.
  set(-0.008, 0.004, 0.5, 0.05);
  const ConstVectorView wrench = block.get_output_port("wrench").Eval(*context);
  CHECK(wrench[2] == Approx(12.0).epsilon(1e-9));
  CHECK(wrench[0] == Approx(-0.3 * 12.0 * 0.05 / std::hypot(0.05, 1e-4)).epsilon(1e-6));
  CHECK(std::abs(wrench[1]) < 1e-6);
}

TEST_CASE("in pressing-input mode the force input presses the bolt: F_z and mu F_z friction") {
  BulletBoltContact block(BoltPlateGeometry(), BoltContactMode::kPressingForceInput, Law());
  CHECK(block.num_input_ports() == 4);
  CHECK(block.get_input_port("pressing_force").size() == 1);
  CHECK(block.get_output_port("height").size() == 1);
  // The force comes from the input alone: no parameter to set apart from it.
  for (ParameterIndex i(0); i.value() < block.num_parameters(); ++i)
    CHECK(block.get_parameter_spec(i).name != "pressing_force");
  auto context = block.CreateDefaultContext();
  context->FixInputPort(0, Eigen::Vector2d(-0.008, 0.004));  // on the flat surface
  context->FixInputPort(1, Vector::Constant(1, 0.5));
  context->FixInputPort(2, Eigen::Vector2d(0.05, 0));
  for (double f : {12.0, 3.0}) {
    context->FixInputPort(3, Vector::Constant(1, f));
    const ConstVectorView wrench = block.get_output_port("wrench").Eval(*context);
    CHECK(wrench[2] == Approx(f).epsilon(1e-9));  // the surface carries the whole force
    CHECK(wrench[0] == Approx(-0.3 * f * 0.05 / std::hypot(0.05, 1e-4)).epsilon(1e-6));
  }
  context->FixInputPort(3, Vector::Constant(1, 0.0));  // nothing presses: no force
  CHECK(block.get_output_port("force").Eval(*context)[0] == Approx(0.0).margin(1e-6));
}
