// One-line progress on a terminal (frame k/N, simulated time, frames/s, ETA); silent when
// stderr is not a terminal (CI, pipes) or when disabled.
#pragma once

#include <chrono>
#include <string>

namespace pba {

class Progress {
 public:
  Progress(std::string label, int total_frames, bool enabled);
  ~Progress();
  void update(int frames_done, double sim_time);
  void finish();

 private:
  std::string label_;
  int total_;
  bool enabled_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

// True when stderr is an interactive terminal.
bool stderr_is_terminal();

}  // namespace pba
