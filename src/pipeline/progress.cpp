#include "pipeline/progress.h"

#include <unistd.h>

#include <cstdio>

namespace pba {

bool stderr_is_terminal() {
  return isatty(STDERR_FILENO) == 1;
}

Progress::Progress(std::string label, int total_frames, bool enabled)
    : label_(std::move(label)),
      total_(total_frames),
      enabled_(enabled && stderr_is_terminal()),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

Progress::~Progress() {
  finish();
}

void Progress::update(int done, double sim_time) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fps = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = fps > 0 ? (total_ - done) / fps : 0.0;
  std::fprintf(stderr, "\r%s frame %d/%d  t = %.3f s  %.1f frames/s  ETA %.0f s   ", label_.c_str(),
               done, total_, sim_time, fps, eta);
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (printed_) std::fputc('\n', stderr);
  printed_ = false;
}

}  // namespace pba
