// ProximityGrip: the grip of paper 004's teacher during the pouring task's teaching runs
// (section 5.1.3, Fig 6a-b): the teacher grasps the robot's forearm "as the robot approached the
// glass". The grip force is a function of the task's state, the distance d between a point of the
// robot and a target:
//   F(d) = F_max                                    for d <= full_distance,
//   F(d) = F_max (1 + cos(pi s)) / 2,  s = (d - full) / (start - full)  in between,
//   F(d) = 0                                        for d >= start_distance,
// a hand closing smoothly as the robot comes near. It is simulated and stands in for the human
// teacher; every setting is a parameter.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

struct ProximityGripOptions {
  double max_force = 40.0;       ///< F_max [N], [0, 500]
  double start_distance = 0.15;  ///< [m], where the hand starts to close, (full_distance, 10]
  double full_distance = 0.05;   ///< [m], from where it grips with F_max, [0, 10)
};

class ProximityGrip final : public LeafSystem {
 public:
  /// Inputs "position" (3) [m] (the robot's point) and "target" (3) [m]. Output "grip_force"
  /// (1) [N], direct feedthrough, no state. Parameters "max_force" [N], "start_distance" and
  /// "full_distance" [m] with the ranges of the options; full_distance < start_distance must hold
  /// (checked at construction and at run time, naming the block).
  explicit ProximityGrip(const ProximityGripOptions& options = {});

 private:
  void CalcGrip(const Context& context, VectorView grip) const;
  InputPortIndex position_, target_;
  ParameterIndex max_force_, start_distance_, full_distance_;
};

}  // namespace handsim
