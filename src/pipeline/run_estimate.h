// What `pba validate` predicts for a run: simulation time from phyxel-steps and a calibrated
// throughput, and the simulator's memory. The throughput constant is what the render jobs'
// configuration (elastic, volume term, damping, hourglass) measured per thread on the 2-core
// reference machine (docs/performance.md, the fourth round): 0.75 M phyxel-steps/s per thread for
// the 10k box, 0.57-0.96 M for the render jobs to their end; 0.6 M, so most jobs finish sooner.
// Heat, melting and contact make a step dearer, so the estimate is a lower bound for them.
#pragma once

#include <cstddef>
#include <string>

namespace pba {

constexpr double kPhyxelStepsPerSecondPerThread = 0.6e6;

struct RunEstimate {
  double phyxels = 0;
  double phyxel_steps = 0;
  double seconds = 0;  // simulation only
  double state_bytes = 0;
  // "3.1e+08 phyxel-steps, about 5 min 40 s of simulation on 2 threads, simulator state 12 MiB"
  std::string str() const;
  int threads = 1;
};

RunEstimate estimate_run(std::size_t phyxels, long substeps, int threads, std::size_t state_bytes);

// 95 -> "1 min 35 s", 2e5 -> "2.3 days".
std::string format_duration(double seconds);

}  // namespace pba
