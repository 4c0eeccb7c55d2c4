#include "plants/berul/grasped_object.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "framework/check.h"

namespace handsim {
namespace {

// x^n for x > 0; the exponents of the factory objects (linear, Hertz) without std::pow, which
// was most of the contact law's time. x * sqrt(x) is within an ulp or so of pow(x, 1.5).
double Power(double x, double n) {
  if (n == 1.0) return x;
  if (n == 1.5) return x * std::sqrt(x);
  if (n == 2.0) return x * x;
  return std::pow(x, n);
}

}  // namespace

double ContactForce(const GraspedObjectParameters& p, double delta, double delta_dot) {
  if (!(delta > 0)) return 0.0;
  const double elastic =
      p.stiffness * p.reference_penetration * Power(delta / p.reference_penetration, p.exponent);
  // Hunt-Crossley: damping scales with the elastic force, so it vanishes at first touch; the
  // clamp keeps a fast-withdrawing finger from being pulled in (a contact only pushes).
  return std::max(0.0, elastic * (1.0 + p.damping * delta_dot));
}

double StaticPenetration(const GraspedObjectParameters& p, double force) {
  if (!(force > 0)) return 0.0;
  return p.reference_penetration *
         std::pow(force / (p.stiffness * p.reference_penetration), 1.0 / p.exponent);
}

GraspedObject::GraspedObject(const GraspedObjectParameters& p) {
  HANDSIM_THROW_UNLESS(p.radius > 0 && p.radius <= 1, *this,
                       "parameter 'radius' must be in (0, 1] m, not " + FormatNumber(p.radius));
  HANDSIM_THROW_UNLESS(
      p.pad_radius >= 0 && p.pad_radius <= 0.1, *this,
      "parameter 'pad_radius' must be in [0, 0.1] m, not " + FormatNumber(p.pad_radius));
  HANDSIM_THROW_UNLESS(
      p.stiffness > 0 && p.stiffness <= 1e8, *this,
      "parameter 'stiffness' must be in (0, 1e8] N/m, not " + FormatNumber(p.stiffness));
  HANDSIM_THROW_UNLESS(p.reference_penetration > 0 && p.reference_penetration <= 0.1, *this,
                       "parameter 'reference_penetration' must be in (0, 0.1] m, not " +
                           FormatNumber(p.reference_penetration));
  // n < 1 would give an infinite slope at first touch (a stiff, ill-posed start of contact).
  HANDSIM_THROW_UNLESS(p.exponent >= 1 && p.exponent <= 3, *this,
                       "parameter 'exponent' must be in [1, 3], not " + FormatNumber(p.exponent));
  HANDSIM_THROW_UNLESS(
      p.damping >= 0 && p.damping <= 1e4, *this,
      "parameter 'damping' must be in [0, 1e4] s/m, not " + FormatNumber(p.damping));
  radius_ = DeclarePositiveParameter("radius", p.radius, "m", "radius R of the sphere", 1.0);
  pad_radius_ = DeclareNumericParameter("pad_radius", p.pad_radius, "m", 0.0, 0.1,
                                        "radius of the fingertip pad; touch at r = R + pad");
  stiffness_ = DeclarePositiveParameter("stiffness", p.stiffness, "N/m",
                                        "static secant stiffness F/delta at delta_ref", 1e8);
  reference_penetration_ =
      DeclarePositiveParameter("reference_penetration", p.reference_penetration, "m",
                               "penetration delta_ref at which stiffness is given", 0.1);
  exponent_ = DeclareNumericParameter("exponent", p.exponent, "1", 1.0, 3.0,
                                      "n in F ~ delta^n (1.5 Hertz, 1 linear)");
  damping_ = DeclareNumericParameter("damping", p.damping, "s/m", 0.0, 1e4,
                                     "Hunt-Crossley d in F = F_el (1 + d delta_dot)");
  DeclareVectorInputPort("r", 1);
  DeclareVectorInputPort("r_dot", 1);
  DeclareVectorOutputPort("force", 1, &GraspedObject::CalcForce, DependsOn::AllInputs());
}

GraspedObjectParameters GraspedObject::GetParameters(const Context& context) const {
  GraspedObjectParameters p;
  p.radius = context.get_numeric_parameter_scalar(radius_);
  p.pad_radius = context.get_numeric_parameter_scalar(pad_radius_);
  p.stiffness = context.get_numeric_parameter_scalar(stiffness_);
  p.reference_penetration = context.get_numeric_parameter_scalar(reference_penetration_);
  p.exponent = context.get_numeric_parameter_scalar(exponent_);
  p.damping = context.get_numeric_parameter_scalar(damping_);
  return p;
}

void GraspedObject::CalcForce(const Context& context, VectorView y) const {
  const GraspedObjectParameters p = GetParameters(context);
  const double r = EvalVectorInput(context, InputPortIndex{0})[0];
  const double r_dot = EvalVectorInput(context, InputPortIndex{1})[0];
  y[0] = ContactForce(p, p.radius + p.pad_radius - r, -r_dot);
}

// Stiffness values are chosen (paper 003 gives none), to the orders of magnitude of such objects
// at ~1 mm penetration by an 8 mm pad. Damping from a restitution coefficient e at an impact
// speed v ~ 0.05 m/s (a closing finger), by the Hunt-Crossley relation d ~ 3 (1 - e) / (2 v).

GraspedObjectParameters RubberBallParameters() {
  GraspedObjectParameters p;
  p.radius = 0.04;
  // Hertz for an 8 mm pad on a 40 mm ball: k(1 mm) = (4/3) E* sqrt(R_eff * 1 mm) with R_eff =
  // 6.7 mm gives 1e4 N/m for E* ~ 3 MPa, i.e. a hard rubber of E ~ 2 MPa (nu = 0.5).
  p.stiffness = 1e4;
  p.exponent = 1.5;
  p.damping = 6.0;  // e ~ 0.8: a lively rubber
  return p;
}

GraspedObjectParameters SpongyBallParameters() {
  GraspedObjectParameters p;
  p.radius = 0.03;
  // A foam an order softer than the rubber (E* ~ 0.3 MPa with R_eff = 6.3 mm), still an elastic
  // solid at small strain: Hertzian.
  p.stiffness = 1e3;
  p.exponent = 1.5;
  p.damping = 18.0;  // e ~ 0.4: foam dissipates much
  return p;
}

GraspedObjectParameters BalloonParameters() {
  GraspedObjectParameters p;
  p.radius = 0.035;
  // A pressurised membrane: F ~ p_gauge * contact area ~ 2 pi R_eff p_gauge delta, linear in delta;
  // 1e2 N/m is a lightly inflated balloon (p_gauge of a few kPa).
  p.stiffness = 1e2;
  p.exponent = 1.0;
  p.damping = 12.0;  // e ~ 0.6
  return p;
}

}  // namespace handsim
