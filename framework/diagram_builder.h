// DiagramBuilder: the few verbs that make a Diagram -- AddSystem, Connect, ExportInput,
// ExportOutput, Build. Connect() checks sizes, types and double connections at once; Build()
// checks for unconnected inputs and algebraic loops and computes the evaluation order.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "framework/diagram.h"

namespace handsim {

class DiagramBuilder {
 public:
  DiagramBuilder() = default;
  DiagramBuilder(const DiagramBuilder&) = delete;
  DiagramBuilder& operator=(const DiagramBuilder&) = delete;
  ~DiagramBuilder();

  /// Takes ownership of `system`. Systems without a name get "<type>_<n>".
  template <class T>
  T* AddSystem(std::unique_ptr<T> system) {
    T* raw = system.get();
    AddSystemImpl(std::unique_ptr<System>(std::move(system)));
    return raw;
  }
  template <class T, class... Args>
  T* AddSystem(Args&&... args) {
    return AddSystem(std::make_unique<T>(std::forward<Args>(args)...));
  }
  template <class T, class... Args>
  T* AddNamedSystem(std::string name, Args&&... args) {
    auto system = std::make_unique<T>(std::forward<Args>(args)...);
    system->set_name(std::move(name));
    return AddSystem(std::move(system));
  }

  void Connect(const OutputPort& source, const InputPort& destination);
  void Connect(const System& source, std::string_view output, const System& destination,
               std::string_view input);
  /// Connects the only output of `source` to the only input of `destination`.
  void Connect(const System& source, const System& destination);

  /// Makes `input` an input of the diagram. Exporting several inner inputs under one name makes
  /// them share that diagram input. Returns the diagram input index.
  InputPortIndex ExportInput(const InputPort& input, std::string name = "");
  OutputPortIndex ExportOutput(const OutputPort& output, std::string name = "");

  [[nodiscard]] std::unique_ptr<Diagram> Build(std::string name = "");
  /// Builds into an existing Diagram subclass (for diagrams with accessors of their own).
  void BuildInto(Diagram* diagram, std::string name = "");

 private:
  void AddSystemImpl(std::unique_ptr<System> system);
  /// The system's index among those added; throws if it was not added here.
  int CheckOwned(const System& system, const char* role) const;
  bool IsConnected(const InputPort& input) const;

  std::vector<std::unique_ptr<System>> systems_;
  std::vector<Connection> connections_;
  std::vector<std::pair<std::string, std::vector<const InputPort*>>> inputs_;
  std::vector<std::pair<std::string, const OutputPort*>> outputs_;
  // Indexes of the lists above, so that every check of a new system, connection or export is a
  // hash lookup rather than a scan (a diagram of n blocks is built in O(n), not O(n^2)).
  std::unordered_map<const System*, int> owned_;                    ///< system -> index in systems_
  std::unordered_map<const InputPort*, const OutputPort*> driven_;  ///< input -> its source
  std::unordered_map<const InputPort*, size_t> exported_;  ///< inner input -> index in inputs_
  std::unordered_map<std::string, size_t> input_names_;    ///< name -> index in inputs_
  std::unordered_set<std::string> output_names_;
  bool built_ = false;
};

}  // namespace handsim
