// Batch runs of a registered diagram: a full-factorial grid of parameter values, each point
// combined with Monte Carlo draws, run on a thread pool (and over MPI ranks when launched by
// mpirun), reduced to scalar metrics per run in out/summary.csv. Resumable and kill-safe.
#pragma once

#include <string>

namespace handsim::batch {

struct BatchOptions {
  std::string spec_path;  ///< the YAML batch spec (format: spec.h)
  std::string out_dir;    ///< overrides the spec's `out` when not empty
  int threads = 0;        ///< worker threads per process; 0: all cores
  bool progress = true;   ///< progress on stderr
  bool retry_failed = false;  ///< run again the runs whose journal row says "failed"
};

/// Runs the batch and prints "N runs done, F failed" on stderr. Returns 0 when every run is
/// done and none failed, 3 when every run is done and some failed (rows with status "failed"),
/// 1 when the batch could not run at all for a simulation or I/O reason, 2 for a bad spec or bad
/// options (or another batch writing the same folder), 128 + signal number (130 for SIGINT) when
/// interrupted -- summary.csv then holds the runs done so far. Throws nothing: errors go to
/// stderr.
int RunBatch(const BatchOptions& options);

}  // namespace handsim::batch
