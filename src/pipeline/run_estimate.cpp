#include "pipeline/run_estimate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pipeline/resource_estimate.h"

namespace pba {

RunEstimate estimate_run(std::size_t phyxels, long substeps, int threads, std::size_t state_bytes) {
  RunEstimate e;
  e.threads = std::max(1, threads);
  e.phyxels = static_cast<double>(phyxels);
  e.phyxel_steps = static_cast<double>(phyxels) * static_cast<double>(std::max(0L, substeps));
  e.seconds = e.phyxel_steps / (kPhyxelStepsPerSecondPerThread * e.threads);
  e.state_bytes = static_cast<double>(state_bytes);
  return e;
}

std::string format_duration(double s) {
  char b[64];
  if (s < 60)
    std::snprintf(b, sizeof b, "%.0f s", std::max(1.0, std::ceil(s)));
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%d min %d s", static_cast<int>(s / 60),
                  static_cast<int>(std::fmod(s, 60)));
  else if (s < 86400 * 2)
    std::snprintf(b, sizeof b, "%.1f hours", s / 3600);
  else
    std::snprintf(b, sizeof b, "%.1f days", s / 86400);
  return b;
}

std::string RunEstimate::str() const {
  char b[64];
  std::snprintf(b, sizeof b, "%.2g phyxel-steps", phyxel_steps);
  return std::string(b) + ", about " + format_duration(seconds) + " of simulation on " +
         std::to_string(threads) + (threads == 1 ? " thread" : " threads") + ", simulator state " +
         format_bytes(state_bytes);
}

}  // namespace pba
