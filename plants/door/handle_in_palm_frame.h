// HandleInPalmFrame: paper 001's door handle bar as the hand sees it when the hand is simulated
// with its full dynamics (RigidBodyTreePlant, fixed base = the palm). The arm (the LWR in position
// control, far stiffer than the fingers) moves the palm along the pull by a prescribed stroke
// (PalmStroke); in the palm's frame the bar then moves the other way, by the door's opening less
// the palm's travel. The palm's frame is inertial while the palm moves at constant speed; at the
// stroke's start and end the speed steps, and the fingers (0.065 kg each) feel that as one
// impulse of 0.065 kg * 0.05 m/s, which the series elastic joints absorb.
#pragma once

#include <Eigen/Dense>

#include "framework/leaf_system.h"
#include "plants/door/palm_stroke.h"

namespace handsim {

struct HandleInPalmFrameOptions {
  /// The bar's axis at the grasp with the door shut [m] (palm frame); the bar lies along y.
  Eigen::Vector3d bar_centre = Eigen::Vector3d::Zero();
  PalmStroke stroke;  ///< the pull (its try_duration fixed at construction)
};

class HandleInPalmFrame final : public LeafSystem {
 public:
  /// Input "handle" (2) [m, m/s] (HingedMagneticDoor's output). Outputs "pose" (7) [m; w, x, y,
  /// z] of the bar in the palm's frame (its axis, a cylinder's z, turned onto y), "velocity" (6)
  /// [m/s, rad/s], "palm" (1) [m] the palm's travel. Parameters "pull_speed" [m/s], "stroke" [m],
  /// "settle_time" [s]. Throws DiagramError for a stroke that does not fit in a try.
  explicit HandleInPalmFrame(const HandleInPalmFrameOptions& options);

  PalmStroke Stroke(const Context& context) const;

 private:
  void CalcPose(const Context& context, VectorView y) const;
  void CalcVelocity(const Context& context, VectorView y) const;
  void CalcPalm(const Context& context, VectorView y) const;
  double NextKink(const Context& context, double t) const;

  Eigen::Vector3d centre_;
  double try_duration_;
  ParameterIndex speed_, stroke_, settle_;
};

}  // namespace handsim
