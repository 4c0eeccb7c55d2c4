// LeafSystem: the base of every block. A leaf declares its whole interface in its constructor --
// ports, continuous and discrete state, parameters, events, witness functions -- and overrides
// small const callbacks that read the Context. Example:
//
//   class Motor : public LeafSystem {
//    public:
//     Motor() {
//       DeclareVectorInputPort("voltage", 1);
//       DeclareContinuousState(2);
//       DeclareVectorOutputPort("angle", 1, &Motor::CalcAngle, DependsOn::NoInputs());
//     }
//    private:
//     void DoCalcTimeDerivatives(const Context& c, VectorView xdot) const override { ... }
//     void CalcAngle(const Context& c, VectorView y) const { y[0] = c.get_continuous_state()[0]; }
//   };
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "framework/context.h"
#include "framework/system.h"

namespace handsim {

enum class WitnessDirection {
  kRising,    ///< the guard goes from negative to positive
  kFalling,   ///< the guard goes from positive to negative
  kCrossing,  ///< either way
};

enum class EventKind { kDiscreteUpdate, kUnrestrictedUpdate, kPublish };
enum class EventTrigger { kPeriodic, kPerStep, kInitialization };

using VectorOutputCalc = std::function<void(const Context&, VectorView)>;
using AbstractOutputCalc = std::function<void(const Context&, AbstractValue*)>;
using DiscreteUpdateHandler = std::function<void(const Context&, DiscreteValues*)>;
using UnrestrictedUpdateHandler = std::function<void(const Context&, State*)>;
using PublishHandler = std::function<void(const Context&)>;
using WitnessGuard = std::function<double(const Context&)>;
using JacobianCalc = std::function<void(const Context&, Eigen::Ref<Matrix>)>;
/// The first time strictly after `t` at which the leaf's outputs jump (kInfinity: none).
using DiscontinuityCalc = std::function<double(const Context&, double t)>;

struct EventSpec {
  EventTrigger trigger;
  EventKind kind;
  double period = 0;
  double offset = 0;
  int handler = -1;  ///< index into the handler list of `kind`
};

struct WitnessSpec {
  std::string name;
  WitnessDirection direction;
  WitnessGuard guard;
  int handler = -1;  ///< unrestricted-update handler run at the crossing (-1: none)
};

class LeafSystem : public System {
 public:
  ~LeafSystem() override;
  bool is_diagram() const final { return false; }
  std::shared_ptr<const Plan> GetPlan() const override;

  /// d/dt of the continuous state into `derivatives` (num_continuous_states() doubles), for a
  /// `context` of this leaf. Throws DiagramError for another system's context or a wrong size,
  /// then calls DoCalcTimeDerivatives. (The engine calls the hook directly, through
  /// LeafSystemAttorney: its contexts and sizes are right by construction.)
  void CalcTimeDerivatives(const Context& context, VectorView derivatives) const;

  int num_continuous_states() const { return static_cast<int>(initial_continuous_.size()); }
  int num_discrete_groups() const { return static_cast<int>(initial_discrete_.size()); }
  int num_abstract_states() const { return static_cast<int>(initial_abstract_.size()); }
  int num_records() const { return static_cast<int>(initial_records_.size()); }

 protected:
  LeafSystem() = default;

  /// The hook behind CalcTimeDerivatives. The default is for systems without continuous state.
  virtual void DoCalcTimeDerivatives(const Context& context, VectorView derivatives) const;

  // ---- Ports ----
  const InputPort& DeclareVectorInputPort(std::string name, int size);
  template <class T>
  const InputPort& DeclareAbstractInputPort(std::string name) {
    return AddInputPort(std::move(name), PortKind::kAbstract, 0, typeid(T));
  }
  /// `calc` is copied into the compiled plan (one copy per node, stored in evaluation order):
  /// keep its state in the Context, not in the callable.
  const OutputPort& DeclareVectorOutputPort(std::string name, int size, VectorOutputCalc calc,
                                            DependsOn depends_on = DependsOn::AllInputs());
  template <class S>
  const OutputPort& DeclareVectorOutputPort(std::string name, int size,
                                            void (S::*calc)(const Context&, VectorView) const,
                                            DependsOn depends_on = DependsOn::AllInputs()) {
    // The leaf from its own context, not captured: the lambda then holds only the member
    // pointer and fits in std::function's inline storage, so the plan's copies of it, called for
    // every output computed, lie in one array instead of one heap object each.
    return DeclareVectorOutputPort(
        std::move(name), size,
        [calc](const Context& c, VectorView y) { (static_cast<const S&>(c.system()).*calc)(c, y); },
        std::move(depends_on));
  }
  /// Declares output `name` as elements [start, start + size) of the vector output `whole` of
  /// this leaf (a view, like a bus selector): it has no callback of its own, and its readers get
  /// `whole`'s cached value, computed once for all of them. For results of one calculation that
  /// readers take apart (a trajectory's value and rates, a task coordinate and its Jacobian).
  /// It depends on what `whole` depends on. Throws DiagramError for a `whole` that is not a
  /// vector output of this leaf, or a range outside it.
  const OutputPort& DeclareVectorOutputSlice(std::string name, const OutputPort& whole, int start,
                                             int size);
  template <class S, class T>
  const OutputPort& DeclareAbstractOutputPort(std::string name, T model,
                                              void (S::*calc)(const Context&, T*) const,
                                              DependsOn depends_on = DependsOn::AllInputs()) {
    const S* self = static_cast<const S*>(this);
    return DeclareAbstractOutputPortImpl(
        std::move(name), AbstractValue::Make<T>(std::move(model)),
        [self, calc](const Context& c, AbstractValue* v) {
          (self->*calc)(c, &v->get_mutable<T>());
        },
        std::move(depends_on));
  }

  // ---- State ----
  void DeclareContinuousState(int size);
  void DeclareContinuousState(const Vector& initial);
  /// Returns the group index of the new discrete state vector.
  DiscreteStateIndex DeclareDiscreteState(int size);
  DiscreteStateIndex DeclareDiscreteState(const Vector& initial);
  template <class T>
  AbstractStateIndex DeclareAbstractState(T initial) {
    initial_abstract_.push_back(AbstractValue::Make<T>(std::move(initial)));
    return AbstractStateIndex(num_abstract_states() - 1);
  }
  /// A record is per-Context storage that publish events may write (a log): it is not state,
  /// and nothing the dynamics depend on may read it.
  template <class T>
  RecordIndex DeclareRecord(T initial) {
    initial_records_.push_back(AbstractValue::Make<T>(std::move(initial)));
    return RecordIndex(num_records() - 1);
  }

  // ---- Parameters ----
  /// Declares a numeric parameter; returns its index for Context::get_numeric_parameter.
  ParameterIndex DeclareNumericParameter(ParameterSpec spec);
  ParameterIndex DeclareNumericParameter(std::string name, double value, std::string unit,
                                         double min, double max, std::string description);
  /// A scalar parameter that must be > 0 (and <= max): its range is (0, max].
  ParameterIndex DeclarePositiveParameter(std::string name, double value, std::string unit,
                                          std::string description, double max = kInfinity);

  // ---- Events ----
  template <class S>
  void DeclarePeriodicDiscreteUpdateEvent(double period, double offset,
                                          void (S::*handler)(const Context&, DiscreteValues*)
                                              const) {
    AddEvent(EventTrigger::kPeriodic, period, offset, WrapDiscrete(handler));
  }
  template <class S>
  void DeclareInitializationDiscreteUpdateEvent(void (S::*handler)(const Context&, DiscreteValues*)
                                                    const) {
    AddEvent(EventTrigger::kInitialization, 0, 0, WrapDiscrete(handler));
  }
  template <class S>
  void DeclarePeriodicUnrestrictedUpdateEvent(double period, double offset,
                                              void (S::*handler)(const Context&, State*) const) {
    AddEvent(EventTrigger::kPeriodic, period, offset, WrapUnrestricted(handler));
  }
  template <class S>
  void DeclareInitializationUnrestrictedUpdateEvent(void (S::*handler)(const Context&, State*)
                                                        const) {
    AddEvent(EventTrigger::kInitialization, 0, 0, WrapUnrestricted(handler));
  }
  template <class S>
  void DeclarePeriodicPublishEvent(double period, double offset,
                                   void (S::*handler)(const Context&) const) {
    AddEvent(EventTrigger::kPeriodic, period, offset, WrapPublish(handler));
  }
  /// Runs after Initialize() and after every integrator step (and every event time).
  template <class S>
  void DeclarePerStepPublishEvent(void (S::*handler)(const Context&) const) {
    AddEvent(EventTrigger::kPerStep, 0, 0, WrapPublish(handler));
  }
  /// A witness: `guard` is a scalar function of the Context whose zero crossing in `direction`
  /// is located by the integrator's root finder; then `reset` may change any state. Only
  /// crossings inside an integration step count (as in Drake): a guard that jumps across zero
  /// at an event or a declared jump is not one, and a diagram with no continuous state cannot
  /// have witnesses (the Simulator refuses it).
  template <class S>
  void DeclareWitnessFunction(std::string name, WitnessDirection direction,
                              double (S::*guard)(const Context&) const,
                              void (S::*reset)(const Context&, State*) const = nullptr) {
    const S* self = static_cast<const S*>(this);
    WitnessSpec w{std::move(name), direction,
                  [self, guard](const Context& c) { return (self->*guard)(c); }, -1};
    if (reset != nullptr) {
      unrestricted_handlers_.push_back(WrapUnrestricted(reset));
      w.handler = static_cast<int>(unrestricted_handlers_.size()) - 1;
    }
    witnesses_.push_back(std::move(w));
  }
  /// Declares that the outputs jump at times known in advance (a step, a square wave's edges, a
  /// table's repeated time): `next(context, t)` returns the first such time strictly after `t`,
  /// or kInfinity, from the Context's parameters (not its time or state). The Simulator stops the
  /// integrator exactly there and restarts it, so no step straddles a jump; during the step that
  /// ends at a jump the derivatives see its left side. The output must take its new value at the
  /// jump time itself (right-continuous: `t < t_jump ? before : after`).
  template <class S>
  void DeclareDiscontinuityTimes(double (S::*next)(const Context&, double) const) {
    const S* self = static_cast<const S*>(this);
    discontinuity_ = [self, next](const Context& c, double t) { return (self->*next)(c, t); };
  }
  /// An analytic Jacobian d(xdot)/dx, used by cvode-bdf when this leaf is simulated on its own.
  template <class S>
  void DeclareTimeDerivativesJacobian(void (S::*calc)(const Context&, Eigen::Ref<Matrix>) const) {
    const S* self = static_cast<const S*>(this);
    jacobian_ = [self, calc](const Context& c, Eigen::Ref<Matrix> J) { (self->*calc)(c, J); };
  }

  // ---- Inside callbacks ----
  ConstVectorView EvalVectorInput(const Context& context, InputPortIndex index) const {
    return context.EvalVectorInput(index);
  }
  template <class T>
  const T& EvalAbstractInput(const Context& context, InputPortIndex index) const {
    return context.EvalAbstractInput(index).get<T>();
  }

 private:
  friend class LeafSystemAttorney;  // the engine's access (framework/internal/)
  struct OutputCalcEntry {
    VectorOutputCalc vector;
    AbstractOutputCalc abstract;
    std::unique_ptr<AbstractValue> model;
    int slice_of = -1;
    int slice_start = 0;
  };
  const OutputPort& DeclareAbstractOutputPortImpl(std::string name,
                                                  std::unique_ptr<AbstractValue> model,
                                                  AbstractOutputCalc calc, DependsOn depends_on);
  void AddEvent(EventTrigger trigger, double period, double offset, DiscreteUpdateHandler h);
  void AddEvent(EventTrigger trigger, double period, double offset, UnrestrictedUpdateHandler h);
  void AddEvent(EventTrigger trigger, double period, double offset, PublishHandler h);
  void CheckPeriod(double period, double offset) const;
  template <class S>
  DiscreteUpdateHandler WrapDiscrete(void (S::*h)(const Context&, DiscreteValues*) const) {
    const S* self = static_cast<const S*>(this);
    return [self, h](const Context& c, DiscreteValues* d) { (self->*h)(c, d); };
  }
  template <class S>
  UnrestrictedUpdateHandler WrapUnrestricted(void (S::*h)(const Context&, State*) const) {
    const S* self = static_cast<const S*>(this);
    return [self, h](const Context& c, State* s) { (self->*h)(c, s); };
  }
  template <class S>
  PublishHandler WrapPublish(void (S::*h)(const Context&) const) {
    const S* self = static_cast<const S*>(this);
    return [self, h](const Context& c) { (self->*h)(c); };
  }

  Vector initial_continuous_;
  std::vector<Vector> initial_discrete_;
  std::vector<std::unique_ptr<AbstractValue>> initial_abstract_;
  std::vector<std::unique_ptr<AbstractValue>> initial_records_;
  std::vector<OutputCalcEntry> output_calcs_;
  std::vector<EventSpec> events_;
  std::vector<WitnessSpec> witnesses_;
  std::vector<DiscreteUpdateHandler> discrete_handlers_;
  std::vector<UnrestrictedUpdateHandler> unrestricted_handlers_;
  std::vector<PublishHandler> publish_handlers_;
  JacobianCalc jacobian_;
  DiscontinuityCalc discontinuity_;  ///< empty: the outputs are continuous in time
  mutable std::once_flag plan_once_;
  mutable std::shared_ptr<const Plan> plan_;
};

}  // namespace handsim
