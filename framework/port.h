// Input and output ports: the typed, named connection points of a System. A vector port carries a
// fixed number of doubles; an abstract port carries one value of any C++ type. Ports are part of
// the immutable System; their values live in the Context.
#pragma once

#include <initializer_list>
#include <string>
#include <type_traits>
#include <typeindex>
#include <vector>

#include "framework/abstract_value.h"
#include "framework/type_safe_index.h"
#include "framework/types.h"

namespace handsim {

class System;
class Context;

enum class PortKind { kVector, kAbstract };

/// Which inputs an output port reads directly (its direct feedthrough). Outputs that depend only on
/// time, state and parameters declare NoInputs(); they break algebraic loops.
class DependsOn {
 public:
  static DependsOn AllInputs() { return DependsOn(true, {}); }
  static DependsOn NoInputs() { return DependsOn(false, {}); }
  static DependsOn Inputs(std::initializer_list<std::string> names) {
    return DependsOn(false, std::vector<std::string>(names));
  }
  bool all() const { return all_; }
  const std::vector<std::string>& names() const { return names_; }
  /// Declares that the output's calculation reads neither the time nor the continuous state
  /// (only discrete and abstract state, parameters and the inputs above): when its inputs are
  /// sampled too, its value changes only at events, and the engine keeps it across the
  /// integrator's right-hand-side evaluations instead of recomputing it at each. A wrong
  /// declaration gives stale values: declare it only for such calculations (a zero-order hold,
  /// a discrete controller's output, a gain).
  DependsOn Sampled() const {
    DependsOn d = *this;
    d.sampled_ = true;
    return d;
  }
  bool sampled() const { return sampled_; }

 private:
  DependsOn(bool all, std::vector<std::string> names) : all_(all), names_(std::move(names)) {}
  bool all_;
  std::vector<std::string> names_;
  bool sampled_ = false;
};

class PortBase {
 public:
  PortBase(const System* system, int index, std::string name, PortKind kind, int size,
           std::type_index type)
      : system_(system),
        index_(index),
        name_(std::move(name)),
        kind_(kind),
        size_(size),
        type_(type) {}
  const System& system() const { return *system_; }
  const std::string& name() const { return name_; }
  PortKind kind() const { return kind_; }
  bool is_vector() const { return kind_ == PortKind::kVector; }
  /// Number of doubles of a vector port; 0 for an abstract port.
  int size() const { return size_; }
  std::type_index abstract_type() const { return type_; }
  /// "vector[3]" or "abstract<handsim::Matrix>": what the port carries, for error messages.
  std::string Describe() const;
  /// "diagram.child.port": the port's full path, for error messages and logs.
  std::string FullName() const;

 protected:
  /// The port's position among its system's inputs (or outputs); typed by index() below.
  int position() const { return index_; }

 private:
  const System* system_;
  int index_;
  std::string name_;
  PortKind kind_;
  int size_;
  std::type_index type_;
};

class InputPort : public PortBase {
 public:
  using PortBase::PortBase;
  InputPortIndex index() const { return InputPortIndex(position()); }
  /// The value of this vector input in `context` (the context of the port's system).
  ConstVectorView Eval(const Context& context) const;
  template <class T>
  const T& Eval(const Context& context) const {
    return EvalAbstract(context).get<T>();
  }
  const AbstractValue& EvalAbstract(const Context& context) const;
  /// Fixes the value of an input that nothing drives (only on a root context).
  void FixValue(Context* context, const Vector& value) const;
  void FixAbstractValue(Context* context, const AbstractValue& value) const;
  /// An abstract value; an Eigen expression (`Vector::Constant(2, 1.0)`) is a vector value.
  template <class T>
  void FixValue(Context* context, const T& value) const {
    if constexpr (std::is_base_of_v<Eigen::EigenBase<T>, T>)
      FixValue(context, Vector(value));
    else
      FixAbstractValue(context, Value<T>(value));
  }
};

class OutputPort : public PortBase {
 public:
  OutputPort(const System* system, int index, std::string name, PortKind kind, int size,
             std::type_index type, DependsOn depends_on)
      : PortBase(system, index, std::move(name), kind, size, type),
        depends_on_(std::move(depends_on)) {}
  OutputPortIndex index() const { return OutputPortIndex(position()); }
  ConstVectorView Eval(const Context& context) const;
  template <class T>
  const T& Eval(const Context& context) const {
    return EvalAbstract(context).get<T>();
  }
  const AbstractValue& EvalAbstract(const Context& context) const;
  const DependsOn& depends_on() const { return depends_on_; }

 private:
  DependsOn depends_on_;
};

}  // namespace handsim
