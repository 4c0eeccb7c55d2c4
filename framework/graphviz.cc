// System::ToGraphviz: leaves are record nodes with their input ports on the left and outputs on
// the right; each diagram is a cluster; connections are edges between ports.
#include <sstream>
#include <unordered_map>

#include "framework/diagram.h"

namespace handsim {

namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '{' || c == '}' || c == '|' || c == '<' || c == '>' || c == '\\')
      out += '\\';
    out += c;
  }
  return out;
}

class DotWriter {
 public:
  std::string Write(const System& root) {
    out_ << "digraph \"" << Escape(root.name()) << "\" {\n"
         << "  rankdir=LR; compound=true; node [shape=record, fontname=\"Helvetica\"];\n";
    Emit(root, "  ");
    for (const std::string& e : edges_) out_ << "  " << e << "\n";
    out_ << "}\n";
    return out_.str();
  }

 private:
  std::string Id(const System& s) {
    auto it = ids_.find(&s);
    if (it != ids_.end()) return it->second;
    std::string id = std::to_string(ids_.size());
    id.insert(id.begin(), 's');
    ids_[&s] = id;
    return id;
  }

  // The node and port that carry `port` in the drawing (a diagram port is drawn on the leaf
  // behind it).
  std::string OutputEnd(const OutputPort& port) {
    if (port.system().is_diagram()) {
      const auto& d = static_cast<const Diagram&>(port.system());
      return OutputEnd(d.exported_output(port.index()));
    }
    return Id(port.system()) + ":o" + std::to_string(port.index().value());
  }
  void InputEnds(const InputPort& port, std::vector<std::string>* ends) {
    if (port.system().is_diagram()) {
      const auto& d = static_cast<const Diagram&>(port.system());
      for (const InputPort* inner : d.exported_input(port.index())) InputEnds(*inner, ends);
      return;
    }
    ends->push_back(Id(port.system()) + ":i" + std::to_string(port.index().value()));
  }

  void Emit(const System& system, const std::string& indent) {
    if (!system.is_diagram()) {
      // {inputs}|name|{outputs}, leaving out a side without ports.
      out_ << indent << Id(system) << " [label=\"{";
      if (system.num_input_ports() > 0) {
        out_ << "{";
        for (int i = 0; i < system.num_input_ports(); ++i)
          out_ << (i ? "|" : "") << "<i" << i << "> " << Escape(system.get_input_port(i).name());
        out_ << "}|";
      }
      out_ << Escape(system.name());
      if (system.num_output_ports() > 0) {
        out_ << "|{";
        for (int i = 0; i < system.num_output_ports(); ++i)
          out_ << (i ? "|" : "") << "<o" << i << "> " << Escape(system.get_output_port(i).name());
        out_ << "}";
      }
      out_ << "}\"];\n";
      return;
    }
    const auto& d = static_cast<const Diagram&>(system);
    out_ << indent << "subgraph cluster_" << Id(system) << " {\n"
         << indent << "  label=\"" << Escape(system.name()) << "\"; style=rounded;\n";
    for (int i = 0; i < d.num_subsystems(); ++i) Emit(d.get_subsystem(i), indent + "  ");
    out_ << indent << "}\n";
    for (const Connection& c : d.connections()) {
      std::vector<std::string> ends;
      InputEnds(*c.destination, &ends);
      for (const std::string& end : ends)
        edges_.push_back(OutputEnd(*c.source) + " -> " + end + " [label=\"" +
                         Escape(c.source->name()) + "\"];");
    }
  }

  std::ostringstream out_;
  std::unordered_map<const System*, std::string> ids_;
  std::vector<std::string> edges_;
};

}  // namespace

std::string System::ToGraphviz() const { return DotWriter().Write(*this); }

}  // namespace handsim
