#include "framework/diagram.h"

#include "framework/internal/flat_index.h"
#include "framework/internal/plan.h"

namespace handsim {

Diagram::~Diagram() = default;

const System& Diagram::GetSubsystemByName(std::string_view name) const {
  // The index is exact unless a subsystem was renamed after Build; then the scan below decides.
  if (subsystem_index_ != nullptr) {
    const int i = subsystem_index_->Find(
        std::hash<std::string_view>()(name), name,
        [this](int k) -> const std::string& { return subsystems_[k]->name(); });
    if (i >= 0) return *subsystems_[i];
  }
  std::string names;
  for (const auto& s : subsystems_) {
    if (s->name() == name) return *s;
    names += (names.empty() ? "" : ", ") + s->name();
  }
  throw DiagramError("diagram '" + this->name() + "' has no subsystem '" + std::string(name) +
                     "'; its subsystems are: " + names);
}

const System& Diagram::GetSubsystemByPath(std::string_view path) const {
  const size_t dot = path.find('.');
  const System& first = GetSubsystemByName(path.substr(0, dot));
  if (dot == std::string_view::npos) return first;
  if (!first.is_diagram())
    throw DiagramError("'" + first.path() + "' is a leaf system; it has no subsystem '" +
                       std::string(path.substr(dot + 1)) + "'");
  return static_cast<const Diagram&>(first).GetSubsystemByPath(path.substr(dot + 1));
}

}  // namespace handsim
