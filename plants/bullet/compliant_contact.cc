#include "plants/bullet/compliant_contact.h"

#include <algorithm>
#include <cmath>

#include "framework/check.h"
#include "framework/types.h"

namespace handsim {

ContactForce CompliantContactForce(const ContactPoint& contact,
                                   const Eigen::Vector3d& relative_velocity,
                                   const CompliantContactParameters& p) {
  ContactForce out;
  const Eigen::Vector3d& n = contact.normal;
  const double approach = relative_velocity.dot(n);  // < 0 while the bodies close in
  out.normal_force = std::max(0.0, p.stiffness * contact.depth - p.damping * approach);
  const Eigen::Vector3d slip = relative_velocity - approach * n;
  const double scale =
      p.friction * out.normal_force / std::sqrt(slip.squaredNorm() + p.slip_speed * p.slip_speed);
  out.force = out.normal_force * n - scale * slip;
  return out;
}

void ValidateCompliantContactParameters(const CompliantContactParameters& p,
                                        const std::string& owner) {
  const auto check = [&](const char* name, double value, bool ok, const char* allowed) {
    HANDSIM_THROW_UNLESS(ok, owner,
                         std::string("contact parameter ") + name + " = " + FormatNumber(value) +
                             " is not allowed: it must be " + allowed);
  };
  check("stiffness", p.stiffness, std::isfinite(p.stiffness) && p.stiffness > 0, "> 0 [N/m]");
  check("damping", p.damping, std::isfinite(p.damping) && p.damping >= 0, ">= 0 [N*s/m]");
  check("friction", p.friction, std::isfinite(p.friction) && p.friction >= 0, ">= 0 [1]");
  check("slip_speed", p.slip_speed, std::isfinite(p.slip_speed) && p.slip_speed > 0, "> 0 [m/s]");
}

}  // namespace handsim
