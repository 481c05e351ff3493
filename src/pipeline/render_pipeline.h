// render's three stages (pipeline/run_job.h), each on its own thread, joined by bounded queues:
// simulate (or read the cache) -> render -> encode and write.
#pragma once

#include <string>

#include "job/job_spec.h"
#include "pipeline/live_sim.h"
#include "pipeline/run_job.h"
#include "pipeline/run_stats.h"
#include "pipeline/scene_builder.h"
#include "pipeline/sim_cache.h"
#include "video/video_encoder.h"

namespace pba {

// render's outputs and frames, checked before anything is built or made.
struct RenderPlan {
  std::string video, png_dir;
  int first = 0, last = 0;  // frames [first, last)
  VideoSettings vs;
};

// Runs frames [plan.first, plan.last) through the stages, from `from_cache` or simulated by
// `live` (frames before `start` are in its cache: --resume). The first error of any stage stops
// all three and is thrown, with the stage named; an interruption says what stays. Returns the
// stages' share of the stats.
RunStats run_render_pipeline(const JobSpec& job, const RenderOptions& opt, const RenderPlan& plan,
                             const Scene& scene, const CacheReader* from_cache, LiveSim* live,
                             int start);

}  // namespace pba
