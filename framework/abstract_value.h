// Type-erased value carried by abstract ports and abstract state (a 6x6 stiffness matrix, a
// struct, a log). Allocated once when a Context is created and then reused, never on the hot path.
#pragma once

#include <memory>
#include <string>
#include <typeindex>
#include <typeinfo>

#include "framework/types.h"

namespace handsim {

std::string DemangledName(const std::type_info& type);
std::string DemangledName(const char* mangled);

class AbstractValue {
 public:
  virtual ~AbstractValue() = default;
  virtual std::unique_ptr<AbstractValue> Clone() const = 0;
  /// Copies the value of `other` (which must hold the same type) into this one.
  virtual void SetFrom(const AbstractValue& other) = 0;
  virtual std::type_index type() const = 0;
  std::string type_name() const { return DemangledName(type_info()); }
  virtual const std::type_info& type_info() const = 0;

  template <class T>
  const T& get() const;
  template <class T>
  T& get_mutable();

  template <class T>
  static std::unique_ptr<AbstractValue> Make(T value);
};

template <class T>
class Value final : public AbstractValue {
 public:
  explicit Value(T value) : value_(std::move(value)) {}
  std::unique_ptr<AbstractValue> Clone() const override {
    return std::make_unique<Value<T>>(value_);
  }
  void SetFrom(const AbstractValue& other) override { value_ = other.get<T>(); }
  std::type_index type() const override { return std::type_index(typeid(T)); }
  const std::type_info& type_info() const override { return typeid(T); }
  const T& value() const { return value_; }
  T& mutable_value() { return value_; }

 private:
  T value_;
};

template <class T>
const T& AbstractValue::get() const {
  if (typeid(T) != type_info())
    throw DiagramError("abstract value holds " + type_name() + ", not " + DemangledName(typeid(T)));
  return static_cast<const Value<T>*>(this)->value();
}

template <class T>
T& AbstractValue::get_mutable() {
  if (typeid(T) != type_info())
    throw DiagramError("abstract value holds " + type_name() + ", not " + DemangledName(typeid(T)));
  return static_cast<Value<T>*>(this)->mutable_value();
}

template <class T>
std::unique_ptr<AbstractValue> AbstractValue::Make(T value) {
  return std::make_unique<Value<T>>(std::move(value));
}

}  // namespace handsim
