// TypeSafeIndex: an int that says what it indexes (an input port, a parameter, a discrete state
// group, ...), as Drake's common/type_safe_index.h. Each kind is its own type, so passing a port
// index where a parameter index is wanted does not compile, and `ParameterIndex gain_` reads as
// what it is. Construction from int is explicit, and there is no implicit conversion back to int
// (an implicit one would let any index reach any function that takes an int).
#pragma once

#include <compare>

namespace handsim {

template <class Tag>
class TypeSafeIndex {
 public:
  /// An invalid index (is_valid() is false): for something optional that was not declared.
  constexpr TypeSafeIndex() = default;
  constexpr explicit TypeSafeIndex(int value) : value_(value) {}

  constexpr int value() const { return value_; }
  constexpr explicit operator int() const { return value_; }
  constexpr bool is_valid() const { return value_ >= 0; }

  constexpr TypeSafeIndex& operator++() {
    ++value_;
    return *this;
  }

  friend constexpr bool operator==(TypeSafeIndex, TypeSafeIndex) = default;
  friend constexpr auto operator<=>(TypeSafeIndex, TypeSafeIndex) = default;

 private:
  int value_ = -1;
};

using InputPortIndex = TypeSafeIndex<class InputPortTag>;
using OutputPortIndex = TypeSafeIndex<class OutputPortTag>;
/// A numeric parameter of a leaf (Drake's NumericParameterIndex).
using ParameterIndex = TypeSafeIndex<class ParameterTag>;
/// A discrete state group of a leaf (Drake's DiscreteStateIndex).
using DiscreteStateIndex = TypeSafeIndex<class DiscreteStateTag>;
using AbstractStateIndex = TypeSafeIndex<class AbstractStateTag>;
/// A record (per-Context log storage) of a leaf.
using RecordIndex = TypeSafeIndex<class RecordTag>;

}  // namespace handsim
