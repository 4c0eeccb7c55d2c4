// What a run leaves behind besides its data: plots of the logged signals (gnuplot) and drawings
// of the diagram (Graphviz). Shared by `handsim run` and `handsim reproduce`.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "blocks/sinks/signal_log.h"
#include "diagrams/registry.h"

namespace handsim::cli {

/// The unit of a logged signal from the diagram's entry; "1" when it gives none.
std::string UnitOf(const DiagramEntry& entry, const std::string& signal);

/// The PNG file name of a signal's plot: "<signal>.png" with unsafe characters replaced.
std::string SignalFileName(const std::string& signal);

/// The PNG files WritePlots draws, in order.
std::vector<std::string> PlotFileNames(const DiagramEntry& entry, const SignalLog& log);

/// True when `file` is a whole PNG (its signature first and the IEND chunk last).
bool IsCompletePng(const std::filesystem::path& file);

/// One PNG per logged signal (or per figure, when the entry has figures) in `dir` (which holds
/// signals.csv), titled and with units on the axes, drawn by one gnuplot process; the script stays
/// as dir/plots.gp. The plots are drawn into temporary files, checked to be whole PNGs and then
/// renamed, so a full disk never leaves a truncated plot. Without gnuplot, warns on `err`
/// (prefixed by `command`) and returns false; throws if gnuplot fails or a plot is incomplete.
bool WritePlots(const DiagramEntry& entry, const SignalLog& log, const std::filesystem::path& dir,
                const std::string& command, std::ostream& err);

/// Writes the diagram as Graphviz DOT (`output` ends in .dot) or SVG (.svg, via `dot -Tsvg`),
/// atomically. Throws std::runtime_error when dot is missing or fails.
void WriteDrawing(const Diagram& diagram, const std::string& output);

}  // namespace handsim::cli
