#include "framework/system.h"

#include <cxxabi.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "framework/check.h"
#include "framework/context.h"
#include "framework/diagram.h"
#include "framework/internal/plan.h"

namespace handsim {

std::string DemangledName(const char* mangled) {
  int status = 0;
  char* name = abi::__cxa_demangle(mangled, nullptr, nullptr, &status);
  std::string result = (status == 0 && name != nullptr) ? name : mangled;
  std::free(name);
  return result;
}

std::string DemangledName(const std::type_info& type) { return DemangledName(type.name()); }

namespace {
template <class Port>
std::string PortNames(const std::vector<std::unique_ptr<Port>>& ports) {
  if (ports.empty()) return "(none)";
  std::string out;
  for (const auto& p : ports) out += (out.empty() ? "" : ", ") + p->name();
  return out;
}
}  // namespace

std::string ParameterSpec::RangeText() const {
  return std::string(std::isinf(min) || min_exclusive ? "(" : "[") + FormatNumber(min) + ", " +
         FormatNumber(max) + (std::isinf(max) || max_exclusive ? ")" : "]");
}

System::~System() = default;

std::string System::GetSystemType() const { return DemangledName(typeid(*this)); }

std::string System::GetDisplayName() const {
  std::string p = path();
  return p.empty() ? GetSystemType() : p;
}

const InputPort& System::get_input_port() const {
  if (num_input_ports() != 1)
    throw DiagramError("system '" + GetDisplayName() + "' has " +
                       std::to_string(num_input_ports()) +
                       " input ports, not one: name the port or give its index");
  return *inputs_[0];
}

const OutputPort& System::get_output_port() const {
  if (num_output_ports() != 1)
    throw DiagramError("system '" + GetDisplayName() + "' has " +
                       std::to_string(num_output_ports()) +
                       " output ports, not one: name the port or give its index");
  return *outputs_[0];
}

std::string System::path() const {
  // The root's own name is not part of its descendants' paths.
  if (parent_ == nullptr || parent_->parent() == nullptr) return name_;
  return parent_->path() + "." + name_;
}

const InputPort& System::get_input_port(int index) const {
  if (index < 0 || index >= num_input_ports())
    throw DiagramError("system '" + GetDisplayName() + "' has no input port " +
                       std::to_string(index) + " (it has " + std::to_string(num_input_ports()) +
                       ")");
  return *inputs_[index];
}

const OutputPort& System::get_output_port(int index) const {
  if (index < 0 || index >= num_output_ports())
    throw DiagramError("system '" + GetDisplayName() + "' has no output port " +
                       std::to_string(index) + " (it has " + std::to_string(num_output_ports()) +
                       ")");
  return *outputs_[index];
}

const InputPort& System::get_input_port(std::string_view name) const {
  for (const auto& p : inputs_)
    if (p->name() == name) return *p;
  throw DiagramError("system '" + GetDisplayName() + "' has no input port '" + std::string(name) +
                     "'; its inputs are: " + PortNames(inputs_));
}

const OutputPort& System::get_output_port(std::string_view name) const {
  for (const auto& p : outputs_)
    if (p->name() == name) return *p;
  throw DiagramError("system '" + GetDisplayName() + "' has no output port '" + std::string(name) +
                     "'; its outputs are: " + PortNames(outputs_));
}

bool System::has_input_port(std::string_view name) const {
  for (const auto& p : inputs_)
    if (p->name() == name) return true;
  return false;
}

bool System::has_output_port(std::string_view name) const {
  for (const auto& p : outputs_)
    if (p->name() == name) return true;
  return false;
}

ParameterIndex System::GetParameterIndex(std::string_view name) const {
  std::string names;
  for (int i = 0; i < num_parameters(); ++i) {
    if (parameters_[i].name == name) return ParameterIndex(i);
    names += (names.empty() ? "" : ", ") + parameters_[i].name;
  }
  throw DiagramError("system '" + GetDisplayName() + "' has no parameter '" + std::string(name) +
                     "'; its parameters are: " + (names.empty() ? "(none)" : names));
}

void System::CheckNewPortName(const std::string& name, bool input) const {
  if (name.empty()) throw DiagramError("system '" + GetDisplayName() + "': a port needs a name");
  if (input ? has_input_port(name) : has_output_port(name))
    throw DiagramError("system '" + GetDisplayName() + "' already has an " +
                       (input ? "input" : "output") + " port named '" + name + "'");
}

InputPort& System::AddInputPort(std::string name, PortKind kind, int size, std::type_index type) {
  CheckNewPortName(name, true);
  inputs_.push_back(
      std::make_unique<InputPort>(this, num_input_ports(), std::move(name), kind, size, type));
  return *inputs_.back();
}

OutputPort& System::AddOutputPort(std::string name, PortKind kind, int size, std::type_index type,
                                  DependsOn depends_on) {
  CheckNewPortName(name, false);
  outputs_.push_back(std::make_unique<OutputPort>(this, num_output_ports(), std::move(name), kind,
                                                  size, type, std::move(depends_on)));
  return *outputs_.back();
}

ParameterIndex System::AddParameter(ParameterSpec spec) {
  if (spec.name.empty())
    throw DiagramError("system '" + GetDisplayName() + "': a parameter needs a name");
  for (const auto& p : parameters_)
    if (p.name == spec.name)
      throw DiagramError("system '" + GetDisplayName() + "' already has a parameter '" + spec.name +
                         "'");
  if (spec.default_value.size() == 0)
    throw DiagramError("parameter '" + spec.name + "' of '" + GetDisplayName() +
                       "' has no default value");
  if (!(spec.min <= spec.max))
    throw DiagramError("parameter '" + spec.name + "' of '" + GetDisplayName() + "': min > max");
  for (Eigen::Index i = 0; i < spec.default_value.size(); ++i) {
    double v = spec.default_value.data()[i];
    if (!spec.Contains(v))
      throw DiagramError("parameter '" + spec.name + "' of '" + GetDisplayName() + "': default " +
                         FormatNumber(v) + " is outside its range " + spec.RangeText());
  }
  parameters_.push_back(std::move(spec));
  return ParameterIndex(num_parameters() - 1);
}

std::unique_ptr<Context> System::CreateDefaultContext() const { return MakeContext(GetPlan()); }

// ---- ports ----

std::string PortBase::Describe() const {
  if (kind_ == PortKind::kVector) return "vector[" + std::to_string(size_) + "]";
  return "abstract<" + DemangledName(type_.name()) + ">";
}

std::string PortBase::FullName() const {
  const std::string p = system_->path();
  return (p.empty() ? std::string("<unnamed>") : p) + "." + name_;
}

}  // namespace handsim
