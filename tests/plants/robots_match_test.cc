// Paper 004's match (MatchStrike) against hand computations: the normal force k delta along the
// surface's normal, the friction mu F_n against the sliding, a stroke at constant speed and force
// that lights the match after ignition_distance / v (to the sample), a press above break_force
// that breaks it and removes the contact, a stroke below light_force that never lights it, and
// Table 1's classes from the two flags.
#include <catch2/catch.hpp>
#include <cmath>

#include "blocks/sources/constant.h"
#include "framework/diagram_builder.h"
#include "framework/simulator.h"
#include "plants/robots/match_strike.h"

using namespace handsim;

namespace {

// A surface tilted about x (a box lying at an angle), so that no axis is special.
MatchStrikeOptions Tilted() {
  MatchStrikeOptions o;
  o.surface_point = Eigen::Vector3d(0.1, 0.2, 0.3);
  o.surface_normal = Eigen::Vector3d(0, std::sin(0.4), std::cos(0.4));
  return o;
}

// The head held at `depth` [m] inside the surface, sliding along it at `speed` [m/s]; returns
// the condition after `duration` [s].
Vector Stroke(const MatchStrikeOptions& o, double depth, double speed, double duration) {
  const Eigen::Vector3d n = o.surface_normal.normalized();
  const Eigen::Vector3d along = Eigen::Vector3d::UnitX();  // in the surface (n has no x)
  DiagramBuilder b;
  auto* match = b.AddNamedSystem<MatchStrike>("match", o);
  // The head's position only enters through its depth, which stays constant while it slides.
  auto* position = b.AddSystem<Constant>(Vector(o.surface_point - depth * n));
  auto* velocity = b.AddSystem<Constant>(Vector(speed * along));
  b.Connect(position->get_output_port(0), match->get_input_port("head_position"));
  b.Connect(velocity->get_output_port(0), match->get_input_port("head_velocity"));
  auto d = b.Build();
  Simulator sim(*d);
  sim.AdvanceTo(duration);
  return Vector(
      match->get_output_port("condition").Eval(sim.get_context().GetSubsystemContext(*match)));
}

}  // namespace

TEST_CASE("the match is pushed back by k delta along the normal, and rubs by mu F_n") {
  const MatchStrikeOptions o = Tilted();
  MatchStrike match(o);
  auto context = match.CreateDefaultContext();
  const Eigen::Vector3d n = o.surface_normal.normalized();
  const double depth = 2e-3;  // 1.2 N at 600 N/m
  context->FixInputPort(0, Vector(o.surface_point - depth * n));
  context->FixInputPort(1, Vector(Eigen::Vector3d(0.05, 0, 0)));  // sliding along x at 5 cm/s
  const Vector f = match.get_output_port("force").Eval(*context);
  CHECK(match.get_output_port("normal_force").Eval(*context)[0] == Approx(600 * depth));
  CHECK(f.dot(n) == Approx(600 * depth));
  CHECK(f[0] == Approx(-0.5 * 600 * depth));  // mu F_n against the sliding
  // Above the surface: nothing.
  context->FixInputPort(0, Vector(o.surface_point + 1e-3 * n));
  CHECK(match.get_output_port("force").Eval(*context).norm() == 0);
  // Pressing in at 1 cm/s adds c delta' = 0.5 * 0.01 N.
  context->FixInputPort(0, Vector(o.surface_point - depth * n));
  context->FixInputPort(1, Vector(-0.01 * n));
  CHECK(match.get_output_port("normal_force").Eval(*context)[0] == Approx(600 * depth + 0.005));
  // The box 1 mm nearer (surface_offset, along the normal): 1 mm more penetration.
  context->FixInputPort(1, Vector(Eigen::Vector3d::Zero()));
  context->SetNumericParameter(match.GetParameterIndex("surface_offset"), 1e-3);
  CHECK(match.get_output_port("normal_force").Eval(*context)[0] == Approx(600 * (depth + 1e-3)));
}

TEST_CASE("a stroke at 1.2 N lights the match after ignition_distance / v, to the sample") {
  const MatchStrikeOptions o = Tilted();
  // 5 cm/s, 50 um per 1 ms sample: 15 mm after 300 samples, the sample at t = 0.299 s.
  const Vector before = Stroke(o, 2e-3, 0.05, 0.2985);
  CHECK(before[MatchStrike::kStruck] == Approx(0.05 * 1e-3 * 299));
  CHECK(before[MatchStrike::kLit] == 0);
  const Vector after = Stroke(o, 2e-3, 0.05, 0.3005);
  CHECK(after[MatchStrike::kLit] == 1);
  CHECK(after[MatchStrike::kBroken] == 0);
  CHECK(ClassifyMatch(after[MatchStrike::kLit] != 0, false) == MatchOutcome::kLit);
}

TEST_CASE("below light_force the stroke does not count, above break_force the match breaks") {
  const MatchStrikeOptions o = Tilted();
  // 1 mm: 0.6 N < 1 N, however long it slides.
  const Vector light = Stroke(o, 1e-3, 0.05, 1.0);
  CHECK(light[MatchStrike::kStruck] == 0);
  CHECK(light[MatchStrike::kLit] == 0);
  // 5 mm: 3 N > 2.7 N, broken at the first sample, and then no force.
  const Vector hard = Stroke(o, 5e-3, 0.05, 1.0);
  CHECK(hard[MatchStrike::kBroken] == 1);
  CHECK(hard[MatchStrike::kLit] == 0);
  CHECK(ClassifyMatch(false, true) == MatchOutcome::kBroke);
  CHECK(std::string(MatchOutcomeName(MatchOutcome::kBrokeAndLit)) == "broke and was lit");
  CHECK(ClassifyMatch(true, true) == MatchOutcome::kBrokeAndLit);
  CHECK(ClassifyMatch(false, false) == MatchOutcome::kNotLit);
  // A weaker match (break_force 1.1 N) breaks at 1.2 N: the parameter is used.
  MatchStrikeOptions weak = o;
  weak.break_force = 1.1;
  CHECK(Stroke(weak, 2e-3, 0.05, 0.1)[MatchStrike::kBroken] == 1);
}
