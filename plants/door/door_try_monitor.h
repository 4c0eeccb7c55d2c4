// DoorTryMonitor: the outcome of each of paper 001's door tries when the hand is simulated with
// its full dynamics: a hooked finger slips off when its tip's centre passes the bar's equator
// (the plane through the bar's axis normal to the pull); the try succeeds when the handle has
// moved `open_distance` before that. The same rule as HandleGrasp's, read from the hand plant's
// fingertip positions in the palm's frame.
#pragma once

#include <string>
#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

struct DoorTryMonitorOptions {
  std::vector<std::string> hooked;  ///< the hooked fingertips' links: an input each
  double bar_x = 0;                 ///< the bar's axis along the pull at the grasp [m] (palm frame)
  double try_duration = 2.5;        ///< [s], > 0: the flags reset at each multiple
  double open_distance = 0.01;      ///< [m], > 0 (parameter)
};

class DoorTryMonitor final : public LeafSystem {
 public:
  /// Inputs "handle" (2) [m, m/s], "palm" (1) [m] (the palm's travel along the pull), and
  /// "<link>_position" (3) [m] per hooked fingertip, palm frame. Outputs "outcome" (2) this try's
  /// (opened, slipped), "succeeded" (1) the last finished try's success (held through the next),
  /// "hook_margin" (1) [m] the smallest distance of a hooked tip's centre before the equator.
  /// Parameter "open_distance" [m].
  explicit DoorTryMonitor(const DoorTryMonitorOptions& options);

 private:
  double HookMargin(const Context& context) const;
  double SlipGuard(const Context& context) const { return -HookMargin(context); }
  double OpenGuard(const Context& context) const;
  void OnSlip(const Context& context, State* state) const;
  void OnOpen(const Context& context, State* state) const;
  void StartTry(const Context& context, State* state) const;
  void CalcOutcome(const Context& context, VectorView y) const;
  void CalcSucceeded(const Context& context, VectorView y) const;
  void CalcHookMargin(const Context& context, VectorView y) const;

  int n_hooked_;
  double bar_x_;
  ParameterIndex open_;
};

}  // namespace handsim
