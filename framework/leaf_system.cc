#include "framework/leaf_system.h"

#include <cmath>

#include "framework/check.h"
#include "framework/internal/plan.h"

namespace handsim {

LeafSystem::~LeafSystem() = default;

std::shared_ptr<const Plan> LeafSystem::GetPlan() const {
  std::call_once(plan_once_, [this] { plan_ = Plan::Compile(*this); });
  return plan_;
}

void LeafSystem::CalcTimeDerivatives(const Context& context, VectorView derivatives) const {
  if (&context.system() != this)
    throw DiagramError("CalcTimeDerivatives of '" + GetDisplayName() +
                       "' was given a context of '" + context.system().GetDisplayName() + "'");
  if (derivatives.size() != num_continuous_states())
    throw DiagramError("CalcTimeDerivatives of '" + GetDisplayName() + "': it has " +
                       std::to_string(num_continuous_states()) + " continuous states, not " +
                       std::to_string(derivatives.size()));
  DoCalcTimeDerivatives(context, derivatives);
}

void LeafSystem::DoCalcTimeDerivatives(const Context&, VectorView derivatives) const {
  if (derivatives.size() != 0)
    throw DiagramError("system '" + GetDisplayName() + "' declares " +
                       std::to_string(derivatives.size()) +
                       " continuous states but does not override DoCalcTimeDerivatives");
}

const InputPort& LeafSystem::DeclareVectorInputPort(std::string name, int size) {
  if (size < 0)
    throw DiagramError("system '" + GetDisplayName() + "': input '" + name + "' has size < 0");
  return AddInputPort(std::move(name), PortKind::kVector, size, typeid(Vector));
}

const OutputPort& LeafSystem::DeclareVectorOutputPort(std::string name, int size,
                                                      VectorOutputCalc calc, DependsOn depends_on) {
  if (size < 0)
    throw DiagramError("system '" + GetDisplayName() + "': output '" + name + "' has size < 0");
  if (!calc)
    throw DiagramError("system '" + GetDisplayName() + "': output '" + name + "' has no callback");
  const OutputPort& port = AddOutputPort(std::move(name), PortKind::kVector, size, typeid(Vector),
                                         std::move(depends_on));
  output_calcs_.push_back({std::move(calc), nullptr, nullptr});
  return port;
}

const OutputPort& LeafSystem::DeclareVectorOutputSlice(std::string name, const OutputPort& whole,
                                                       int start, int size) {
  const std::string what = "system '" + GetDisplayName() + "': output slice '" + name + "'";
  if (&whole.system() != this || whole.index().value() >= num_output_ports() ||
      &get_output_port(whole.index()) != &whole)
    throw DiagramError(what + " must view an output of this system, not '" + whole.FullName() +
                       "'");
  if (!whole.is_vector())
    throw DiagramError(what + ": '" + whole.FullName() + "' is abstract; only a vector output " +
                       "can be sliced");
  if (start < 0 || size < 0 || start + size > whole.size())
    throw DiagramError(what + ": elements [" + std::to_string(start) + ", " +
                       std::to_string(start + size) + ") are outside '" + whole.FullName() +
                       "', which has " + std::to_string(whole.size()));
  int root = whole.index().value();
  if (output_calcs_[root].slice_of >= 0) {
    start += output_calcs_[root].slice_start;
    root = output_calcs_[root].slice_of;
  }
  const OutputPort& port =
      AddOutputPort(std::move(name), PortKind::kVector, size, typeid(Vector), whole.depends_on());
  output_calcs_.push_back({nullptr, nullptr, nullptr, root, start});
  return port;
}

const OutputPort& LeafSystem::DeclareAbstractOutputPortImpl(std::string name,
                                                            std::unique_ptr<AbstractValue> model,
                                                            AbstractOutputCalc calc,
                                                            DependsOn depends_on) {
  const OutputPort& port =
      AddOutputPort(std::move(name), PortKind::kAbstract, 0, model->type(), std::move(depends_on));
  output_calcs_.push_back({nullptr, std::move(calc), std::move(model)});
  return port;
}

void LeafSystem::DeclareContinuousState(int size) { DeclareContinuousState(Vector::Zero(size)); }

void LeafSystem::DeclareContinuousState(const Vector& initial) {
  if (initial_continuous_.size() != 0)
    throw DiagramError("system '" + GetDisplayName() + "' declares its continuous state twice");
  initial_continuous_ = initial;
}

DiscreteStateIndex LeafSystem::DeclareDiscreteState(int size) {
  return DeclareDiscreteState(Vector::Zero(size));
}

DiscreteStateIndex LeafSystem::DeclareDiscreteState(const Vector& initial) {
  initial_discrete_.push_back(initial);
  return DiscreteStateIndex(num_discrete_groups() - 1);
}

ParameterIndex LeafSystem::DeclareNumericParameter(ParameterSpec spec) {
  return AddParameter(std::move(spec));
}

ParameterIndex LeafSystem::DeclareNumericParameter(std::string name, double value, std::string unit,
                                                   double min, double max,
                                                   std::string description) {
  return AddParameter(ParameterSpec{std::move(name), Matrix::Constant(1, 1, value), std::move(unit),
                                    min, max, std::move(description)});
}

ParameterIndex LeafSystem::DeclarePositiveParameter(std::string name, double value,
                                                    std::string unit, std::string description,
                                                    double max) {
  ParameterSpec spec{
      std::move(name),       Matrix::Constant(1, 1, value), std::move(unit), 0.0, max,
      std::move(description)};
  spec.min_exclusive = true;
  return AddParameter(std::move(spec));
}

void LeafSystem::CheckPeriod(double period, double offset) const {
  if (!(period > 0) || !std::isfinite(period))
    throw DiagramError("system '" + GetDisplayName() +
                       "': an event period must be > 0 and finite, not " + FormatNumber(period));
  if (!(offset >= 0) || !std::isfinite(offset))
    throw DiagramError("system '" + GetDisplayName() + "': an event offset must be >= 0, not " +
                       FormatNumber(offset));
}

void LeafSystem::AddEvent(EventTrigger trigger, double period, double offset,
                          DiscreteUpdateHandler h) {
  if (trigger == EventTrigger::kPeriodic) CheckPeriod(period, offset);
  discrete_handlers_.push_back(std::move(h));
  events_.push_back({trigger, EventKind::kDiscreteUpdate, period, offset,
                     static_cast<int>(discrete_handlers_.size()) - 1});
}

void LeafSystem::AddEvent(EventTrigger trigger, double period, double offset,
                          UnrestrictedUpdateHandler h) {
  if (trigger == EventTrigger::kPeriodic) CheckPeriod(period, offset);
  unrestricted_handlers_.push_back(std::move(h));
  events_.push_back({trigger, EventKind::kUnrestrictedUpdate, period, offset,
                     static_cast<int>(unrestricted_handlers_.size()) - 1});
}

void LeafSystem::AddEvent(EventTrigger trigger, double period, double offset, PublishHandler h) {
  if (trigger == EventTrigger::kPeriodic) CheckPeriod(period, offset);
  publish_handlers_.push_back(std::move(h));
  events_.push_back({trigger, EventKind::kPublish, period, offset,
                     static_cast<int>(publish_handlers_.size()) - 1});
}

}  // namespace handsim
