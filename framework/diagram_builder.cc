#include "framework/diagram_builder.h"

#include <typeindex>
#include <unordered_map>

#include "framework/abstract_value.h"
#include "framework/internal/flat_index.h"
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
  owned_.emplace(system.get(), static_cast<int>(systems_.size()));
  systems_.push_back(std::move(system));
}

int DiagramBuilder::CheckOwned(const System& system, const char* role) const {
  if (auto it = owned_.find(&system); it != owned_.end()) return it->second;
  throw DiagramError(std::string("DiagramBuilder: the ") + role + " system '" + system.name() +
                     "' was not added to this builder (AddSystem it first)");
}

bool DiagramBuilder::IsConnected(const InputPort& input) const {
  return driven_.count(&input) != 0 || exported_.count(&input) != 0;
}

void DiagramBuilder::Connect(const OutputPort& source, const InputPort& destination) {
  if (built_) throw DiagramError("DiagramBuilder: Connect after Build");
  const int from = CheckOwned(source.system(), "source");
  const int to = CheckOwned(destination.system(), "destination");
  // The message's prefix only when it is needed: most connections are fine.
  auto fail = [&](const std::string& why) {
    throw DiagramError("cannot connect " + source.FullName() + " (" + source.Describe() + ") to " +
                       destination.FullName() + " (" + destination.Describe() + "): " + why);
  };
  if (source.kind() != destination.kind()) fail("one is a vector port and the other abstract");
  if (source.is_vector() && source.size() != destination.size()) fail("the sizes differ");
  if (!source.is_vector() && source.abstract_type() != destination.abstract_type())
    fail("the value types differ");
  if (auto it = driven_.find(&destination); it != driven_.end())
    fail("the input is already driven by " + it->second->FullName());
  if (auto it = exported_.find(&destination); it != exported_.end())
    fail("the input is already exported as diagram input '" + inputs_[it->second].first + "'");
  driven_.emplace(&destination, &source);
  connections_.push_back(
      {&source, &destination, from, source.index().value(), to, destination.index().value()});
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
  if (auto it = input_names_.find(name); it != input_names_.end()) {
    const size_t i = it->second;
    const InputPort& first = *inputs_[i].second.front();
    if (first.kind() != input.kind() || first.size() != input.size() ||
        first.abstract_type() != input.abstract_type())
      throw DiagramError("cannot export " + input.FullName() + " (" + input.Describe() + ") as '" +
                         name + "': that input already carries " + first.Describe());
    inputs_[i].second.push_back(&input);
    exported_.emplace(&input, i);
    return InputPortIndex(static_cast<int>(i));
  }
  input_names_.emplace(name, inputs_.size());
  exported_.emplace(&input, inputs_.size());
  inputs_.push_back({std::move(name), {&input}});
  return InputPortIndex(static_cast<int>(inputs_.size()) - 1);
}

OutputPortIndex DiagramBuilder::ExportOutput(const OutputPort& output, std::string name) {
  if (built_) throw DiagramError("DiagramBuilder: ExportOutput after Build");
  CheckOwned(output.system(), "exported");
  if (name.empty()) name = output.system().name() + "_" + output.name();
  if (!output_names_.insert(name).second)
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
  // Unique names: unnamed systems get "<type>_<n>"; duplicates are an error. One pass over the
  // systems checks the names given (at 100k blocks every pass is a cache miss per system).
  // The names taken so far, each with its system's index: the diagram's index by name.
  auto names = std::make_unique<internal::FlatIndex>(systems_.size());
  auto name_of = [this](int i) -> const std::string& { return systems_[i]->name(); };
  const std::hash<std::string_view> hash;
  std::vector<int> unnamed;
  for (size_t i = 0; i < systems_.size(); ++i) {
    const System& s = *systems_[i];
    if (s.name().empty()) {
      unnamed.push_back(static_cast<int>(i));
      continue;
    }
    if (s.name().find('.') != std::string::npos)
      throw DiagramError("subsystem name '" + s.name() + "' may not contain '.'");
    if (names->Insert(hash(s.name()), std::string_view(s.name()), static_cast<int>(i), name_of) >=
        0)
      throw DiagramError("diagram '" + diagram->name() + "' has two subsystems named '" + s.name() +
                         "'");
  }
  // Each unnamed system takes the smallest free "<type>_<n>". Names are only ever added, so the
  // next free n of a type is never below the last one taken: the search resumes there, and the
  // type's name is demangled once per type, not once per system.
  struct Naming {
    std::string base;
    int next = 0;
  };
  std::unordered_map<std::type_index, Naming> naming;
  for (const int i : unnamed) {
    System* s = systems_[i].get();
    auto [it, fresh] = naming.try_emplace(std::type_index(typeid(*s)));
    if (fresh) it->second.base = BaseTypeName(*s);
    Naming& n = it->second;
    for (;; ++n.next) {
      std::string candidate = n.base + "_" + std::to_string(n.next);
      if (names->Insert(hash(candidate), std::string_view(candidate), i, name_of) < 0) {
        s->set_name(std::move(candidate));
        ++n.next;
        break;
      }
    }
  }
  // Only now that every name is valid: a failed Build leaves the systems without a parent.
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
  // Unconnected inputs are an error here, not at simulation time: Plan::Compile finds them.
  diagram->subsystem_index_ = std::move(names);
  diagram->subsystems_ = std::move(systems_);
  diagram->connections_ = std::move(connections_);
  diagram->plan_ = Plan::Compile(*diagram);  // checks algebraic loops, fixes the order
}

}  // namespace handsim
