#include "framework/internal/plan.h"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/filtered_graph.hpp>
#include <boost/graph/strong_components.hpp>
#include <functional>
#include <sstream>

#include "framework/context.h"
#include "framework/diagram.h"
#include "framework/internal/leaf_system_attorney.h"

namespace handsim {

namespace {

// An edge of the output graph: output `from` feeds input `input` of the leaf owning output `to`,
// and `to` depends directly on that input.
struct EdgeInfo {
  int input_port;
};
using OutputGraph =
    boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property, EdgeInfo>;

struct Edge {
  int from, to, input_port;
};

// What the passes after AddEntry need of an output node, read off its leaf once (the leaves are
// spread over the heap: at 100k blocks each further visit is a cache miss per leaf).
struct NodeInfo {
  int entry;
  int port;
  bool vector;
  bool sampled;          ///< declared DependsOn::Sampled()
  bool continuous_only;  ///< its leaf has no discrete or abstract state
  bool time_only;        ///< its leaf has no state at all
  int offset = 0;        ///< vector: its first double; abstract: the index of its value
  int size = 0;
};

class Compiler {
 public:
  explicit Compiler(const System& root) : plan_(std::make_shared<Plan>()) { plan_->root = &root; }

  std::shared_ptr<const Plan> Run() {
    const Counts counts = Count(*plan_->root);
    plan_->entries.reserve(counts.entries);
    plan_->entry_of.reserve(counts.entries);
    // Sized once: at 100k blocks each doubling of these would be fresh pages to fault in.
    nodes_.reserve(counts.outputs);
    plan_->vector_calcs.reserve(counts.outputs);
    feedthrough_begin_.reserve(counts.outputs + 1);
    feedthrough_inputs_.reserve(counts.leaf_inputs);
    leaf_inputs_ = counts.leaf_inputs;
    discontinuous_.assign(counts.entries, 0);
    children_begin_.assign(counts.entries, -1);
    AddEntry(*plan_->root, -1);
    feedthrough_begin_.push_back(static_cast<int>(feedthrough_inputs_.size()));  // the last end
    ResolveDiagramOutputs();
    ResolveInputs();
    SortOutputs();
    FindDynamicsState();
    FlattenPortSources();
    return plan_;
  }

  void FlattenPortSources() {
    size_t total = 0;
    for (const SubsystemEntry& e : plan_->entries) total += e.inputs.size() + e.outputs.size();
    plan_->port_sources.reserve(total);
    for (SubsystemEntry& e : plan_->entries) {
      e.port_sources_begin = static_cast<int>(plan_->port_sources.size());
      plan_->port_sources.insert(plan_->port_sources.end(), e.inputs.begin(), e.inputs.end());
      plan_->port_sources.insert(plan_->port_sources.end(), e.outputs.begin(), e.outputs.end());
    }
  }

 private:
  struct Counts {
    size_t entries = 0, outputs = 0, leaf_inputs = 0;
  };
  static Counts Count(const System& system) {
    Counts n;
    n.entries = 1;
    if (system.is_diagram()) {
      const auto& d = static_cast<const Diagram&>(system);
      for (int i = 0; i < d.num_subsystems(); ++i) {
        const Counts c = Count(d.get_subsystem(i));
        n.entries += c.entries;
        n.outputs += c.outputs;
        n.leaf_inputs += c.leaf_inputs;
      }
    } else {
      n.outputs = static_cast<size_t>(system.num_output_ports());
      n.leaf_inputs = static_cast<size_t>(system.num_input_ports());
    }
    return n;
  }

  // Depth-first: assigns every leaf its slices of the flat arrays.
  void AddEntry(const System& system, int parent) {
    const int index = static_cast<int>(plan_->entries.size());
    plan_->entries.emplace_back();
    plan_->entry_of[&system] = index;
    {
      SubsystemEntry& e = plan_->entries.back();
      e.system = &system;
      e.parent = parent;
      e.xc.offset = plan_->num_xc;
      e.xd.offset = plan_->num_xd;
      e.inputs.resize(system.num_input_ports());
      e.outputs.resize(system.num_output_ports());
    }
    if (system.is_diagram()) {
      const auto& d = static_cast<const Diagram&>(system);
      const int first = static_cast<int>(child_entries_.size());
      children_begin_[index] = first;
      child_entries_.resize(first + d.num_subsystems());
      for (int i = 0; i < d.num_subsystems(); ++i) {
        child_entries_[first + i] = static_cast<int>(plan_->entries.size());
        AddEntry(d.get_subsystem(i), index);
      }
    } else {
      const auto& leaf = static_cast<const LeafSystem&>(system);
      SubsystemEntry& e = plan_->entries[index];
      e.leaf = &leaf;
      plan_->num_xc += leaf.num_continuous_states();
      for (int g = 0; g < leaf.num_discrete_groups(); ++g) {
        const int n = static_cast<int>(LeafSystemAttorney::initial_discrete_state(leaf, g).size());
        e.xd_groups.push_back({plan_->num_xd, n});
        plan_->num_xd += n;
      }
      for (int p = 0; p < leaf.num_parameters(); ++p) {
        e.parameter_offset.push_back(plan_->num_parameters);
        const int size = leaf.get_parameter_spec(ParameterIndex(p)).size();
        e.parameter_size.push_back(size);
        plan_->num_parameters += size;
      }
      e.abstract_state_begin = plan_->num_abstract_states;
      for (int i = 0; i < leaf.num_abstract_states(); ++i)
        plan_->abstract_state_models.push_back(
            &LeafSystemAttorney::initial_abstract_state(leaf, i));
      plan_->num_abstract_states += leaf.num_abstract_states();
      e.record_begin = plan_->num_records;
      for (int i = 0; i < leaf.num_records(); ++i)
        plan_->record_models.push_back(&LeafSystemAttorney::initial_record(leaf, i));
      plan_->num_records += leaf.num_records();
      CollectEvents(leaf, index);
      discontinuous_[index] = LeafSystemAttorney::discontinuity_calc(leaf) ? 1 : 0;
      // A leaf's calc sees only its own state: without discrete or abstract state, only its
      // inputs could bring a discrete change in.
      const bool continuous_only =
          leaf.num_discrete_groups() == 0 && leaf.num_abstract_states() == 0;
      const bool time_only = continuous_only && leaf.num_continuous_states() == 0;
      for (int p = 0; p < leaf.num_output_ports(); ++p) {
        const OutputPort& port = leaf.get_output_port(p);
        PortSource& src = e.outputs[p];
        if (const int whole = LeafSystemAttorney::output_slice_of(leaf, p); whole >= 0) {
          // A view into its whole output (declared before it): same node, same cache.
          src = e.outputs[whole];
          src.offset += LeafSystemAttorney::output_slice_start(leaf, p);
          src.size = port.size();
          continue;
        }
        src.kind = PortSource::kOutput;
        src.node = static_cast<int>(nodes_.size());
        nodes_.push_back(
            {index, p, port.is_vector(), port.depends_on().sampled(), continuous_only, time_only});
        AddFeedthrough(leaf, port);
        // The copy of the calc, in node order (Plan::vector_calcs): inline in the array for the
        // member-function calcs of DeclareVectorOutputPort, which allocate nothing.
        plan_->vector_calcs.push_back(port.is_vector()
                                          ? LeafSystemAttorney::vector_output_calc(leaf, p)
                                          : VectorOutputCalc());
        if (port.is_vector()) {
          src.vector = true;
          src.offset = plan_->num_output_doubles;
          src.size = port.size();
          plan_->num_output_doubles += port.size();
        } else {
          src.vector = false;
          src.abstract = plan_->num_abstract_outputs++;
          plan_->abstract_output_models.push_back(
              LeafSystemAttorney::abstract_output_model(leaf, p));
        }
        nodes_.back().offset = src.vector ? src.offset : src.abstract;
        nodes_.back().size = src.size;
      }
      if (leaf.num_continuous_states() > 0) plan_->derivative_entries.push_back(index);
    }
    SubsystemEntry& e = plan_->entries[index];
    e.xc.size = plan_->num_xc - e.xc.offset;
    e.xd.size = plan_->num_xd - e.xd.offset;
  }

  // The inputs the output `port` of `leaf` reads directly, as the next node's feedthrough list.
  void AddFeedthrough(const LeafSystem& leaf, const OutputPort& port) {
    const DependsOn& deps = port.depends_on();
    feedthrough_begin_.push_back(static_cast<int>(feedthrough_inputs_.size()));
    if (deps.all()) {
      for (int j = 0; j < leaf.num_input_ports(); ++j) feedthrough_inputs_.push_back(j);
    } else {
      for (const std::string& name : deps.names()) {
        if (!leaf.has_input_port(name))
          throw DiagramError("output '" + port.FullName() + "' is declared to depend on input '" +
                             name + "', which the system does not have");
        feedthrough_inputs_.push_back(leaf.get_input_port(name).index().value());
      }
    }
  }

  int EntryOf(const System& s) const { return plan_->entry_of.at(&s); }

  void ResolveDiagramOutputs() {
    // Children follow their parent in depth-first order: walk backwards so inner diagrams first.
    for (int i = static_cast<int>(plan_->entries.size()) - 1; i >= 0; --i) {
      SubsystemEntry& e = plan_->entries[i];
      if (e.leaf != nullptr) continue;
      const auto& d = static_cast<const Diagram&>(*e.system);
      for (int p = 0; p < d.num_output_ports(); ++p) {
        const OutputPort& inner = d.exported_output(OutputPortIndex(p));
        e.outputs[p] = plan_->entries[EntryOf(inner.system())].outputs[inner.index().value()];
      }
    }
  }

  void ResolveInputs() {
    // The root's inputs are fixed by the user on the Context.
    SubsystemEntry& root = plan_->entries[0];
    for (int k = 0; k < plan_->root->num_input_ports(); ++k) {
      const InputPort& port = plan_->root->get_input_port(k);
      PortSource& src = root.inputs[k];
      src.kind = PortSource::kFixed;
      src.fixed_slot = k;
      if (port.is_vector()) {
        src.vector = true;
        src.offset = plan_->num_fixed_doubles;
        src.size = port.size();
        plan_->num_fixed_doubles += port.size();
      } else {
        src.vector = false;
        src.abstract = plan_->num_fixed_abstract++;
        plan_->root_abstract_inputs.push_back(&port);
      }
    }
    // Parents before children: every child input is connected inside its parent or exported.
    // Each source is written straight into its destination's slot (the builder let no input be
    // driven twice); a slot still unwritten afterwards is an unconnected input.
    for (size_t i = 0; i < plan_->entries.size(); ++i) {
      if (plan_->entries[i].leaf != nullptr) continue;
      const auto& d = static_cast<const Diagram&>(*plan_->entries[i].system);
      const int* child = child_entries_.data() + children_begin_[i];  // subsystem -> entry
      for (const Connection& c : d.connections())
        plan_->entries[child[c.destination_subsystem]].inputs[c.destination_port] =
            plan_->entries[child[c.source_subsystem]].outputs[c.source_port];
      for (int k = 0; k < d.num_input_ports(); ++k)
        for (const InputPort* inner : d.exported_input(InputPortIndex(k)))
          plan_->entries[EntryOf(inner->system())].inputs[inner->index().value()] =
              plan_->entries[i].inputs[k];
      for (int c = 0; c < d.num_subsystems(); ++c) {
        const SubsystemEntry& ce = plan_->entries[child[c]];
        for (size_t j = 0; j < ce.inputs.size(); ++j)
          if (ce.inputs[j].kind == PortSource::kOutput && ce.inputs[j].node < 0)
            throw DiagramError("input port '" +
                               ce.system->get_input_port(static_cast<int>(j)).FullName() +
                               "' is not connected: connect an output to it or export it");
      }
    }
  }

  std::string NodeName(int node) const {
    const NodeInfo& n = nodes_[node];
    return plan_->entries[n.entry].system->get_output_port(n.port).FullName();
  }

  // The inputs output node `node` reads directly.
  std::pair<const int*, const int*> Feedthrough(int node) const {
    const int* base = feedthrough_inputs_.data();
    return {base + feedthrough_begin_[node], base + feedthrough_begin_[node + 1]};
  }

  // Depth-first, out-edges in the order they were added, as boost::topological_sort: the same
  // order, without a graph of one allocation per node. Returns false on a cycle.
  bool TopologicalOrder(const std::vector<Edge>& edges, std::vector<int>* reversed) const {
    const size_t n = nodes_.size();
    std::vector<int> first(n + 1, 0), targets(edges.size());
    for (const Edge& e : edges) ++first[e.from + 1];
    for (size_t v = 0; v < n; ++v) first[v + 1] += first[v];
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (const Edge& e : edges) targets[fill[e.from]++] = e.to;
    enum : char { kWhite, kGray, kBlack };
    std::vector<char> color(n, kWhite);
    std::vector<std::pair<int, int>> stack;  // (vertex, next out-edge)
    reversed->reserve(n);
    for (size_t root = 0; root < n; ++root) {
      if (color[root] != kWhite) continue;
      color[root] = kGray;
      stack.push_back({static_cast<int>(root), first[root]});
      while (!stack.empty()) {
        auto& [u, next] = stack.back();
        if (next == first[u + 1]) {
          color[u] = kBlack;
          reversed->push_back(u);
          stack.pop_back();
          continue;
        }
        const int v = targets[next++];
        if (color[v] == kGray) return false;
        if (color[v] == kWhite) {
          color[v] = kGray;
          stack.push_back({v, first[v]});
        }
      }
    }
    return true;
  }

  void SortOutputs() {
    std::vector<Edge>& edges = edges_;
    edges.reserve(leaf_inputs_);
    plan_->eval_order.reserve(nodes_.size());
    // The edges come out sorted by the node they feed: in_begin[node] is its first.
    std::vector<int>& in_begin = in_begin_;
    in_begin.resize(nodes_.size() + 1);
    for (size_t node = 0; node < nodes_.size(); ++node) {
      in_begin[node] = static_cast<int>(edges.size());
      const SubsystemEntry& e = plan_->entries[nodes_[node].entry];
      for (auto [j, end] = Feedthrough(static_cast<int>(node)); j != end; ++j) {
        const PortSource& src = e.inputs[*j];
        if (src.kind != PortSource::kOutput) continue;
        edges.push_back({src.node, static_cast<int>(node), *j});
      }
    }
    in_begin[nodes_.size()] = static_cast<int>(edges.size());
    std::vector<int> reversed;
    if (!TopologicalOrder(edges, &reversed)) {
      // Only now the graph that names the loop's ports.
      OutputGraph graph(nodes_.size());
      for (const Edge& e : edges) boost::add_edge(e.from, e.to, EdgeInfo{e.input_port}, graph);
      throw DiagramError(DescribeLoop(graph));
    }
    // Inputs come before their readers, so each node's inputs are classified before it.
    std::vector<char> sampled_node(nodes_.size(), 0), continuous_node(nodes_.size(), 0),
        time_node(nodes_.size(), 0);
    for (auto it = reversed.rbegin(); it != reversed.rend(); ++it) {
      const NodeInfo& n = nodes_[*it];
      bool sampled = n.sampled;
      bool continuous_only = n.continuous_only;
      bool time_only = n.time_only;
      for (int k = in_begin[*it]; k < in_begin[*it + 1]; ++k) {
        const int from = edges[k].from;
        if (!sampled_node[from]) sampled = false;
        if (!continuous_node[from]) continuous_only = false;
        if (!time_node[from]) time_only = false;
      }
      sampled_node[*it] = sampled;
      continuous_node[*it] = continuous_only;
      time_node[*it] = time_only;
      plan_->eval_order.push_back({n.entry, n.port, n.offset, n.size, n.vector,
                                   static_cast<int>(*it), sampled, continuous_only, time_only,
                                   nullptr});
    }
    for (EvalStep& step : plan_->eval_order) {
      if (step.vector) step.vector_calc = &plan_->vector_calcs[step.node];
      if (step.vector && step.sampled) {
        plan_->sampled_vector_nodes.push_back(step.node);
        plan_->max_sampled_size = std::max(plan_->max_sampled_size, step.size);
      }
    }
    plan_->output_nodes.resize(nodes_.size());
    for (const EvalStep& step : plan_->eval_order) plan_->output_nodes[step.node] = step;
  }

  // Marks every leaf whose discrete state the derivatives or witness guards can see: the leaf
  // itself, and every leaf upstream of its inputs through direct-feedthrough outputs.
  void FindDynamicsState() {
    std::vector<char> seen_node(nodes_.size(), 0), influencing(plan_->entries.size(), 0);
    std::vector<int> stack;
    auto visit_input = [&](int entry, int j) {
      const PortSource& src = plan_->entries[entry].inputs[j];
      if (src.kind == PortSource::kOutput && !seen_node[src.node]) {
        seen_node[src.node] = 1;
        stack.push_back(src.node);
      }
    };
    auto start = [&](int entry) {
      influencing[entry] = 1;
      for (size_t j = 0; j < plan_->entries[entry].inputs.size(); ++j)
        visit_input(entry, static_cast<int>(j));
    };
    for (int e : plan_->derivative_entries) start(e);
    for (const WitnessEntry& w : plan_->witnesses)
      if (!influencing[w.entry]) start(w.entry);
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      influencing[nodes_[node].entry] = 1;
      for (int k = in_begin_[node]; k < in_begin_[node + 1]; ++k)  // its feedthrough inputs
        if (const int from = edges_[k].from; !seen_node[from]) {
          seen_node[from] = 1;
          stack.push_back(from);
        }
    }
    // A jump the derivatives and witnesses cannot see needs no stop (a source logged only, or
    // read only by a sample-and-hold's update).
    for (size_t i = 0; i < plan_->entries.size(); ++i)
      if (influencing[i] && discontinuous_[i])
        plan_->discontinuity_entries.push_back(static_cast<int>(i));
    for (size_t i = 0; i < plan_->entries.size(); ++i) {
      const SubsystemEntry& e = plan_->entries[i];
      if (e.leaf == nullptr || !influencing[i] || e.xd.size == 0) continue;
      if (!plan_->dynamics_xd.empty() &&
          plan_->dynamics_xd.back().offset + plan_->dynamics_xd.back().size == e.xd.offset)
        plan_->dynamics_xd.back().size += e.xd.size;
      else
        plan_->dynamics_xd.push_back(e.xd);
    }
  }

  // Names every port on one algebraic loop, in order around the loop.
  std::string DescribeLoop(const OutputGraph& graph) const {
    std::vector<int> component(boost::num_vertices(graph));
    boost::strong_components(graph, component.data());
    // The loop lives in a component with a cycle: more than one node, or a self-edge.
    std::vector<int> count(component.size() + 1, 0);
    for (int c : component) ++count[c];
    int start = -1;
    for (size_t v = 0; v < component.size() && start < 0; ++v) {
      if (count[component[v]] > 1) start = static_cast<int>(v);
      for (auto [ei, ee] = boost::out_edges(v, graph); ei != ee && start < 0; ++ei)
        if (boost::target(*ei, graph) == v) start = static_cast<int>(v);
    }
    const int comp = component[start];
    auto in_component = [&](OutputGraph::vertex_descriptor v) { return component[v] == comp; };
    boost::filtered_graph<OutputGraph, boost::keep_all, std::function<bool(size_t)>> sub(
        graph, boost::keep_all(), in_component);
    std::vector<OutputGraph::vertex_descriptor> pred(boost::num_vertices(graph));
    for (size_t v = 0; v < pred.size(); ++v) pred[v] = v;
    boost::breadth_first_search(sub, start,
                                boost::visitor(boost::make_bfs_visitor(boost::record_predecessors(
                                    pred.data(), boost::on_tree_edge()))));
    // Find an edge u -> start closing the loop; walk predecessors back from u.
    int last = -1, closing_input = -1;
    for (size_t u = 0; u < pred.size() && last < 0; ++u) {
      if (!in_component(u)) continue;
      for (auto [ei, ee] = boost::out_edges(u, graph); ei != ee; ++ei)
        if (static_cast<int>(boost::target(*ei, graph)) == start) {
          last = static_cast<int>(u);
          closing_input = graph[*ei].input_port;
          break;
        }
    }
    std::vector<int> path;
    for (int v = last; v != start; v = static_cast<int>(pred[v])) path.push_back(v);
    path.push_back(start);
    std::reverse(path.begin(), path.end());
    auto input_name = [&](int to_node, int input) {
      const NodeInfo& n = nodes_[to_node];
      return plan_->entries[n.entry].system->get_input_port(input).FullName();
    };
    std::ostringstream msg;
    msg << "algebraic loop: ";
    for (size_t i = 0; i < path.size(); ++i) {
      msg << NodeName(path[i]) << " -> ";
      const int next = (i + 1 < path.size()) ? path[i + 1] : start;
      int input = closing_input;
      if (i + 1 < path.size())
        for (auto [ei, ee] = boost::out_edges(path[i], graph); ei != ee; ++ei)
          if (static_cast<int>(boost::target(*ei, graph)) == next) input = graph[*ei].input_port;
      msg << input_name(next, input) << " -> ";
    }
    msg << NodeName(start)
        << ". Every output on it depends directly on its input; break the loop with a block "
           "whose output does not (an Integrator, a ZeroOrderHold, a state-space block with D=0)";
    return msg.str();
  }

  // The leaf's events and witnesses, in entry order (AddEntry meets the leaves in that order).
  void CollectEvents(const LeafSystem& leaf, int i) {
    for (const EventSpec& ev : LeafSystemAttorney::events(leaf)) {
      EventEntry entry{i, ev};
      switch (ev.trigger) {
        case EventTrigger::kPeriodic:
          plan_->periodic_events.push_back(entry);
          break;
        case EventTrigger::kPerStep:
          plan_->per_step_events.push_back(entry);
          break;
        case EventTrigger::kInitialization:
          plan_->initialization_events.push_back(entry);
          break;
      }
    }
    for (size_t w = 0; w < LeafSystemAttorney::witnesses(leaf).size(); ++w)
      plan_->witnesses.push_back({i, static_cast<int>(w)});
  }

  std::shared_ptr<Plan> plan_;
  std::vector<NodeInfo> nodes_;
  size_t leaf_inputs_ = 0;  ///< input ports of all leaves: the usual size of the feedthrough lists
  /// Per output node: the inputs it reads, feedthrough_inputs_[begin[node], begin[node + 1]).
  std::vector<int> feedthrough_inputs_, feedthrough_begin_;
  std::vector<char> discontinuous_;  ///< per entry: a leaf that declares discontinuity times
  /// Per diagram entry: its subsystems' entries, child_entries_[children_begin_[entry] + i].
  std::vector<int> child_entries_, children_begin_;
  /// The output graph: edge from -> to where `to` reads `from` directly, sorted by `to`; the
  /// edges into node k are edges_[in_begin_[k], in_begin_[k + 1]).
  std::vector<Edge> edges_;
  std::vector<int> in_begin_;
};

std::string FirstNonFinite(const ConstVectorView& v, int* index) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) {
      *index = static_cast<int>(i);
      std::ostringstream s;
      s << v[i];
      return s.str();
    }
  *index = -1;
  return "";
}

}  // namespace

std::shared_ptr<const Plan> Plan::Compile(const System& root) { return Compiler(root).Run(); }

namespace {
[[noreturn]] void ReportNonFinite(const ContextStorage& s, const EvalStep& step) {
  const ConstVectorView y(s.outputs.data() + step.offset, step.size);
  int i = -1;
  const std::string value = FirstNonFinite(y, &i);
  std::ostringstream msg;
  msg << "output port '"
      << s.plan->entries[step.entry].system->get_output_port(step.port).FullName() << "' [" << i
      << "] is " << value << " at t = " << s.time;
  throw SimulationError(msg.str());
}
}  // namespace

namespace internal {
void ComputeOutput(ContextFastPath& fast, int node) {
  ContextStorage& s = static_cast<ContextStorage&>(fast);  // every storage is a ContextStorage
  const EvalStep& step = s.plan->output_nodes[node];
  const Context& view = *s.views[step.entry];
  if (!step.vector) {
    LeafSystemAttorney::abstract_output_calc(*s.plan->entries[step.entry].leaf, step.port)(
        view, s.abstract_outputs[step.offset].get());
    s.port_versions[node] = s.version;
    return;
  }
  double* y = s.outputs.data() + step.offset;
  (*step.vector_calc)(view, VectorView(y, step.size));
  for (int i = 0; i < step.size; ++i)
    if (!std::isfinite(y[i])) [[unlikely]]
      ReportNonFinite(s, step);
  s.port_versions[node] = s.version;
}
}  // namespace internal

namespace {
// Past this many leaves with state a diagram no longer fits in the caches, and each leaf object
// (its vtable pointer, its members) is a miss: ask for those of a few leaves ahead, and of the
// leaves that feed them, while computing the current one.
constexpr size_t kPrefetchFrom = 4096;
constexpr size_t kPrefetchAhead = 8;

void PrefetchLeaf(const Plan& plan, int e) {
  const SubsystemEntry& entry = plan.entries[e];
  __builtin_prefetch(entry.leaf);
  for (const PortSource& in : entry.inputs)
    if (in.kind == PortSource::kOutput)
      __builtin_prefetch(plan.entries[plan.output_nodes[in.node].entry].leaf);
}
}  // namespace

void CheckSampledOutputs(ContextStorage& s, double* scratch) {
  const Plan& plan = *s.plan;
  for (int node : plan.sampled_vector_nodes) {
    // Only a value kept from an earlier version relies on the promise; one computed at this
    // version (or stale, to be computed when read) does not.
    if (s.port_versions[node] == s.version || !s.OutputCurrent(node)) continue;
    const EvalStep& step = plan.output_nodes[node];
    const double* cached = s.outputs.data() + step.offset;
    // Starts from the cached value, so that only what the calculation writes can differ.
    std::copy(cached, cached + step.size, scratch);
    (*step.vector_calc)(*s.views[step.entry], VectorView(scratch, step.size));
    for (int i = 0; i < step.size; ++i) {
      if (scratch[i] == cached[i]) continue;
      std::ostringstream msg;
      msg.precision(17);
      msg << "output port '"
          << plan.entries[step.entry].system->get_output_port(step.port).FullName()
          << "' is declared DependsOn::Sampled(), but its value changed between events: [" << i
          << "] was " << cached[i] << " when kept, " << scratch[i]
          << " recomputed at t = " << s.time
          << ". A sampled output may read only discrete and abstract state, parameters and "
             "sampled inputs, never the time or the continuous state: remove .Sampled() from "
             "the port's declaration, or compute the value in a discrete update (found by the "
             "sampled-output check, SimulatorConfig::check_sampled_outputs)";
      throw SimulationError(msg.str());
    }
  }
}

void ComputeTimeDerivatives(ContextStorage& s) {
  const Plan& plan = *s.plan;
  const std::vector<int>& order = plan.derivative_entries;
  const size_t n = order.size();
  // Two loops, so that a small diagram's runs exactly the instructions it always did.
  if (n < kPrefetchFrom) {
    for (int e : order) {
      const SubsystemEntry& entry = plan.entries[e];
      LeafSystemAttorney::DoCalcTimeDerivatives(
          *entry.leaf, *s.views[e], VectorView(s.xcdot_active + entry.xc.offset, entry.xc.size));
    }
  } else {
    for (size_t k = 0; k < n; ++k) {
      if (k + kPrefetchAhead < n) PrefetchLeaf(plan, order[k + kPrefetchAhead]);
      const int e = order[k];
      const SubsystemEntry& entry = plan.entries[e];
      LeafSystemAttorney::DoCalcTimeDerivatives(
          *entry.leaf, *s.views[e], VectorView(s.xcdot_active + entry.xc.offset, entry.xc.size));
    }
  }
  ConstVectorView all(s.xcdot_active, plan.num_xc);
  if (!all.allFinite()) {
    for (int e : plan.derivative_entries) {
      const SubsystemEntry& entry = plan.entries[e];
      int i = -1;
      std::string value =
          FirstNonFinite(ConstVectorView(s.xcdot_active + entry.xc.offset, entry.xc.size), &i);
      if (i >= 0) {
        std::ostringstream msg;
        msg << "time derivative [" << i << "] of system '" << entry.system->path() << "' is "
            << value << " at t = " << s.time << " (state:";
        for (int k = 0; k < entry.xc.size; ++k) msg << ' ' << s.xc_active[entry.xc.offset + k];
        msg << ")";
        throw SimulationError(msg.str());
      }
    }
  }
}

}  // namespace handsim
