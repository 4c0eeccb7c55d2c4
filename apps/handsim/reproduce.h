// `handsim reproduce --out DIR`: runs every registered reproduction with its defaults and writes
// DIR/index.html -- per paper (and for the examples), each diagram's drawing, its plots, a table
// of its key figures next to the paper's values, and the solver statistics.
#pragma once

#include <ostream>
#include <string>

namespace handsim::cli {

/// Runs the registered diagrams (all, or only `only` when not empty) and writes the report.
/// Returns 0 when every run succeeded, 1 when any failed (the report still shows it).
int ReproduceCommand(const std::string& out_dir, const std::string& only, std::ostream& out,
                     std::ostream& err);

}  // namespace handsim::cli
