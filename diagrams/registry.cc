#include "diagrams/registry.h"

#include "framework/parameter_paths.h"

namespace handsim {

void RegisterExampleDiagrams(DiagramRegistry* registry);           // diagrams/examples.cc
void RegisterPaper003Diagrams(DiagramRegistry* registry);          // diagrams/paper003.cc
void RegisterStiffnessControlDiagrams(DiagramRegistry* registry);  // paper000_stiffness_control.cc
void RegisterBoltInsertionDiagrams(DiagramRegistry* registry);     // paper000_bolt_insertion.cc
void RegisterRobotDiagrams(DiagramRegistry* registry);             // diagrams/lwr_impedance.cc

void DiagramRegistry::Add(DiagramEntry entry) {
  if (entry.name.empty() || !entry.build)
    throw DiagramError("a registered diagram needs a name and a build function");
  for (const DiagramEntry& e : entries_)
    if (e.name == entry.name)
      throw DiagramError("a diagram named '" + entry.name + "' is already registered");
  entries_.push_back(std::move(entry));
}

void DiagramRegistry::AddStudy(StudyEntry study) {
  if (study.name.empty() || !study.run)
    throw DiagramError("a registered study needs a name and a run function");
  for (const StudyEntry& s : studies_)
    if (s.name == study.name)
      throw DiagramError("a study named '" + study.name + "' is already registered");
  studies_.push_back(std::move(study));
}

const DiagramEntry& DiagramRegistry::Find(std::string_view name) const {
  std::vector<std::string> names;
  for (const DiagramEntry& e : entries_) {
    if (e.name == name) return e;
    names.push_back(e.name);
  }
  std::string message = "unknown diagram '" + std::string(name) + "'";
  const auto closest = ClosestNames(name, names);
  if (!closest.empty()) {
    message += "; closest: ";
    for (size_t i = 0; i < closest.size(); ++i) message += (i ? ", " : "") + closest[i];
  }
  throw DiagramError(message + " (handsim list shows them all)");
}

const DiagramRegistry& BuiltinDiagrams() {
  static const DiagramRegistry registry = [] {
    DiagramRegistry r;
    RegisterExampleDiagrams(&r);
    RegisterStiffnessControlDiagrams(&r);
    RegisterBoltInsertionDiagrams(&r);
    RegisterPaper003Diagrams(&r);
    RegisterRobotDiagrams(&r);
    return r;
  }();
  return registry;
}

}  // namespace handsim
