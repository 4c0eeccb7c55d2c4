// The flat storage shared by every view of one Context tree (engine-internal, not installed).
// Context's inline accessors read only the part that internal::ContextFastPath (context.h)
// declares; the plan, the other arrays, the versions and their epochs only the engine sees.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "framework/context.h"

namespace handsim {

struct ContextStorage : internal::ContextFastPath {
  std::shared_ptr<const Plan> plan;
  Vector xc;
  Vector xd_next;
  Vector parameters;
  Vector fixed;
  std::vector<char> fixed_set;
  std::vector<std::unique_ptr<AbstractValue>> abstract_states;
  std::vector<std::unique_ptr<AbstractValue>> records;
  std::vector<std::unique_ptr<AbstractValue>> fixed_abstract;
  std::uint64_t version = 1;  ///< bumped by every change of time, state or parameters
  /// Bumped when state, time, parameters or fixed inputs are changed through the Context's own
  /// setters (not by the integrator): tells the Simulator to restart its integrator.
  std::uint64_t external_changes = 0;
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
  /// Per leaf output (node_flags): which of the epochs above it may outlive (copies of the
  /// plan's flags).
  static constexpr char kSampledNode = 1, kContinuousOnlyNode = 2, kTimeOnlyNode = 4;
  /// Keeps current_since (one entry per combination of the flags above: the least of the epochs
  /// it may outlive, or `version` for none) up to date: called by the four changes above, a few
  /// per step, so that OutputCurrent (many per derivative evaluation) is one comparison.
  void UpdateCurrentSince() {
    for (int flags = 0; flags < 8; ++flags) {
      std::uint64_t since = version;
      if ((flags & kSampledNode) && sampled_epoch < since) since = sampled_epoch;
      if ((flags & kContinuousOnlyNode) && continuous_epoch < since) since = continuous_epoch;
      if ((flags & kTimeOnlyNode) && time_epoch < since) since = time_epoch;
      current_since[flags] = since;
    }
  }
};

}  // namespace handsim
