// Diagram: a System made of subsystems and the connections between their ports. A Diagram is a
// System, so diagrams nest without limit; its exported ports are ordinary ports. Built by a
// DiagramBuilder, which checks every connection, then immutable.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "framework/system.h"

namespace handsim {

namespace internal {
class FlatIndex;
}

struct Connection {
  const OutputPort* source;
  const InputPort* destination;
  /// The ports' systems as indices of the diagram's subsystems, and the ports' own indices:
  /// what Plan::Compile reads, without visiting the ports (at 100k blocks, a miss each).
  int source_subsystem, source_port, destination_subsystem, destination_port;
};

class Diagram : public System {
 public:
  ~Diagram() override;
  bool is_diagram() const final { return true; }
  std::shared_ptr<const Plan> GetPlan() const override { return plan_; }

  int num_subsystems() const { return static_cast<int>(subsystems_.size()); }
  const System& get_subsystem(int index) const { return *subsystems_.at(index); }
  /// The direct child called `name`; throws listing the children.
  const System& GetSubsystemByName(std::string_view name) const;
  /// A descendant by dotted path relative to this diagram, e.g. "finger1.motor".
  const System& GetSubsystemByPath(std::string_view path) const;
  template <class T>
  const T& GetSubsystem(std::string_view path) const {
    const auto* s = dynamic_cast<const T*>(&GetSubsystemByPath(path));
    if (s == nullptr) throw DiagramError("subsystem '" + std::string(path) + "' has another type");
    return *s;
  }
  const std::vector<Connection>& connections() const { return connections_; }
  /// For exported input i: the inner input ports it drives.
  const std::vector<const InputPort*>& exported_input(InputPortIndex i) const {
    return input_map_.at(i.value());
  }
  const OutputPort& exported_output(OutputPortIndex i) const { return *output_map_.at(i.value()); }

 protected:
  Diagram() = default;

 private:
  friend class DiagramBuilder;

  std::vector<std::unique_ptr<System>> subsystems_;
  /// Subsystem name -> index, for lookups by name in O(1) (made by Build).
  std::unique_ptr<const internal::FlatIndex> subsystem_index_;
  std::vector<Connection> connections_;
  std::vector<std::vector<const InputPort*>> input_map_;
  std::vector<const OutputPort*> output_map_;
  std::shared_ptr<const Plan> plan_;
};

}  // namespace handsim
