// The compiled form of a root System: where every leaf's state, parameters and outputs live in the
// Context's flat arrays, where every input reads from, the order in which outputs are computed,
// and the list of events and witnesses. Computed once (Diagram::Build, or a leaf's first Context)
// and shared, immutable, by every Context of that system.
#pragma once

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "framework/internal/context_storage.h"
#include "framework/leaf_system.h"
#include "framework/port_source.h"

namespace handsim {

/// One system of the tree (the root first, then depth first).
struct SubsystemEntry {
  const System* system = nullptr;
  const LeafSystem* leaf = nullptr;  ///< null for a diagram
  int parent = -1;
  Range xc;                           ///< continuous state of the whole subtree
  Range xd;                           ///< discrete state of the whole subtree
  std::vector<Range> xd_groups;       ///< leaf: each declared discrete vector
  std::vector<int> parameter_offset;  ///< leaf: first double of each declared parameter
  std::vector<int> parameter_size;    ///< leaf: number of doubles of each parameter
  int abstract_state_begin = 0;
  int record_begin = 0;
  std::vector<PortSource> inputs;
  std::vector<PortSource> outputs;
  /// Where inputs and outputs start in Plan::port_sources (copies in entry order, read by the
  /// Contexts: a derivative evaluation then streams through them instead of visiting one small
  /// heap vector per leaf).
  int port_sources_begin = 0;
};

struct EventEntry {
  int entry;  ///< subsystem entry of the leaf that declared it
  EventSpec spec;
};

struct WitnessEntry {
  int entry;
  int witness;  ///< index into the leaf's witnesses()
};

struct EvalStep {
  int entry;
  int port;
  int offset;  ///< vector output: first double; abstract: index of the value
  int size;
  bool vector;
  int node;  ///< PortSource::node of this output
  /// Declared DependsOn::Sampled() and fed only by sampled outputs or fixed inputs: its value
  /// changes only when the discrete or abstract state, a parameter or a fixed input does.
  bool sampled;
  /// Of a leaf without discrete or abstract state, and fed only by such outputs or fixed inputs:
  /// its value cannot change when only the discrete state does.
  bool continuous_only;
  /// Of a leaf without any state, and fed only by such outputs or fixed inputs: a function of
  /// the time and the parameters.
  bool time_only;
  /// Vector output: the leaf's calc, resolved once (the hot path calls it for every compute);
  /// points into Plan::vector_calcs.
  const VectorOutputCalc* vector_calc = nullptr;
};

struct Plan {
  const System* root = nullptr;
  std::vector<SubsystemEntry> entries;
  // A node map, not a flat table: the leaves are allocated in the order they are added, so
  // their addresses, and with them the buckets, are visited almost in sequence while the plan is
  // compiled (a flat table's scattered probes were slower at 200k blocks).
  std::unordered_map<const System*, int> entry_of;  ///< system -> its index in entries
  /// Every entry's inputs then outputs, in entry order (SubsystemEntry::port_sources_begin).
  std::vector<PortSource> port_sources;
  std::vector<EvalStep> eval_order;    ///< every leaf output, inputs before their readers
  std::vector<EvalStep> output_nodes;  ///< the same steps indexed by PortSource::node
  /// Per node: a copy of the leaf's vector calc (empty for abstract outputs). Copies, in node
  /// order, so that the calls of one evaluation read them as a stream; the leaves' own are spread
  /// over the heap, one per leaf, and missing the cache on each was most of a large diagram's
  /// step.
  std::vector<VectorOutputCalc> vector_calcs;
  std::vector<int> derivative_entries;  ///< leaves with continuous state
  /// Vector output nodes kept across derivative evaluations (EvalStep::sampled), for the
  /// sampled-output check.
  std::vector<int> sampled_vector_nodes;
  int max_sampled_size = 0;  ///< the largest of them
  /// Discrete state that the derivatives or witness guards can read (their own leaf's, or
  /// through outputs). Only a change there restarts the integrator.
  std::vector<Range> dynamics_xd;
  std::vector<EventEntry> periodic_events;
  std::vector<EventEntry> per_step_events;
  std::vector<EventEntry> initialization_events;
  std::vector<WitnessEntry> witnesses;
  /// Leaves that declare discontinuity times and whose outputs the derivatives or a witness
  /// guard read (through direct feedthrough): only their jumps stop the integrator. Empty for
  /// most diagrams, which then do no work for jumps.
  std::vector<int> discontinuity_entries;
  int num_xc = 0, num_xd = 0, num_parameters = 0, num_output_doubles = 0;
  int num_abstract_outputs = 0, num_abstract_states = 0, num_records = 0;
  int num_fixed_doubles = 0, num_fixed_abstract = 0;
  std::vector<const AbstractValue*> abstract_output_models;  ///< owned by the leaves
  std::vector<const AbstractValue*> abstract_state_models;
  std::vector<const AbstractValue*> record_models;
  std::vector<const InputPort*> root_abstract_inputs;  ///< fixed abstract slot -> the port

  /// Flattens `root`, resolves every connection and sorts the outputs. Throws DiagramError for
  /// an unconnected input or an algebraic loop (listing every port on it).
  static std::shared_ptr<const Plan> Compile(const System& root);
};

// internal::ComputeOutput(storage, node) (declared in context.h) computes one leaf output for
// the storage's current version, pulling the inputs it reads (each cached per port, so only what
// is read is computed); it throws SimulationError naming the port if a vector output is not
// finite.
/// Computes the derivatives of every leaf into storage.xcdot_active; the outputs they read are
/// computed on demand (an output nothing upstream of a derivative reads is not computed).
void ComputeTimeDerivatives(ContextStorage& storage);
/// The sampled-output check (SimulatorConfig::check_sampled_outputs): recomputes, into `scratch`
/// (Plan::max_sampled_size doubles), every sampled vector output kept from an earlier version
/// and throws SimulationError naming the port at the first element that differs.
void CheckSampledOutputs(ContextStorage& storage, double* scratch);

}  // namespace handsim
