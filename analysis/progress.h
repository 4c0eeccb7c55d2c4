// Batch progress on stderr: on a terminal a one-line bar redrawn at most 10 times a second; in a
// log file a plain line every ~2 s or every 10% of the runs.
#pragma once

#include <chrono>
#include <cstdio>

namespace handsim::batch {

class Progress {
 public:
  /// `total` runs of which `already_done` were done before this process started (a resume).
  Progress(long long total, long long already_done, bool enabled, std::FILE* out = stderr);
  /// Reports `done` runs finished in all; cheap when nothing needs drawing.
  void Update(long long done);
  /// The final state, and the line ended.
  void Finish(long long done);

 private:
  void Draw(long long done, bool final);

  long long total_, start_done_;
  bool enabled_, terminal_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  long long last_done_ = -1;
  long long next_decile_ = 0;
  bool drawn_ = false;
};

}  // namespace handsim::batch
