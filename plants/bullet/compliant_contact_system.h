// CompliantContactSystem: the base of the leaf systems that turn Bullet contact points into forces
// with the compliant contact law (compliant_contact.h). It declares the law's four parameters,
// with their units and ranges, and reads them back from a Context, so that every contact block
// exposes the same names.
#pragma once

#include "framework/leaf_system.h"
#include "plants/bullet/compliant_contact.h"

namespace handsim {

class CompliantContactSystem : public LeafSystem {
 public:
  /// The law's parameters as set in `context`.
  CompliantContactParameters GetLaw(const Context& context) const;

 protected:
  /// Declares "stiffness" [N/m] (0, 1e12], "damping" [N*s/m] [0, 1e9], "friction_coefficient"
  /// [1] [0, 10] and "slip_velocity" [m/s] (0, 10], with `law` as their defaults.
  void DeclareContactLawParameters(const CompliantContactParameters& law);

 private:
  ParameterIndex stiffness_, damping_, friction_, slip_speed_;
};

}  // namespace handsim
