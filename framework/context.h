// Context: everything about one simulation of a System that can change -- time, continuous and
// discrete state, abstract state, parameters, fixed input values and the output cache -- in flat
// preallocated arrays (one allocation when created, none while simulating). A Context object is a
// view of one system of the tree onto that shared storage; the root view owns it.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "framework/abstract_value.h"
#include "framework/port.h"
#include "framework/port_source.h"
#include "framework/type_safe_index.h"
#include "framework/types.h"

namespace handsim {

class System;
class Context;
struct Plan;
struct SubsystemEntry;

/// The flat storage shared by every view of one Context tree. Engine-internal.
struct ContextStorage {
  std::shared_ptr<const Plan> plan;
  double time = 0;
  Vector xc;
  double* xc_active = nullptr;     ///< normally xc.data(); the integrator's vector inside a RHS
  double* xcdot_active = nullptr;  ///< where derivatives are written
  Vector xd, xd_next;
  Vector parameters;
  Vector outputs;
  Vector fixed;
  std::vector<char> fixed_set;
  std::vector<std::unique_ptr<AbstractValue>> abstract_outputs;
  std::vector<std::unique_ptr<AbstractValue>> abstract_states;
  std::vector<std::unique_ptr<AbstractValue>> records;
  std::vector<std::unique_ptr<AbstractValue>> fixed_abstract;
  std::uint64_t version = 1;  ///< bumped by every change of time, state or parameters
  /// Per leaf output (PortSource::node): the version its cached value was computed for.
  std::vector<std::uint64_t> port_versions;
  /// Bumped when state, time, parameters or fixed inputs are changed through the Context's own
  /// setters (not by the integrator): tells the Simulator to restart its integrator.
  std::uint64_t external_changes = 0;
  std::vector<Context*> views;  ///< one per subsystem entry, root first
  /// Owns views[1..], in one block in entry order: a derivative evaluation visits the leaves in
  /// that order, so their views are read as a stream rather than scattered over the heap.
  std::unique_ptr<Context[]> subsystem_views;

  /// The version at the last change of discrete or abstract state, parameters or fixed inputs:
  /// a sampled output (EvalStep::sampled) computed since then is still current.
  std::uint64_t sampled_epoch = 1;
  /// The version at the last change of time, continuous state, parameters or fixed inputs: an
  /// output that cannot see discrete or abstract state (EvalStep::continuous_only) computed since
  /// then is still current.
  std::uint64_t continuous_epoch = 1;
  /// The version at the last change of time, parameters or fixed inputs: an output that sees no
  /// state at all (EvalStep::time_only) computed since then is still current.
  std::uint64_t time_epoch = 1;

  /// Something may have changed: every cached output is stale.
  void Invalidate() {
    sampled_epoch = continuous_epoch = time_epoch = ++version;
    UpdateCurrentSince();
  }
  /// The time and the continuous state may have changed: sampled outputs stay current.
  void TimeOrContinuousStateChanged() {
    continuous_epoch = time_epoch = ++version;
    UpdateCurrentSince();
  }
  /// Only the continuous state changed, not the time: time-only outputs stay current too.
  void ContinuousStateChanged() {
    continuous_epoch = ++version;
    UpdateCurrentSince();
  }
  /// Only the discrete state changed (the Simulator's commit of discrete updates): outputs that
  /// cannot see it stay current.
  void DiscreteStateChanged() {
    sampled_epoch = ++version;
    UpdateCurrentSince();
  }
  void Changed() {
    Invalidate();
    ++external_changes;
  }
  /// Per leaf output: which of the epochs above it may outlive (copies of the plan's flags).
  static constexpr char kSampledNode = 1, kContinuousOnlyNode = 2, kTimeOnlyNode = 4;
  std::vector<char> node_flags;
  /// Per combination of the flags above: the oldest version a cached value with those flags may
  /// have and still be current -- the least of the epochs it may outlive, or `version` for none.
  /// Kept up to date by the four changes above (a few per step), so that the check below (many
  /// per derivative evaluation) is one comparison.
  std::uint64_t current_since[8] = {1, 1, 1, 1, 1, 1, 1, 1};
  void UpdateCurrentSince() {
    for (int flags = 0; flags < 8; ++flags) {
      std::uint64_t since = version;
      if ((flags & kSampledNode) && sampled_epoch < since) since = sampled_epoch;
      if ((flags & kContinuousOnlyNode) && continuous_epoch < since) since = continuous_epoch;
      if ((flags & kTimeOnlyNode) && time_epoch < since) since = time_epoch;
      current_since[flags] = since;
    }
  }
  bool OutputCurrent(int node) const {
    return port_versions[node] >= current_since[static_cast<unsigned char>(node_flags[node])];
  }
};

/// Computes one leaf output (PortSource::node `node`) for the storage's current version (defined
/// with the Plan, in plan.cc).
void ComputeOutput(ContextStorage& storage, int node);

/// The next discrete state of one leaf, written by its discrete-update handlers.
class DiscreteValues {
 public:
  DiscreteValues(double* base, const std::vector<Range>* groups) : base_(base), groups_(groups) {}
  int num_groups() const;
  VectorView get_mutable_vector(DiscreteStateIndex group = DiscreteStateIndex(0));
  ConstVectorView get_vector(DiscreteStateIndex group = DiscreteStateIndex(0)) const;

 private:
  double* base_;
  const std::vector<Range>* groups_;
};

class Context {
 public:
  Context(ContextStorage* storage, int entry);
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  const System& system() const;
  bool is_root() const { return entry_ == 0; }

  // ---- Time ----
  double get_time() const { return storage_->time; }
  void SetTime(double t);

  // ---- Continuous state (of this system's whole subtree) ----
  int num_continuous_states() const;
  ConstVectorView get_continuous_state() const {
    return ConstVectorView(storage_->xc_active + xc_.offset, xc_.size);
  }
  VectorView get_mutable_continuous_state();
  void SetContinuousState(const Vector& x);

  // ---- Discrete state: a leaf's declared groups; for a diagram, group 0 is the whole subtree ----
  int num_discrete_groups() const;
  ConstVectorView get_discrete_state(DiscreteStateIndex group = DiscreteStateIndex(0)) const {
    // The hot path: a leaf's own group (discrete-update handlers read it at every sample).
    const int g = group.value();
    if (static_cast<unsigned>(g) < static_cast<unsigned>(num_xd_groups_))
      return ConstVectorView(storage_->xd.data() + xd_groups_[g].offset, xd_groups_[g].size);
    return GetDiscreteStateSlow(group);
  }
  VectorView get_mutable_discrete_state(DiscreteStateIndex group = DiscreteStateIndex(0));

  // ---- Abstract state and records (leaf only) ----
  template <class T>
  const T& get_abstract_state(AbstractStateIndex index) const {
    return abstract_state(index).get<T>();
  }
  template <class T>
  T& get_mutable_abstract_state(AbstractStateIndex index) {
    storage_->Changed();
    return abstract_state(index).get_mutable<T>();
  }
  /// Records (logs) may be written from publish events through a const Context: they are not
  /// part of the state and no dynamics may depend on them.
  template <class T>
  T& get_mutable_record(RecordIndex index) const {
    return record(index).get_mutable<T>();
  }

  // ---- Numeric parameters (leaf only) ----
  ConstVectorView get_numeric_parameter(ParameterIndex index) const {
    // One unsigned comparison checks both bounds; blocks read parameters at every evaluation.
    const int i = index.value();
    if (static_cast<unsigned>(i) < static_cast<unsigned>(num_parameters_))
      return ConstVectorView(parameter_base_ + parameter_offset_[i], parameter_size_[i]);
    return BadParameter(index);
  }
  double get_numeric_parameter_scalar(ParameterIndex index) const {
    return get_numeric_parameter(index)[0];
  }
  ConstMatrixView get_numeric_parameter_matrix(ParameterIndex index) const;
  /// Sets a parameter, checking its shape and range; throws DiagramError naming the parameter,
  /// its unit and its valid range.
  void SetNumericParameter(ParameterIndex index, const Matrix& value);
  void SetNumericParameter(ParameterIndex index, double value) {
    SetNumericParameter(index, Matrix::Constant(1, 1, value));
  }

  // ---- Ports ----
  ConstVectorView EvalVectorInput(InputPortIndex index) const {
    // The hot path: an input driven by a vector output, computed if its cache is stale.
    const int i = index.value();
    if (static_cast<unsigned>(i) < static_cast<unsigned>(num_inputs_)) {
      const PortSource& src = inputs_[i];
      if (src.kind == PortSource::kOutput && src.vector) {
        if (!storage_->OutputCurrent(src.node)) ComputeOutput(*storage_, src.node);
        return ConstVectorView(storage_->outputs.data() + src.offset, src.size);
      }
    }
    return EvalVectorInputSlow(index);
  }
  const AbstractValue& EvalAbstractInput(InputPortIndex index) const;
  ConstVectorView EvalVectorOutput(OutputPortIndex index) const {
    const int i = index.value();
    if (static_cast<unsigned>(i) < static_cast<unsigned>(num_outputs_)) {
      const PortSource& src = outputs_[i];
      if (src.vector) {
        if (!storage_->OutputCurrent(src.node)) ComputeOutput(*storage_, src.node);
        return ConstVectorView(storage_->outputs.data() + src.offset, src.size);
      }
    }
    EvalVectorOutputSlow(index);
  }
  const AbstractValue& EvalAbstractOutput(OutputPortIndex index) const {
    const int i = index.value();
    if (static_cast<unsigned>(i) < static_cast<unsigned>(num_outputs_)) {
      const PortSource& src = outputs_[i];
      if (!src.vector) {
        if (!storage_->OutputCurrent(src.node)) ComputeOutput(*storage_, src.node);
        return *storage_->abstract_outputs[src.abstract];
      }
    }
    EvalAbstractOutputSlow(index);
  }
  /// Gives a value to an input of the root system (which nothing else drives), by typed index
  /// or by position (as System::get_input_port).
  void FixInputPort(InputPortIndex index, const Vector& value);
  void FixInputPort(InputPortIndex index, const AbstractValue& value);
  void FixInputPort(int index, const Vector& value) { FixInputPort(InputPortIndex(index), value); }
  void FixInputPort(int index, const AbstractValue& value) {
    FixInputPort(InputPortIndex(index), value);
  }

  // ---- The tree ----
  const Context& GetSubsystemContext(const System& subsystem) const;
  Context& GetMutableSubsystemContext(const System& subsystem);
  Context& root() { return *storage_->views[0]; }
  const Context& root() const { return *storage_->views[0]; }

  /// A deep copy of the whole tree (call on any view; returns the root of the copy).
  std::unique_ptr<Context> Clone() const;
  /// Copies time, state, parameters and fixed inputs from `other`, a context of the same system.
  void SetFrom(const Context& other);

  // ---- Engine access ----
  ContextStorage& storage() const { return *storage_; }
  const SubsystemEntry& entry() const;
  int entry_index() const { return entry_; }

 private:
  friend class State;
  Context() = default;  // for MakeContext's block of views, each then Bind()-ed
  void Bind(ContextStorage* storage, int entry);
  AbstractValue& abstract_state(AbstractStateIndex index) const;
  AbstractValue& record(RecordIndex index) const;
  const PortSource& InputSource(InputPortIndex index) const;
  void EnsureOutput(const PortSource& src) const;

  ConstVectorView EvalVectorInputSlow(InputPortIndex index) const;
  [[noreturn]] void EvalVectorOutputSlow(OutputPortIndex index) const;
  [[noreturn]] void EvalAbstractOutputSlow(OutputPortIndex index) const;
  [[noreturn]] ConstVectorView BadParameter(ParameterIndex index) const;
  ConstVectorView GetDiscreteStateSlow(DiscreteStateIndex group) const;

  ContextStorage* storage_ = nullptr;
  int entry_ = 0;
  const PortSource* inputs_ = nullptr;  ///< this system's input sources, for the fast path
  int num_inputs_ = 0;
  const PortSource* outputs_ = nullptr;  ///< this system's outputs, for the fast path
  int num_outputs_ = 0;
  Range xc_;  ///< this system's continuous state
  /// storage_->parameters.data(): allocated once with the storage, never moved (SetFrom
  /// assigns values of the same size).
  const double* parameter_base_ = nullptr;
  const int* parameter_offset_ = nullptr;  ///< leaf: where each parameter starts
  const int* parameter_size_ = nullptr;
  int num_parameters_ = 0;
  const Range* xd_groups_ = nullptr;       ///< leaf: its discrete groups, for the fast path
  int num_xd_groups_ = 0;                  ///< 0 for a diagram (its one group takes the slow path)
  std::unique_ptr<ContextStorage> owned_;  // root only

  friend std::unique_ptr<Context> MakeContext(const std::shared_ptr<const Plan>& plan);
};

/// The mutable state of one leaf, given to unrestricted-update and witness handlers. Writes take
/// effect at once.
class State {
 public:
  explicit State(Context* context) : context_(context) {}
  VectorView get_mutable_continuous_state() { return context_->get_mutable_continuous_state(); }
  VectorView get_mutable_discrete_state(DiscreteStateIndex group = DiscreteStateIndex(0)) {
    return context_->get_mutable_discrete_state(group);
  }
  template <class T>
  T& get_mutable_abstract_state(AbstractStateIndex index) {
    return context_->get_mutable_abstract_state<T>(index);
  }

 private:
  Context* context_;
};

/// Allocates the storage and views of a context for `plan` with every value at its default.
std::unique_ptr<Context> MakeContext(const std::shared_ptr<const Plan>& plan);

}  // namespace handsim
