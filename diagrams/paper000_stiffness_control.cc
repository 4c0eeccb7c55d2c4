// Placeholder: filled in by the paper-000 work (issue 5).
#include "diagrams/registry.h"

namespace handsim {

void RegisterStiffnessControlDiagrams(DiagramRegistry* /*registry*/) {}

}  // namespace handsim
