// Placeholder: filled in by the paper-000 work (issue 5).
#include "diagrams/registry.h"

namespace handsim {

void RegisterBoltInsertionDiagrams(DiagramRegistry* /*registry*/) {}

}  // namespace handsim
