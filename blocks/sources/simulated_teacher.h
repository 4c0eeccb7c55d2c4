// SimulatedTeacher: the person of paper 004's teaching interfaces (section 4, Fig 1-3) as a
// source. Holding the robot, the teacher wiggles it -- a force A sin(phi(t)) along a direction --
// where the task should be compliant, and squeezes it with a grip force where it should be stiff.
// A schedule of phases sets each phase's wiggle frequency and grip force; the wiggle's phase
// phi(t) = 2 pi integral f dt runs on continuously across phase changes (a hand does not jump),
// and before start_time and after the last phase the teacher does nothing. It stands in for the
// paper's human demonstrations: it is simulated, and every setting is a parameter.
#pragma once

#include "framework/leaf_system.h"

namespace handsim {

struct SimulatedTeacherOptions {
  /// One entry per phase, all three the same length (>= 1): the number of phases is structural,
  /// the values are parameters. Defaults: Fig 3's 3 -> 12 -> 6 -> 1 Hz, 3 s each, no grip.
  Vector frequencies = (Vector(4) << 3.0, 12.0, 6.0, 1.0).finished();  ///< [Hz], [0, 100]
  Vector durations = Vector::Constant(4, 3.0);                         ///< [s], (0, 1e4]
  Vector grip_forces = Vector::Zero(4);                                ///< [N], [0, 500]
  double amplitude = 10.0;  ///< wiggle force amplitude A [N], [0, 500] (chosen: a gentle shake)
  Eigen::Vector3d direction{1.0, 0.0, 0.0};  ///< wiggle axis, base frame, any nonzero length
  double start_time = 0.0;                   ///< [s], [0, inf)
};

class SimulatedTeacher final : public LeafSystem {
 public:
  /// Outputs (functions of time only): "wrench" (6) [N, N*m] = [A sin(phi) u; 0] with u the unit
  /// direction, for a RigidBodyTreePlant wrench input (the force at the held frame's origin);
  /// "force" (3) [N] its force part (what a wrist force sensor reads); "grip_force" (1) [N];
  /// "frequency" (1) [Hz], the current phase's (0 outside the schedule).
  /// Parameters: "frequencies", "durations", "grip_forces" (one per phase), "amplitude",
  /// "direction" (3) [1], [-1e3, 1e3], normalised when used, "start_time". Throws DiagramError
  /// for a schedule of unequal lengths or a value outside its range (and at run time for a zero
  /// direction), naming the block and parameter.
  explicit SimulatedTeacher(const SimulatedTeacherOptions& options = {});

  int num_phases() const { return phases_; }

 private:
  void CalcAll(const Context& context, VectorView all) const;
  double NextDiscontinuityAfter(const Context& context, double t) const;
  int phases_;
  ParameterIndex frequencies_, durations_, grip_forces_, amplitude_, direction_, start_time_;
};

}  // namespace handsim
