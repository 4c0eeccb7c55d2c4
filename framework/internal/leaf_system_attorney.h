// Engine-internal: the engine's only way into a LeafSystem's protected and private parts (the
// attorney idiom): the derivative hook without the public call's checks (the right-hand side
// calls it for every leaf at every evaluation), and what the plan compiler, the Context and the
// Simulator read of a leaf's declarations. Blocks and users cannot reach these; they are not part
// of the installed API.
#pragma once

#include <vector>

#include "framework/leaf_system.h"

namespace handsim {

class LeafSystemAttorney {
 public:
  static void DoCalcTimeDerivatives(const LeafSystem& leaf, const Context& context,
                                    VectorView derivatives) {
    leaf.DoCalcTimeDerivatives(context, derivatives);
  }
  static const Vector& initial_continuous_state(const LeafSystem& leaf) {
    return leaf.initial_continuous_;
  }
  static const Vector& initial_discrete_state(const LeafSystem& leaf, int group) {
    return leaf.initial_discrete_.at(group);
  }
  static const AbstractValue& initial_abstract_state(const LeafSystem& leaf, int i) {
    return *leaf.initial_abstract_.at(i);
  }
  static const AbstractValue& initial_record(const LeafSystem& leaf, int i) {
    return *leaf.initial_records_.at(i);
  }
  static const VectorOutputCalc& vector_output_calc(const LeafSystem& leaf, int port) {
    return leaf.output_calcs_[port].vector;
  }
  /// For an output declared by DeclareVectorOutputSlice: the output that computes it (never a
  /// slice itself) and where in it the slice starts. -1 and 0 for every other output.
  static int output_slice_of(const LeafSystem& leaf, int port) {
    return leaf.output_calcs_[port].slice_of;
  }
  static int output_slice_start(const LeafSystem& leaf, int port) {
    return leaf.output_calcs_[port].slice_start;
  }
  static const AbstractOutputCalc& abstract_output_calc(const LeafSystem& leaf, int port) {
    return leaf.output_calcs_[port].abstract;
  }
  /// A model of an abstract output's value type, cloned into each Context's cache.
  static const AbstractValue* abstract_output_model(const LeafSystem& leaf, int port) {
    return leaf.output_calcs_[port].model.get();
  }
  static const std::vector<EventSpec>& events(const LeafSystem& leaf) { return leaf.events_; }
  static const std::vector<WitnessSpec>& witnesses(const LeafSystem& leaf) {
    return leaf.witnesses_;
  }
  static const DiscreteUpdateHandler& discrete_handler(const LeafSystem& leaf, int i) {
    return leaf.discrete_handlers_[i];
  }
  static const UnrestrictedUpdateHandler& unrestricted_handler(const LeafSystem& leaf, int i) {
    return leaf.unrestricted_handlers_[i];
  }
  static const PublishHandler& publish_handler(const LeafSystem& leaf, int i) {
    return leaf.publish_handlers_[i];
  }
  static const DiscontinuityCalc& discontinuity_calc(const LeafSystem& leaf) {
    return leaf.discontinuity_;
  }
  static const JacobianCalc& jacobian_calc(const LeafSystem& leaf) { return leaf.jacobian_; }
};

}  // namespace handsim
