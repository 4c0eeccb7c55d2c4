#include "framework/diagram_builder.h"

#include <set>

#include "framework/abstract_value.h"
#include "framework/internal/plan.h"

namespace handsim {

namespace {
std::string BaseTypeName(const System& s) {
  std::string t = DemangledName(typeid(s));
  const size_t colon = t.rfind("::");
  if (colon != std::string::npos) t = t.substr(colon + 2);
  const size_t angle = t.find('<');
  if (angle != std::string::npos) t = t.substr(0, angle);
  for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return t;
}
}  // namespace

DiagramBuilder::~DiagramBuilder() = default;

void DiagramBuilder::AddSystemImpl(std::unique_ptr<System> system) {
  if (built_) throw DiagramError("DiagramBuilder: AddSystem after Build");
  if (!system) throw DiagramError("DiagramBuilder: AddSystem of a null system");
  if (system->parent() != nullptr)
    throw DiagramError("system '" + system->path() + "' already belongs to a diagram");
  systems_.push_back(std::move(system));
}

void DiagramBuilder::CheckOwned(const System& system, const char* role) const {
  for (const auto& s : systems_)
    if (s.get() == &system) return;
  throw DiagramError(std::string("DiagramBuilder: the ") + role + " system '" + system.name() +
                     "' was not added to this builder (AddSystem it first)");
}

bool DiagramBuilder::IsConnected(const InputPort& input) const {
  for (const Connection& c : connections_)
    if (c.destination == &input) return true;
  for (const auto& [name, ports] : inputs_)
    for (const InputPort* p : ports)
      if (p == &input) return true;
  return false;
}

void DiagramBuilder::Connect(const OutputPort& source, const InputPort& destination) {
  if (built_) throw DiagramError("DiagramBuilder: Connect after Build");
  CheckOwned(source.system(), "source");
  CheckOwned(destination.system(), "destination");
  const std::string what = "cannot connect " + source.FullName() + " (" + source.Describe() +
                           ") to " + destination.FullName() + " (" + destination.Describe() + "): ";
  if (source.kind() != destination.kind())
    throw DiagramError(what + "one is a vector port and the other abstract");
  if (source.is_vector() && source.size() != destination.size())
    throw DiagramError(what + "the sizes differ");
  if (!source.is_vector() && source.abstract_type() != destination.abstract_type())
    throw DiagramError(what + "the value types differ");
  for (const Connection& c : connections_)
    if (c.destination == &destination)
      throw DiagramError(what + "the input is already driven by " + c.source->FullName());
  for (const auto& [name, ports] : inputs_)
    for (const InputPort* p : ports)
      if (p == &destination)
        throw DiagramError(what + "the input is already exported as diagram input '" + name + "'");
  connections_.push_back({&source, &destination});
}

void DiagramBuilder::Connect(const System& source, std::string_view output,
                             const System& destination, std::string_view input) {
  Connect(source.get_output_port(output), destination.get_input_port(input));
}

void DiagramBuilder::Connect(const System& source, const System& destination) {
  if (source.num_output_ports() != 1 || destination.num_input_ports() != 1)
    throw DiagramError("Connect(" + source.name() + ", " + destination.name() +
                       "): both systems must have exactly one port; name the ports instead");
  Connect(source.get_output_port(0), destination.get_input_port(0));
}

InputPortIndex DiagramBuilder::ExportInput(const InputPort& input, std::string name) {
  if (built_) throw DiagramError("DiagramBuilder: ExportInput after Build");
  CheckOwned(input.system(), "exported");
  if (IsConnected(input))
    throw DiagramError("cannot export " + input.FullName() + ": it is already connected");
  if (name.empty()) name = input.system().name() + "_" + input.name();
  for (size_t i = 0; i < inputs_.size(); ++i) {
    if (inputs_[i].first != name) continue;
    const InputPort& first = *inputs_[i].second.front();
    if (first.kind() != input.kind() || first.size() != input.size() ||
        first.abstract_type() != input.abstract_type())
      throw DiagramError("cannot export " + input.FullName() + " (" + input.Describe() + ") as '" +
                         name + "': that input already carries " + first.Describe());
    inputs_[i].second.push_back(&input);
    return InputPortIndex(static_cast<int>(i));
  }
  inputs_.push_back({std::move(name), {&input}});
  return InputPortIndex(static_cast<int>(inputs_.size()) - 1);
}

OutputPortIndex DiagramBuilder::ExportOutput(const OutputPort& output, std::string name) {
  if (built_) throw DiagramError("DiagramBuilder: ExportOutput after Build");
  CheckOwned(output.system(), "exported");
  if (name.empty()) name = output.system().name() + "_" + output.name();
  for (const auto& [existing, port] : outputs_)
    if (existing == name)
      throw DiagramError("the diagram already exports an output named '" + name + "'");
  outputs_.push_back({std::move(name), &output});
  return OutputPortIndex(static_cast<int>(outputs_.size()) - 1);
}

std::unique_ptr<Diagram> DiagramBuilder::Build(std::string name) {
  std::unique_ptr<Diagram> diagram(new Diagram());
  BuildInto(diagram.get(), std::move(name));
  return diagram;
}

void DiagramBuilder::BuildInto(Diagram* diagram, std::string name) {
  if (built_) throw DiagramError("DiagramBuilder: Build called twice");
  if (systems_.empty()) throw DiagramError("DiagramBuilder: a diagram needs at least one system");
  built_ = true;
  if (!name.empty()) diagram->set_name(std::move(name));
  if (diagram->name().empty()) diagram->set_name("diagram");
  // Unique names: unnamed systems get "<type>_<n>"; duplicates are an error.
  std::set<std::string> names;
  for (const auto& s : systems_)
    if (!s->name().empty() && !names.insert(s->name()).second)
      throw DiagramError("diagram '" + diagram->name() + "' has two subsystems named '" +
                         s->name() + "'");
  for (const auto& s : systems_) {
    if (!s->name().empty()) continue;
    const std::string base = BaseTypeName(*s);
    for (int n = 0;; ++n) {
      std::string candidate = base + "_" + std::to_string(n);
      if (names.insert(candidate).second) {
        s->set_name(candidate);
        break;
      }
    }
  }
  for (const auto& s : systems_)
    if (s->name().find('.') != std::string::npos)
      throw DiagramError("subsystem name '" + s->name() + "' may not contain '.'");
  for (const auto& s : systems_) s->parent_ = diagram;
  for (auto& [in_name, ports] : inputs_) {
    const InputPort& p = *ports.front();
    diagram->AddInputPort(in_name, p.kind(), p.size(), p.abstract_type());
    diagram->input_map_.push_back(ports);
  }
  for (auto& [out_name, port] : outputs_) {
    // A diagram output reads the inner output, so it depends on whatever that one depends on;
    // the flattened plan of an enclosing diagram sees through it, so declare all here.
    diagram->AddOutputPort(out_name, port->kind(), port->size(), port->abstract_type(),
                           DependsOn::AllInputs());
    diagram->output_map_.push_back(port);
  }
  // Unconnected inputs are an error here, not at simulation time.
  for (const auto& s : systems_)
    for (int j = 0; j < s->num_input_ports(); ++j)
      if (!IsConnected(s->get_input_port(j)))
        throw DiagramError("input port '" + s->get_input_port(j).FullName() +
                           "' is not connected: connect an output to it or export it");
  diagram->subsystems_ = std::move(systems_);
  diagram->connections_ = std::move(connections_);
  diagram->plan_ = Plan::Compile(*diagram);  // checks algebraic loops, fixes the order
}

}  // namespace handsim
