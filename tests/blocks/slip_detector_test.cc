// Paper 002's slip test (SlipDetector) at the friction cone's edge: a contact force whose
// tangential part is mu f_z (1 -/+ 1e-9) sticks / slips, in any axes, for each fingertip on its
// own, and mu is the parameter's.
#include "blocks/sensors/slip_detector.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace handsim;

namespace {

// A force of normal component fn along the unit n with tangential part t fn along a unit
// direction perpendicular to n.
Vector ConeForce(const Eigen::Vector3d& n, double fn, double t) {
  const Eigen::Vector3d tangent = n.unitOrthogonal();
  return Vector(fn * n + t * fn * tangent);
}

}  // namespace

TEST_CASE("a fingertip slips exactly past the friction cone's edge, sqrt(fx^2 + fy^2) > mu fz") {
  SlipDetector detector({"thumb", "index"});
  auto context = detector.CreateDefaultContext();
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double fn = 2.5, mu = 0.9;
  for (const double ratio : {1 - 1e-9, 1 + 1e-9}) {
    INFO("tangential / (mu f_z) = " << ratio);
    context->FixInputPort(0, ConeForce(n, fn, mu * ratio));
    context->FixInputPort(1, Vector::Constant(1, fn));
    context->FixInputPort(2, ConeForce(n, fn, 0.2));  // the index finger well inside the cone
    context->FixInputPort(3, Vector::Constant(1, fn));
    const bool slips = ratio > 1;
    CHECK(detector.get_output_port("slip_thumb").Eval(*context)[0] == (slips ? 1 : 0));
    CHECK(detector.get_output_port("slip_index").Eval(*context)[0] == 0);
    CHECK(detector.get_output_port("any_slip").Eval(*context)[0] == (slips ? 1 : 0));
  }
  // mu is the parameter's: at mu = 0.5 a tangential ratio of 0.6 slips.
  context->SetNumericParameter(detector.GetParameterIndex("friction_coefficient"), 0.5);
  context->FixInputPort(0, ConeForce(n, fn, 0.6));
  CHECK(detector.get_output_port("slip_thumb").Eval(*context)[0] == 1);
  // No contact, no force: no slip.
  context->FixInputPort(0, Vector::Zero(3));
  context->FixInputPort(1, Vector::Zero(1));
  CHECK(detector.get_output_port("slip_thumb").Eval(*context)[0] == 0);
}
