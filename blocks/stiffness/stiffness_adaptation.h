// Paper 001's adaptation after a failed try (Fig 4, red; footnote 3 as corrected in the errata):
// the door is pulled with one stiffness target; if it does not open, the target rises and the
// hand tries again, until the door opens or the hardware's top is reached.
//  - task-oriented: the desired behaviour K_task% starts at 0 % and rises by Delta_adapt = 6 %,
//    by 1 % near the top (100 %);
//  - step-wise baseline: the common stiffness setting starts at 0.5 and rises by 0.05, by 0.01
//    near the top (1).
// "Near the top" has no width in the paper. Read here as fine_zone = one coarse step below the
// top: the zone where a coarse step could overshoot it, so that the top itself is tried (6 % and
// 0.05 by default; a parameter).
#pragma once

#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

struct AdaptationSchedule {
  double start = 0;        ///< the first try's setting
  double coarse_step = 6;  ///< > 0
  double fine_step = 1;    ///< > 0
  double top = 100;        ///< >= start
  double fine_zone = 6;    ///< >= 0: fine steps from top - fine_zone on
  /// K_task% [%]: 0, +6, +1 near 100 (paper 001, footnote 3).
  static AdaptationSchedule TaskOriented();
  /// The stiffness setting [1]: 0.5, +0.05, +0.01 near 1 (paper 001, footnote 3).
  static AdaptationSchedule StepWise();
};

/// Throws DiagramError naming `owner` and the field for a schedule outside the ranges above.
void ValidateAdaptationSchedule(const AdaptationSchedule& s, const std::string& owner);
/// The setting after `coarse` coarse and `fine` fine steps, from the counts (no rounding
/// accumulates over many tries), never above the top.
double AdaptedSetting(const AdaptationSchedule& s, int coarse, int fine);
/// Whether the step after `setting` is a fine one.
bool NextStepIsFine(const AdaptationSchedule& s, double setting);
/// Every try's setting from the start to the top, both included.
std::vector<double> AdaptationSequence(const AdaptationSchedule& s);

class StiffnessAdaptationSupervisor final : public LeafSystem {
 public:
  /// A try lasts `try_duration` [s] (> 0); at its end (t = k try_duration) the input
  /// "succeeded" (1) is read: >= 0.5 means the task was done. Then, unless done already, the
  /// setting rises to the schedule's next one, or the supervisor is done: on success, or when
  /// the top setting has failed too. Outputs, held between tries: "setting" (1) [unit], "tries"
  /// (1) the tries begun so far, "done" (1) and "succeeded" (1), each 0 or 1. Parameters of the
  /// schedule's names ("start", "coarse_step", "fine_step", "top" [unit], "fine_zone" [unit]).
  /// Throws DiagramError for a schedule or duration outside its range.
  StiffnessAdaptationSupervisor(const AdaptationSchedule& schedule, double try_duration,
                                const std::string& unit);

 private:
  void EndOfTry(const Context& context, DiscreteValues* next) const;
  void CalcOutputs(const Context& context, VectorView y) const;
  AdaptationSchedule Schedule(const Context& context) const;
  ParameterIndex start_, coarse_, fine_, top_, zone_;
};

}  // namespace handsim
