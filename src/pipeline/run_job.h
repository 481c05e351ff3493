// Running a job: `simulate` (phyxels only, optional PLY export; pipeline/run_job.cpp) and
// `render` (the three-thread pipeline: simulation -> splat renderer -> video encoder / PNG
// writer; pipeline/render_job.cpp, apart, so that pba-sim links no renderer or video library).
#pragma once

#include <functional>
#include <string>

#include "job/job_spec.h"
#include "pipeline/checkpoint.h"
#include "pipeline/run_estimate.h"
#include "pipeline/run_stats.h"
#include "sim/simulator.h"

namespace pba {

// Called with the frame number just before the simulator advances to that frame; empty in
// normal use (the tests inject numerical faults through it: tools/fault_injection.h).
using FrameHook = std::function<void(int frame, Simulator& sim)>;

struct SimulateOptions {
  std::string export_dir;  // empty = no export
  std::string stats_path;  // empty = none
  bool quiet = false;
  std::string cache_dir;        // empty = none; else the simulation cache (pipeline/sim_cache.h)
  bool export_surfels = false;  // also DIR/surfels_NNNNN.ply (pipeline/surfel_export.h)
  // With a cache: checkpoints every this many frames, and --resume (pipeline/checkpoint.h).
  int checkpoint_every = kDefaultCheckpointEvery;
  bool resume = false;
  FrameHook before_frame;
};

struct RenderOptions {
  std::string video;    // overrides [output] video when set
  std::string png_dir;  // overrides [output] frames when set
  int first_frame = 0;  // render frames [first_frame, last_frame)
  int last_frame = -1;  // -1 = to the end
  std::string stats_path;
  bool quiet = false;
  std::size_t queue_capacity = 3;
  // OpenMP threads of the simulation thread (app/thread_plan.h); 0 = the caller's count.
  int sim_threads = 0;
  std::string cache_dir;   // also keep the rendered frames' splats as a simulation cache
  std::string from_cache;  // render from this cache instead of simulating
  int checkpoint_every = kDefaultCheckpointEvery;  // with cache_dir, as in SimulateOptions
  bool resume = false;
  FrameHook before_frame;
};

RunStats simulate_job(const JobSpec& job, const SimulateOptions& options);
RunStats render_job(const JobSpec& job, const RenderOptions& options);

// What validate estimates for the job's simulation on `threads` OpenMP threads (builds the
// scene, does not simulate): pba sweep --slurm sizes its array tasks with it.
RunEstimate estimate_job(const JobSpec& job, int threads);

// Everything validate reports: builds the scene without simulating.
std::string describe_job(const JobSpec& job);

}  // namespace pba
