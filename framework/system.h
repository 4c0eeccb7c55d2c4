// System: the common interface of leaf systems and diagrams. A System is immutable structure
// (ports, parameter declarations, events); everything that changes while simulating lives in a
// Context. One built System can therefore be simulated from many threads, one Context each.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "framework/parameter.h"
#include "framework/port.h"
#include "framework/type_safe_index.h"

namespace handsim {

class Context;
class Diagram;
struct Plan;

class System {
 public:
  virtual ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  const std::string& name() const { return name_; }
  void set_name(std::string name) { name_ = std::move(name); }
  /// Dotted path from the root diagram, e.g. "hand.finger1.motor".
  std::string path() const;
  /// The C++ type of this system, demangled: "handsim::Gain" (Drake's GetSystemType).
  std::string GetSystemType() const;
  /// What messages call this system: its path, or its C++ type while it has no name (inside
  /// its constructor, before DiagramBuilder names it).
  std::string GetDisplayName() const;
  const Diagram* parent() const { return parent_; }

  int num_input_ports() const { return static_cast<int>(inputs_.size()); }
  int num_output_ports() const { return static_cast<int>(outputs_.size()); }
  /// By position (as Drake: a literal position reads well in tests and diagrams), by typed
  /// index, or by name. Throw DiagramError for a port that does not exist. Without an argument:
  /// the only port of a block that has one (Gain, Integrator, ZeroOrderHold, ...); blocks with
  /// several name their main ones get_<name>_input_port() / get_<name>_output_port().
  const InputPort& get_input_port() const;
  const OutputPort& get_output_port() const;
  const InputPort& get_input_port(int index) const;
  const InputPort& get_input_port(InputPortIndex index) const {
    return get_input_port(index.value());
  }
  const InputPort& get_input_port(std::string_view name) const;
  const OutputPort& get_output_port(int index) const;
  const OutputPort& get_output_port(OutputPortIndex index) const {
    return get_output_port(index.value());
  }
  const OutputPort& get_output_port(std::string_view name) const;
  bool has_input_port(std::string_view name) const;
  bool has_output_port(std::string_view name) const;

  int num_parameters() const { return static_cast<int>(parameters_.size()); }
  const ParameterSpec& get_parameter_spec(ParameterIndex index) const {
    return parameters_.at(index.value());
  }
  /// Index of the parameter called `name`; throws with the names that exist.
  ParameterIndex GetParameterIndex(std::string_view name) const;

  virtual bool is_diagram() const = 0;

  /// A fresh Context with every state, parameter and cache at its default.
  std::unique_ptr<Context> CreateDefaultContext() const;

  /// Graphviz DOT text of this system: leaves as nodes with their ports, a cluster per diagram.
  std::string ToGraphviz() const;

  /// The compiled evaluation plan of this system as a root (layout, order, events).
  virtual std::shared_ptr<const Plan> GetPlan() const = 0;

 protected:
  System() = default;
  InputPort& AddInputPort(std::string name, PortKind kind, int size, std::type_index type);
  OutputPort& AddOutputPort(std::string name, PortKind kind, int size, std::type_index type,
                            DependsOn depends_on);
  ParameterIndex AddParameter(ParameterSpec spec);
  void CheckNewPortName(const std::string& name, bool input) const;

 private:
  friend class DiagramBuilder;
  friend class Diagram;
  std::string name_;
  const Diagram* parent_ = nullptr;
  std::vector<std::unique_ptr<InputPort>> inputs_;
  std::vector<std::unique_ptr<OutputPort>> outputs_;
  std::vector<ParameterSpec> parameters_;
};

}  // namespace handsim
