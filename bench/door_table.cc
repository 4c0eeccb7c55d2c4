// bench/door_table: the cost of paper 001's Table I study (door_table) as `handsim reproduce`
// runs it: the task-oriented adaptation (door_opening) and the step-wise baseline
// (door_opening_stepwise) at door forces 9.3, 11, 13.4 and 15.6 N, every try of each run (1 s of
// simulated pull per try, until the door opens or the top setting has failed), the eight runs
// shared by the machine's cores (2 here), then the ellipses of Fig 6. It measures the wall time
// of the study's run function -- the diagrams' preparation, every try, the key figures -- prints
// the key figures, and as its last line seconds=<wall time> (target: under 30 s on 2 cores).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "diagrams/registry.h"
#include "framework/check.h"

int main() {
  using namespace handsim;
  const DiagramRegistry& registry = BuiltinDiagrams();
  const StudyEntry* study = nullptr;
  for (const StudyEntry& s : registry.studies())
    if (s.name == "door_table") study = &s;
  if (study == nullptr) {
    std::fprintf(stderr, "door_table: the study is not registered\n");
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  const std::vector<KeyFigure> figures = study->run();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const KeyFigure& k : figures)
    std::printf("%s = %s %s (paper %s) %s%s%s\n", k.name.c_str(), FormatNumber(k.value).c_str(),
                k.unit.c_str(), k.paper.empty() ? "-" : k.paper.c_str(), k.note.c_str(),
                k.verdict == ClaimVerdict::kNone ? "" : " -- claim ", VerdictName(k.verdict));
  std::printf("seconds=%.3f\n", seconds);
  return 0;
}
