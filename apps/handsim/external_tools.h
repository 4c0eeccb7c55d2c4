// The outside world of the handsim command: files written atomically, so that a reader never
// sees half a file, and the external programs it drives (gnuplot for plots, Graphviz dot for
// drawings) started without a shell, so that paths need no quoting.
#pragma once

#include <string>
#include <vector>

namespace handsim::cli {

/// Writes `text` to path + ".tmp-<pid>" and renames it onto `path`; throws std::runtime_error
/// naming the file and the errno text, leaving neither file behind.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// True when `program` is an executable file in one of the PATH directories.
bool FindExecutable(const std::string& program);

struct ToolResult {
  bool started = false;  ///< false when the program could not be started at all
  int exit_code = -1;    ///< its exit status; -1 when killed by a signal
  std::string output;    ///< what it wrote on stdout and stderr
};

/// Runs argv[0] (looked up in PATH) with its arguments and waits for it.
ToolResult RunTool(const std::vector<std::string>& argv);

}  // namespace handsim::cli
