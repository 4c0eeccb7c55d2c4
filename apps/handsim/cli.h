// The handsim command line: `handsim list`, `params`, `graph` and `run` over the registered
// diagrams. Kept in a library so that the executable is a one-line main and the pieces can be
// tested directly. Exit codes: 0 success, 1 the simulation (or an external tool) failed, 2 bad
// usage or bad input.
#pragma once

#include <ostream>

namespace handsim::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report it

/// Parses the command line and runs the subcommand; normal output goes to `out`, errors and
/// warnings to `err`. Never throws.
int Main(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

/// The version of handsim the command was built from ("0.1.0").
const char* Version();

}  // namespace handsim::cli
