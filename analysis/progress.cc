#include "analysis/progress.h"

#include <unistd.h>

#include <algorithm>
#include <string>

namespace handsim::batch {

Progress::Progress(long long total, long long already_done, bool enabled, std::FILE* out)
    : total_(total),
      start_done_(already_done),
      enabled_(enabled),
      terminal_(::isatty(::fileno(out)) == 1),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {
  next_decile_ = total_ > 0 ? (already_done * 10 / total_ + 1) : 11;
}

void Progress::Update(long long done) {
  if (!enabled_ || done == last_done_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (terminal_) {
    if (since < 0.1 && drawn_) return;
  } else {
    const bool decile = total_ > 0 && done * 10 / total_ >= next_decile_;
    if (!decile && since < 2.0) return;
  }
  Draw(done, false);
}

void Progress::Finish(long long done) {
  if (!enabled_) return;
  // A log already showing the final count needs no repeat; a terminal line needs ending.
  if (!terminal_ && drawn_ && done == last_done_) return;
  Draw(done, true);
}

void Progress::Draw(long long done, bool final) {
  const auto now = std::chrono::steady_clock::now();
  last_draw_ = now;
  last_done_ = done;
  drawn_ = true;
  if (total_ > 0) next_decile_ = std::max(next_decile_, done * 10 / total_ + 1);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const long long here = done - start_done_;
  const double rate = elapsed > 0 ? here / elapsed : 0;
  std::string eta = "-";
  if (rate > 0) eta = std::to_string(static_cast<long long>((total_ - done) / rate + 0.5)) + " s";
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? static_cast<int>(kWidth * done / total_) : kWidth;
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(out_, "\r[%s] %lld/%lld runs, %.1f runs/s, ETA %s\x1b[K%s", bar.c_str(), done,
                 total_, rate, eta.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(out_, "batch: %lld/%lld runs, %.1f runs/s, ETA %s\n", done, total_, rate,
                 eta.c_str());
  }
  std::fflush(out_);
}

}  // namespace handsim::batch
