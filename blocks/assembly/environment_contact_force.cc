#include "blocks/assembly/environment_contact_force.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "framework/check.h"

namespace handsim::assembly {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMostGrooves = 1e6;

// One check list for both overloads: `who` is the System (named by path or type) or a function.
template <typename Who>
void CheckHoleContact(const HoleContactParameters& p, const Who& who) {
  const auto not_allowed = [](const char* field, const char* allowed, double value) {
    return std::string("'") + field + "' must be " + allowed + ", not " + FormatNumber(value);
  };
  HANDSIM_THROW_UNLESS(std::isfinite(p.pressing_force) && p.pressing_force >= 0, who,
                       not_allowed("pressing_force", "finite and >= 0 N", p.pressing_force));
  HANDSIM_THROW_UNLESS(std::isfinite(p.hole_radius) && p.hole_radius > 0, who,
                       not_allowed("hole_radius", "finite and > 0 m", p.hole_radius));
  HANDSIM_THROW_UNLESS(
      std::isfinite(p.friction_coefficient) && p.friction_coefficient >= 0, who,
      not_allowed("friction_coefficient", "finite and >= 0", p.friction_coefficient));
  HANDSIM_THROW_UNLESS(
      p.centring_tolerance > 0 && p.centring_tolerance <= p.hole_radius, who,
      not_allowed("centring_tolerance", "in (0, hole_radius] m", p.centring_tolerance));
  HANDSIM_THROW_UNLESS(p.groove_count >= 1 && p.groove_count <= kMostGrooves, who,
                       not_allowed("groove_count", "in [1, 1e6]", p.groove_count));
  HANDSIM_THROW_UNLESS(std::isfinite(p.groove_angle), who,
                       not_allowed("groove_angle", "finite (rad)", p.groove_angle));
  // Beyond half the groove period the ramp would never reach F_C: no misalignment is larger.
  HANDSIM_THROW_UNLESS(
      p.alignment_tolerance > 0 && p.alignment_tolerance <= kPi / p.groove_count, who,
      not_allowed("alignment_tolerance", "in (0, pi / groove_count] rad", p.alignment_tolerance));
  HANDSIM_THROW_UNLESS(std::isfinite(p.slip_velocity) && p.slip_velocity > 0, who,
                       not_allowed("slip_velocity", "finite and > 0 m/s", p.slip_velocity));
}

}  // namespace

void CheckHoleContactParameters(const HoleContactParameters& p, const System& who) {
  CheckHoleContact(p, who);
}

void CheckHoleContactParameters(const HoleContactParameters& p, std::string_view who) {
  CheckHoleContact(p, who);
}

double EdgeContactForce(double pressing_force, double hole_radius, double r) {
  if (r >= hole_radius) return pressing_force;
  if (r <= 0) return 0.0;
  // The errata's eq 19: the ellipse (a - r)^2 / a^2 + z^2 / b^2 = 1 solved for z >= 0 gives
  // z = (b / a) sqrt(a^2 - (a - r)^2) = (b / a) sqrt(r (2a - r)). The printed
  // (b / a) r sqrt(2a + r) is not on the ellipse and exceeds F_C before r reaches a.
  return pressing_force / hole_radius * std::sqrt(r * (2 * hole_radius - r));
}

double EdgeSlope(double hole_radius, double edge_depth, double r) {
  if (r >= hole_radius) return 0.0;
  if (r <= 0) return std::numeric_limits<double>::infinity();
  // The gradient of (a - r)^2 / a^2 + z^2 / h^2 is (-2 (a - r) / a^2, 2 z / h^2): radial over
  // axial, with z = (h / a) sqrt(r (2a - r)), is (h / a) (a - r) / sqrt(r (2a - r)).
  return edge_depth / hole_radius * (hole_radius - r) / std::sqrt(r * (2 * hole_radius - r));
}

double GrooveMisalignment(double rotation, double groove_angle, int groove_count) {
  const double period = 2 * kPi / std::max(groove_count, 1);
  const double d = rotation - groove_angle;
  return d - period * std::floor(d / period + 0.5);
}

double SmoothStep(double u) {
  if (u <= 0) return 0.0;
  if (u >= 1) return 1.0;
  return u * u * (3 - 2 * u);
}

double NormalContactForce(const HoleContactParameters& p, double x, double y, double rotation) {
  const double r = std::hypot(x, y);
  const double edge = EdgeContactForce(p.pressing_force, p.hole_radius, r);
  if (r >= p.centring_tolerance) return edge;
  const double centred = 1.0 - SmoothStep(r / p.centring_tolerance);
  const double delta = GrooveMisalignment(rotation, p.groove_angle, p.groove_count);
  const double misaligned = SmoothStep(std::abs(delta) / p.alignment_tolerance);
  return edge + (p.pressing_force - edge) * centred * misaligned;
}

Wrench ContactWrench(double normal_force, double friction_coefficient,
                     const Eigen::Vector2d& velocity, double slip_velocity) {
  const double scale =
      -friction_coefficient * normal_force / std::max(velocity.norm(), slip_velocity);
  Wrench w = Wrench::Zero();
  w[0] = scale * velocity.x();
  w[1] = scale * velocity.y();
  w[2] = normal_force;
  return w;
}

Wrench PaperContactWrench(double normal_force, double friction_coefficient) {
  Wrench w = Wrench::Zero();
  w[1] = -friction_coefficient * normal_force;
  w[2] = normal_force;
  return w;
}

EnvironmentContactForce::EnvironmentContactForce(const HoleContactParameters& p) {
  CheckHoleContactParameters(p, *this);
  pressing_force_ = DeclareNumericParameter("pressing_force", p.pressing_force, "N", 0.0, kInfinity,
                                            "F_C: normal force on the flat surface");
  hole_radius_ = DeclarePositiveParameter("hole_radius", p.hole_radius, "m",
                                          "a: radius over which the force drops to 0");
  friction_coefficient_ =
      DeclareNumericParameter("friction_coefficient", p.friction_coefficient, "1", 0.0, kInfinity,
                              "mu: Coulomb friction coefficient bolt/surface");
  centring_tolerance_ = DeclarePositiveParameter("centring_tolerance", p.centring_tolerance, "m",
                                                 "the bolt is centred for r below this");
  groove_count_ =
      DeclareNumericParameter("groove_count", p.groove_count, "1", 1.0, kMostGrooves,
                              "grooves around the bolt (period 2 pi / n); the fraction is ignored");
  groove_angle_ = DeclareNumericParameter("groove_angle", p.groove_angle, "rad", -kInfinity,
                                          kInfinity, "bolt rotation at which the grooves match");
  alignment_tolerance_ =
      DeclarePositiveParameter("alignment_tolerance", p.alignment_tolerance, "rad",
                               "misalignment over which the groove force ramps to F_C", kPi);
  slip_velocity_ = DeclarePositiveParameter("slip_velocity", p.slip_velocity, "m/s",
                                            "friction regularisation speed");
  DeclareVectorInputPort("position", 2);
  DeclareVectorInputPort("rotation", 1);
  DeclareVectorInputPort("velocity", 2);
  DeclareVectorOutputPort("force", 1, &EnvironmentContactForce::CalcForce,
                          DependsOn::Inputs({"position", "rotation"}));
  DeclareVectorOutputPort("wrench", 6, &EnvironmentContactForce::CalcWrench);
  DeclareVectorOutputPort("centred", 1, &EnvironmentContactForce::CalcCentred,
                          DependsOn::Inputs({"position"}));
}

HoleContactParameters EnvironmentContactForce::GetParameters(const Context& context) const {
  const auto param = [&context](ParameterIndex index) {
    return context.get_numeric_parameter_scalar(index);
  };
  HoleContactParameters p;
  p.pressing_force = param(pressing_force_);
  p.hole_radius = param(hole_radius_);
  p.friction_coefficient = param(friction_coefficient_);
  p.centring_tolerance = param(centring_tolerance_);
  p.groove_count = static_cast<int>(param(groove_count_));
  p.groove_angle = param(groove_angle_);
  p.alignment_tolerance = param(alignment_tolerance_);
  p.slip_velocity = param(slip_velocity_);
  return p;
}

double EnvironmentContactForce::ForceAt(const Context& context,
                                        const HoleContactParameters& p) const {
  const ConstVectorView position = EvalVectorInput(context, InputPortIndex{0});
  return NormalContactForce(p, position[0], position[1],
                            EvalVectorInput(context, InputPortIndex{1})[0]);
}

void EnvironmentContactForce::CalcForce(const Context& context, VectorView y) const {
  y[0] = ForceAt(context, GetParameters(context));
}

void EnvironmentContactForce::CalcWrench(const Context& context, VectorView y) const {
  const HoleContactParameters p = GetParameters(context);
  const ConstVectorView v = EvalVectorInput(context, InputPortIndex{2});
  y = ContactWrench(ForceAt(context, p), p.friction_coefficient, Eigen::Vector2d(v[0], v[1]),
                    p.slip_velocity);
}

void EnvironmentContactForce::CalcCentred(const Context& context, VectorView y) const {
  const ConstVectorView position = EvalVectorInput(context, InputPortIndex{0});
  const double r = std::hypot(position[0], position[1]);
  y[0] = r < context.get_numeric_parameter_scalar(centring_tolerance_) ? 1.0 : 0.0;
}

}  // namespace handsim::assembly
