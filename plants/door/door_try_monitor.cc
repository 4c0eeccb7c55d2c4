#include "plants/door/door_try_monitor.h"

#include <algorithm>
#include <cmath>

namespace handsim {

namespace {
constexpr int kOpened = 0, kSlipped = 1, kSucceeded = 2;
}  // namespace

DoorTryMonitor::DoorTryMonitor(const DoorTryMonitorOptions& o)
    : n_hooked_(static_cast<int>(o.hooked.size())), bar_x_(o.bar_x) {
  if (n_hooked_ < 1) throw DiagramError("DoorTryMonitor: option 'hooked' is empty");
  if (!(o.try_duration > 0) || !std::isfinite(o.try_duration))
    throw DiagramError("DoorTryMonitor: option 'try_duration' must be finite and > 0");
  open_ = DeclarePositiveParameter("open_distance", o.open_distance, "m",
                                   "the handle's travel that counts as open");
  DeclareVectorInputPort("handle", 2);
  DeclareVectorInputPort("palm", 1);
  for (const std::string& link : o.hooked) DeclareVectorInputPort(link + "_position", 3);
  DeclareDiscreteState(3);
  DeclareVectorOutputPort("outcome", 2, &DoorTryMonitor::CalcOutcome, DependsOn::NoInputs());
  DeclareVectorOutputPort("succeeded", 1, &DoorTryMonitor::CalcSucceeded,
                          DependsOn::NoInputs().Sampled());
  DeclareVectorOutputPort("hook_margin", 1, &DoorTryMonitor::CalcHookMargin);
  DeclareWitnessFunction("slip_off", WitnessDirection::kRising, &DoorTryMonitor::SlipGuard,
                         &DoorTryMonitor::OnSlip);
  DeclareWitnessFunction("door_open", WitnessDirection::kRising, &DoorTryMonitor::OpenGuard,
                         &DoorTryMonitor::OnOpen);
  DeclarePeriodicUnrestrictedUpdateEvent(o.try_duration, o.try_duration, &DoorTryMonitor::StartTry);
}

double DoorTryMonitor::HookMargin(const Context& context) const {
  const double bar = bar_x_ + EvalVectorInput(context, InputPortIndex(0))[0] -
                     EvalVectorInput(context, InputPortIndex(1))[0];
  double margin = kInfinity;
  for (int i = 0; i < n_hooked_; ++i)
    margin = std::min(margin, bar - EvalVectorInput(context, InputPortIndex(2 + i))[0]);
  return margin;
}

double DoorTryMonitor::OpenGuard(const Context& context) const {
  return EvalVectorInput(context, InputPortIndex(0))[0] -
         context.get_numeric_parameter_scalar(open_);
}

void DoorTryMonitor::OnSlip(const Context& context, State* state) const {
  if (context.get_discrete_state()[kOpened] == 0) state->get_mutable_discrete_state()[kSlipped] = 1;
}

void DoorTryMonitor::OnOpen(const Context& context, State* state) const {
  if (context.get_discrete_state()[kSlipped] == 0) state->get_mutable_discrete_state()[kOpened] = 1;
}

void DoorTryMonitor::StartTry(const Context& context, State* state) const {
  VectorView d = state->get_mutable_discrete_state();
  d[kSucceeded] = context.get_discrete_state()[kOpened];
  d[kOpened] = d[kSlipped] = 0;
}

void DoorTryMonitor::CalcOutcome(const Context& context, VectorView y) const {
  y[0] = context.get_discrete_state()[kOpened];
  y[1] = context.get_discrete_state()[kSlipped];
}

void DoorTryMonitor::CalcSucceeded(const Context& context, VectorView y) const {
  y[0] = context.get_discrete_state()[kSucceeded];
}

void DoorTryMonitor::CalcHookMargin(const Context& context, VectorView y) const {
  y[0] = HookMargin(context);
}

}  // namespace handsim
