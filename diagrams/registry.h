// The diagram registry: every runnable diagram of handsim under a name, with a one-line
// description, its default duration, integrator and logged signals. The handsim command, batch
// runs and the reproduction report find diagrams here.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "blocks/sinks/signal_log.h"
#include "framework/diagram.h"
#include "framework/simulator.h"

namespace handsim {

/// What a run makes of one of a paper's claims.
enum class ClaimVerdict {
  kNone,             ///< the figure checks no claim
  kHolds,            ///< the simulation reproduces it
  kDoesNotHold,      ///< the simulation contradicts it
  kNotReproducible,  ///< the simulation cannot decide it (the paper's robot or data is missing)
};
/// kHolds or kDoesNotHold, from a condition the run computed.
inline ClaimVerdict Verdict(bool holds) {
  return holds ? ClaimVerdict::kHolds : ClaimVerdict::kDoesNotHold;
}
/// "holds", "does not hold", "not reproducible", or "".
const char* VerdictName(ClaimVerdict verdict);

/// A number a reproduction is judged by, next to the paper's value where the paper gives one.
struct KeyFigure {
  std::string name;   ///< "tracking error amplitude"
  double value = 0;   ///< what the simulation gives
  std::string unit;   ///< SI unit of value
  std::string paper;  ///< the paper's value as it prints it; "" when it gives none
  std::string note;   ///< what to compare it with, and whether the claim holds
  /// When the figure tests one of the paper's claims: the claim in one sentence, as the paper
  /// makes it ("Eq 9 recovers the grasp's stiffness ordering"), and the verdict -- computed from
  /// the run by the code that makes the figure, never written in. `handsim reproduce` lists them
  /// per paper.
  std::string claim = "";
  ClaimVerdict verdict = ClaimVerdict::kNone;
};

/// Several logged signals drawn on one plot (a paper figure's analogue), sharing a unit.
struct FigureSpec {
  std::string name;                  ///< file stem: "<name>.png"
  std::string title;                 ///< "Fig 8(b): r, r_r and r_d"
  std::vector<std::string> signals;  ///< logged signal names, drawn in this order
  std::string unit;                  ///< y-axis unit
};

/// Ends a run before its duration once its task is over: the run stops at the first integrator
/// step or event after which the exported output `output` (size 1) is >= `at_least`; its log
/// ends there. Batch sweeps and studies then pay only for the time each run needs.
struct StopCondition {
  std::string output;  ///< an exported output; empty means run for the whole duration
  double at_least = 0;
  std::string description;  ///< what it means, for --help and reports ("the strategy is done")
};

struct DiagramEntry {
  std::string name;         ///< "mass_spring_pid"
  std::string description;  ///< one line
  double duration = 1.0;    ///< default simulated time [s]
  SimulatorConfig simulator;
  double log_period = 0;  ///< [s]; 0 logs every integrator step and event
  /// Builds the diagram. Its exported outputs are the logged signals, named by the output names.
  std::function<std::unique_ptr<Diagram>()> build;
  /// Unit of each logged signal (by output name), for plot axes; "1" when absent.
  std::map<std::string, std::string> units;
  /// Paper the diagram reproduces ("003"), or "" for an example.
  std::string paper;
  /// The numbers the report shows for a default run (optional).
  std::function<std::vector<KeyFigure>(const SignalLog&)> key_figures;
  /// Plots of several signals each; when empty, each logged signal gets a plot of its own.
  std::vector<FigureSpec> figures;
  /// Optional early end of a run (RunRequest::use_stop_condition turns it off).
  StopCondition stop;
};

/// A comparison across several runs (a trend a paper states, or an experiment it argues but does
/// not plot): it runs what it needs and reports key figures. Shown by `handsim reproduce`.
struct StudyEntry {
  std::string name;         ///< "gf_tuning_trends"
  std::string description;  ///< what is compared, one or two sentences
  std::string paper;        ///< "003"
  std::function<std::vector<KeyFigure>()> run;
};

class DiagramRegistry {
 public:
  /// Adds an entry; a second entry of the same name is refused.
  void Add(DiagramEntry entry);
  /// The entry called `name`; an unknown name is refused with the closest names.
  const DiagramEntry& Find(std::string_view name) const;
  const std::vector<DiagramEntry>& entries() const { return entries_; }
  /// Adds a study; a second study of the same name is refused.
  void AddStudy(StudyEntry study);
  const std::vector<StudyEntry>& studies() const { return studies_; }

 private:
  std::vector<DiagramEntry> entries_;
  std::vector<StudyEntry> studies_;
};

/// The registry holding every diagram that ships with handsim: every function named by a
/// HANDSIM_REGISTER_DIAGRAMS line in a file under diagrams/, called in the order of the files'
/// paths.
const DiagramRegistry& BuiltinDiagrams();

}  // namespace handsim

/// Registers the diagrams and studies of one file: define `void Function(DiagramRegistry*)` in
/// namespace handsim, then write `HANDSIM_REGISTER_DIAGRAMS(Function);` on a line of its own after
/// it. The build scans the files under diagrams/ for these lines
/// (cmake/HandsimCollectDiagrams.cmake) and calls each function from BuiltinDiagrams(), so adding a
/// diagram edits no central list. The macro itself only checks the function's signature.
#define HANDSIM_REGISTER_DIAGRAMS(function)                                                  \
  static_assert(                                                                             \
      std::is_same_v<decltype(&::handsim::function), void (*)(::handsim::DiagramRegistry*)>, \
      "HANDSIM_REGISTER_DIAGRAMS needs a function void(DiagramRegistry*) in namespace handsim")
