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

struct ContextStorage;  // the whole storage: framework/internal/context_storage.h (not installed)

namespace internal {

/// The members of a Context tree's storage that Context's inline accessors read (time, state,
/// cached outputs and their currency), so that those accessors stay inline. The engine's
/// ContextStorage derives from it and keeps it current. Not part of the API: user code must not
/// depend on it.
struct ContextFastPath {
  double time = 0;
  double* xc_active = nullptr;     ///< normally xc's data; the integrator's vector inside a RHS
  double* xcdot_active = nullptr;  ///< where derivatives are written
  Vector xd;                       ///< the discrete state
  Vector outputs;                  ///< the cached vector outputs
  /// Per leaf output (PortSource::node): the version its cached value was computed for.
  std::vector<std::uint64_t> port_versions;
  /// Per leaf output: which epochs of the storage it may outlive (ContextStorage::k...Node).
  std::vector<char> node_flags;
  /// Per combination of node flags: the oldest version a cached value with those flags may have
  /// and still be current (ContextStorage keeps it up to date), so that the check below is one
  /// comparison.
  std::uint64_t current_since[8] = {1, 1, 1, 1, 1, 1, 1, 1};
  std::vector<std::unique_ptr<AbstractValue>> abstract_outputs;
  std::vector<Context*> views;  ///< one per subsystem entry, root first

  bool OutputCurrent(int node) const {
    return port_versions[node] >= current_since[static_cast<unsigned char>(node_flags[node])];
  }
};

/// Computes one leaf output (PortSource::node `node`) for the storage's current version (defined
/// with the Plan, in plan.cc).
void ComputeOutput(ContextFastPath& storage, int node);

}  // namespace internal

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

  const System& system() const { return *system_; }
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
    MarkChanged();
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
        if (!storage_->OutputCurrent(src.node)) internal::ComputeOutput(*storage_, src.node);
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
        if (!storage_->OutputCurrent(src.node)) internal::ComputeOutput(*storage_, src.node);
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
        if (!storage_->OutputCurrent(src.node)) internal::ComputeOutput(*storage_, src.node);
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
  ContextStorage& storage() const;
  const SubsystemEntry& entry() const;
  int entry_index() const { return entry_; }

 private:
  friend class State;
  Context() = default;  // for MakeContext's block of views, each then Bind()-ed
  void Bind(ContextStorage* storage, int entry);
  void MarkChanged();
  AbstractValue& abstract_state(AbstractStateIndex index) const;
  AbstractValue& record(RecordIndex index) const;
  const PortSource& InputSource(InputPortIndex index) const;
  void EnsureOutput(const PortSource& src) const;

  ConstVectorView EvalVectorInputSlow(InputPortIndex index) const;
  [[noreturn]] void EvalVectorOutputSlow(OutputPortIndex index) const;
  [[noreturn]] void EvalAbstractOutputSlow(OutputPortIndex index) const;
  [[noreturn]] ConstVectorView BadParameter(ParameterIndex index) const;
  ConstVectorView GetDiscreteStateSlow(DiscreteStateIndex group) const;

  internal::ContextFastPath* storage_ = nullptr;  ///< the tree's ContextStorage
  const System* system_ = nullptr;  ///< the system this context is of (a leaf's calcs read it)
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
