#include "framework/context.h"

#include <sstream>

#include "framework/check.h"
#include "framework/internal/leaf_system_attorney.h"
#include "framework/internal/plan.h"
#include "framework/system.h"

namespace handsim {

namespace {
std::string Where(const Context& c) {
  const std::string p = c.system().path();
  return "system '" + (p.empty() ? std::string("<root>") : p) + "'";
}
}  // namespace

int DiscreteValues::num_groups() const { return static_cast<int>(groups_->size()); }

VectorView DiscreteValues::get_mutable_vector(DiscreteStateIndex group) {
  const Range& r = groups_->at(group.value());
  return VectorView(base_ + r.offset, r.size);
}

ConstVectorView DiscreteValues::get_vector(DiscreteStateIndex group) const {
  const Range& r = groups_->at(group.value());
  return ConstVectorView(base_ + r.offset, r.size);
}

std::unique_ptr<Context> MakeContext(const std::shared_ptr<const Plan>& plan) {
  auto storage = std::make_unique<ContextStorage>();
  ContextStorage& s = *storage;
  s.plan = plan;
  s.xc = Vector::Zero(plan->num_xc);
  s.xd = Vector::Zero(plan->num_xd);
  s.parameters = Vector::Zero(plan->num_parameters);
  s.outputs = Vector::Zero(plan->num_output_doubles);
  s.port_versions.assign(plan->output_nodes.size(), 0);
  s.node_flags.assign(plan->output_nodes.size(), 0);
  for (const EvalStep& step : plan->output_nodes)
    s.node_flags[step.node] =
        static_cast<char>((step.sampled ? ContextStorage::kSampledNode : 0) |
                          (step.continuous_only ? ContextStorage::kContinuousOnlyNode : 0) |
                          (step.time_only ? ContextStorage::kTimeOnlyNode : 0));
  s.fixed = Vector::Zero(plan->num_fixed_doubles);
  s.fixed_set.assign(plan->root->num_input_ports(), 0);
  for (const AbstractValue* m : plan->abstract_output_models)
    s.abstract_outputs.push_back(m->Clone());
  for (const AbstractValue* m : plan->abstract_state_models)
    s.abstract_states.push_back(m->Clone());
  for (const AbstractValue* m : plan->record_models) s.records.push_back(m->Clone());
  s.fixed_abstract.resize(plan->num_fixed_abstract);
  s.views.reserve(plan->entries.size());
  s.subsystem_views.reset(new Context[plan->entries.size() - 1]);
  for (size_t i = 0; i < plan->entries.size(); ++i) {
    const SubsystemEntry& e = plan->entries[i];
    if (e.leaf != nullptr) {
      s.xc.segment(e.xc.offset, e.xc.size) = LeafSystemAttorney::initial_continuous_state(*e.leaf);
      for (int g = 0; g < e.leaf->num_discrete_groups(); ++g)
        s.xd.segment(e.xd_groups[g].offset, e.xd_groups[g].size) =
            LeafSystemAttorney::initial_discrete_state(*e.leaf, g);
      for (int p = 0; p < e.leaf->num_parameters(); ++p) {
        const Matrix& v = e.leaf->get_parameter_spec(ParameterIndex(p)).default_value;
        s.parameters.segment(e.parameter_offset[p], v.size()) =
            Eigen::Map<const Vector>(v.data(), v.size());
      }
    }
    if (i > 0) {
      Context& view = s.subsystem_views[i - 1];
      view.Bind(&s, static_cast<int>(i));
      s.views.push_back(&view);
    } else {
      s.views.push_back(nullptr);  // the root view, made below, owns the storage
    }
  }
  s.xd_next = s.xd;
  s.xc_active = s.xc.data();
  auto root = std::make_unique<Context>(&s, 0);
  s.views[0] = root.get();
  root->owned_ = std::move(storage);
  return root;
}

Context::Context(ContextStorage* storage, int entry) { Bind(storage, entry); }

void Context::Bind(ContextStorage* storage, int entry) {
  storage_ = storage;
  entry_ = entry;
  const SubsystemEntry& e = storage->plan->entries[entry_];
  system_ = e.system;
  inputs_ = storage->plan->port_sources.data() + e.port_sources_begin;
  num_inputs_ = static_cast<int>(e.inputs.size());
  outputs_ = inputs_ + e.inputs.size();
  num_outputs_ = static_cast<int>(e.outputs.size());
  xc_ = e.xc;
  parameter_base_ = storage->parameters.data();
  parameter_offset_ = e.parameter_offset.data();
  parameter_size_ = e.parameter_size.data();
  num_parameters_ = static_cast<int>(e.parameter_offset.size());
  if (e.leaf != nullptr) {
    xd_groups_ = e.xd_groups.data();
    num_xd_groups_ = static_cast<int>(e.xd_groups.size());
  }
}

Context::~Context() = default;

ContextStorage& Context::storage() const { return static_cast<ContextStorage&>(*storage_); }

void Context::MarkChanged() { storage().Changed(); }

const SubsystemEntry& Context::entry() const { return storage().plan->entries[entry_]; }

void Context::SetTime(double t) {
  storage().time = t;
  storage().Changed();
}

int Context::num_continuous_states() const { return entry().xc.size; }

VectorView Context::get_mutable_continuous_state() {
  storage().Changed();
  const Range& r = entry().xc;
  return VectorView(storage().xc_active + r.offset, r.size);
}

void Context::SetContinuousState(const Vector& x) {
  if (x.size() != num_continuous_states())
    throw DiagramError(Where(*this) + " has " + std::to_string(num_continuous_states()) +
                       " continuous states, not " + std::to_string(x.size()));
  get_mutable_continuous_state() = x;
}

int Context::num_discrete_groups() const {
  const SubsystemEntry& e = entry();
  return e.leaf != nullptr ? static_cast<int>(e.xd_groups.size()) : (e.xd.size > 0 ? 1 : 0);
}

ConstVectorView Context::GetDiscreteStateSlow(DiscreteStateIndex index) const {
  const int group = index.value();
  const SubsystemEntry& e = entry();
  if (e.leaf == nullptr) {
    if (group != 0) throw DiagramError(Where(*this) + ": a diagram has one discrete group, 0");
    return ConstVectorView(storage().xd.data() + e.xd.offset, e.xd.size);
  }
  if (group < 0 || group >= static_cast<int>(e.xd_groups.size()))
    throw DiagramError(Where(*this) + " has no discrete state group " + std::to_string(group));
  return ConstVectorView(storage().xd.data() + e.xd_groups[group].offset, e.xd_groups[group].size);
}

VectorView Context::get_mutable_discrete_state(DiscreteStateIndex group) {
  ConstVectorView v = get_discrete_state(group);
  storage().Changed();
  return VectorView(const_cast<double*>(v.data()), v.size());
}

AbstractValue& Context::abstract_state(AbstractStateIndex typed) const {
  const int index = typed.value();
  const SubsystemEntry& e = entry();
  if (e.leaf == nullptr || index < 0 || index >= e.leaf->num_abstract_states())
    throw DiagramError(Where(*this) + " has no abstract state " + std::to_string(index));
  return *storage().abstract_states[e.abstract_state_begin + index];
}

AbstractValue& Context::record(RecordIndex typed) const {
  const int index = typed.value();
  const SubsystemEntry& e = entry();
  if (e.leaf == nullptr || index < 0 || index >= e.leaf->num_records())
    throw DiagramError(Where(*this) + " has no record " + std::to_string(index));
  return *storage().records[e.record_begin + index];
}

ConstVectorView Context::BadParameter(ParameterIndex index) const {
  throw DiagramError(Where(*this) + " has no parameter " + std::to_string(index.value()));
}

ConstMatrixView Context::get_numeric_parameter_matrix(ParameterIndex index) const {
  ConstVectorView v = get_numeric_parameter(index);
  const ParameterSpec& spec = entry().leaf->get_parameter_spec(index);
  return ConstMatrixView(v.data(), spec.rows(), spec.cols());
}

void Context::SetNumericParameter(ParameterIndex index, const Matrix& value) {
  ConstVectorView v = get_numeric_parameter(index);
  const ParameterSpec& spec = entry().leaf->get_parameter_spec(index);
  const std::string name = system().path() + "." + spec.name;
  const std::string unit = " [" + spec.unit + "]";
  if (value.rows() != spec.rows() || value.cols() != spec.cols())
    throw DiagramError("parameter '" + name + "'" + unit + " is " + std::to_string(spec.rows()) +
                       "x" + std::to_string(spec.cols()) + ", not " + std::to_string(value.rows()) +
                       "x" + std::to_string(value.cols()));
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    const double x = value.data()[i];
    if (!spec.Contains(x)) {
      throw DiagramError("parameter '" + name + "'" + unit + ": " + FormatNumber(x) +
                         " is outside its valid range " + spec.RangeText());
    }
  }
  Eigen::Map<Vector>(const_cast<double*>(v.data()), v.size()) =
      Eigen::Map<const Vector>(value.data(), value.size());
  storage().Changed();
}

const PortSource& Context::InputSource(InputPortIndex typed) const {
  const int index = typed.value();
  const SubsystemEntry& e = entry();
  if (index < 0 || index >= static_cast<int>(e.inputs.size()))
    throw DiagramError(Where(*this) + " has no input port " + std::to_string(index));
  const PortSource& src = e.inputs[index];
  if (src.kind == PortSource::kFixed && !storage().fixed_set[src.fixed_slot])
    throw DiagramError("input port '" + system().get_input_port(index).FullName() +
                       "' has no value: it is an input of the root system '" +
                       storage().plan->root->name() + "' (port '" +
                       storage().plan->root->get_input_port(src.fixed_slot).name() +
                       "'); fix it with FixInputPort");
  return src;
}

void Context::EnsureOutput(const PortSource& src) const {
  if (!storage().OutputCurrent(src.node)) internal::ComputeOutput(*storage_, src.node);
}

ConstVectorView Context::EvalVectorInputSlow(InputPortIndex index) const {
  const PortSource& src = InputSource(index);
  if (!src.vector)
    throw DiagramError("input port '" + system().get_input_port(index).FullName() +
                       "' is abstract; use EvalAbstractInput");
  if (src.kind == PortSource::kFixed)
    return ConstVectorView(storage().fixed.data() + src.offset, src.size);
  EnsureOutput(src);
  return ConstVectorView(storage().outputs.data() + src.offset, src.size);
}

const AbstractValue& Context::EvalAbstractInput(InputPortIndex index) const {
  const PortSource& src = InputSource(index);
  if (src.vector)
    throw DiagramError("input port '" + system().get_input_port(index).FullName() +
                       "' is a vector port; use EvalVectorInput");
  if (src.kind == PortSource::kFixed) return *storage().fixed_abstract[src.abstract];
  EnsureOutput(src);
  return *storage().abstract_outputs[src.abstract];
}

void Context::EvalVectorOutputSlow(OutputPortIndex typed) const {
  const int index = typed.value();
  const SubsystemEntry& e = entry();
  if (index < 0 || index >= static_cast<int>(e.outputs.size()))
    throw DiagramError(Where(*this) + " has no output port " + std::to_string(index));
  throw DiagramError("output port '" + system().get_output_port(index).FullName() +
                     "' is abstract");
}

void Context::EvalAbstractOutputSlow(OutputPortIndex typed) const {
  const int index = typed.value();
  const SubsystemEntry& e = entry();
  if (index < 0 || index >= static_cast<int>(e.outputs.size()))
    throw DiagramError(Where(*this) + " has no output port " + std::to_string(index));
  throw DiagramError("output port '" + system().get_output_port(index).FullName() +
                     "' is a vector port");
}

void Context::FixInputPort(InputPortIndex typed, const Vector& value) {
  const int index = typed.value();
  if (!is_root())
    throw DiagramError(Where(*this) + ": only inputs of the root system can be fixed");
  const InputPort& port = system().get_input_port(index);
  const PortSource& src = entry().inputs[index];
  if (!src.vector)
    throw DiagramError("input port '" + port.FullName() + "' is " + port.Describe() +
                       "; give it an abstract value");
  if (value.size() != src.size)
    throw DiagramError("input port '" + port.FullName() + "' is " + port.Describe() +
                       ", the value has " + std::to_string(value.size()) + " elements");
  storage().fixed.segment(src.offset, src.size) = value;
  storage().fixed_set[index] = 1;
  storage().Changed();
}

void Context::FixInputPort(InputPortIndex typed, const AbstractValue& value) {
  const int index = typed.value();
  if (!is_root())
    throw DiagramError(Where(*this) + ": only inputs of the root system can be fixed");
  const InputPort& port = system().get_input_port(index);
  const PortSource& src = entry().inputs[index];
  if (src.vector || value.type() != port.abstract_type())
    throw DiagramError("input port '" + port.FullName() + "' is " + port.Describe() +
                       ", the value is abstract<" + value.type_name() + ">");
  storage().fixed_abstract[src.abstract] = value.Clone();
  storage().fixed_set[index] = 1;
  storage().Changed();
}

const Context& Context::GetSubsystemContext(const System& subsystem) const {
  const Plan& plan = *storage().plan;
  if (auto it = plan.entry_of.find(&subsystem); it != plan.entry_of.end())
    return *storage().views[it->second];
  throw DiagramError("system '" + subsystem.path() + "' is not part of the context of '" +
                     plan.root->name() + "'");
}

Context& Context::GetMutableSubsystemContext(const System& subsystem) {
  return const_cast<Context&>(GetSubsystemContext(subsystem));
}

std::unique_ptr<Context> Context::Clone() const {
  std::unique_ptr<Context> copy = MakeContext(storage().plan);
  copy->SetFrom(root());
  return copy;
}

void Context::SetFrom(const Context& other) {
  ContextStorage& d = storage();
  const ContextStorage& s = other.storage();
  if (d.plan != s.plan) throw DiagramError("SetFrom: the contexts belong to different systems");
  d.time = s.time;
  d.xc = ConstVectorView(s.xc_active, s.xc.size());
  d.xc_active = d.xc.data();
  d.xd = s.xd;
  d.xd_next = s.xd_next;
  d.parameters = s.parameters;
  d.fixed = s.fixed;
  d.fixed_set = s.fixed_set;
  for (size_t i = 0; i < s.abstract_states.size(); ++i)
    d.abstract_states[i]->SetFrom(*s.abstract_states[i]);
  for (size_t i = 0; i < s.records.size(); ++i) d.records[i]->SetFrom(*s.records[i]);
  for (size_t i = 0; i < s.fixed_abstract.size(); ++i)
    d.fixed_abstract[i] = s.fixed_abstract[i] ? s.fixed_abstract[i]->Clone() : nullptr;
  d.Changed();
}

// ---- ports: evaluation and fixing, resolved to the port's own system ----

namespace {
const Context& ContextFor(const PortBase& port, const Context& context) {
  if (&context.system() == &port.system()) return context;
  return context.GetSubsystemContext(port.system());
}
}  // namespace

ConstVectorView InputPort::Eval(const Context& context) const {
  return ContextFor(*this, context).EvalVectorInput(index());
}

void InputPort::FixValue(Context* context, const Vector& value) const {
  if (&context->system() != &system())
    throw DiagramError("input port '" + FullName() + "' can only be fixed on its own root context");
  context->FixInputPort(index(), value);
}

void InputPort::FixAbstractValue(Context* context, const AbstractValue& value) const {
  if (&context->system() != &system())
    throw DiagramError("input port '" + FullName() + "' can only be fixed on its own root context");
  context->FixInputPort(index(), value);
}

ConstVectorView OutputPort::Eval(const Context& context) const {
  return ContextFor(*this, context).EvalVectorOutput(index());
}

const AbstractValue& InputPort::EvalAbstract(const Context& context) const {
  return ContextFor(*this, context).EvalAbstractInput(index());
}

const AbstractValue& OutputPort::EvalAbstract(const Context& context) const {
  return ContextFor(*this, context).EvalAbstractOutput(index());
}

}  // namespace handsim
