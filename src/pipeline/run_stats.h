// What a run measured, written as JSON by --stats: counts, the simulator's per-stage seconds
// and the pipeline stages' busy times with their overlap ratio.
#pragma once

#include <map>
#include <string>

namespace pba {

struct RunStats {
  std::size_t phyxels = 0, surfels = 0, substeps = 0, frames = 0;
  double neighbors_mean = 0, time_step = 0, wall_seconds = 0;
  std::size_t cache_bytes = 0;  // simulation cache written (sim_cache.h), 0 = none
  long rebases = -1;  // reference updates of bodies (sim/reference_update.h); -1 = no such stage
  std::map<std::string, double> stages;    // simulator stage -> seconds
  std::map<std::string, double> pipeline;  // pipeline stage -> busy seconds

  std::size_t phyxel_steps() const { return phyxels * substeps; }
  // Wall time over the sum of the pipeline stages' busy times: 1 / (number of stages) would be
  // perfect overlap, 1 no overlap at all.
  double overlap_ratio() const;
  std::string to_json() const;
};

void write_stats(const std::string& path, const RunStats& stats);

}  // namespace pba
