// A simulation under way, as `simulate` and `render` run it (pipeline/run_job.h): the simulator
// with its watchdog, the surfels when something needs them, and the cache and checkpoints that
// keep its frames.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "job/job_spec.h"
#include "pipeline/checkpoint.h"
#include "pipeline/frame_builder.h"
#include "pipeline/run_job.h"
#include "pipeline/run_stats.h"
#include "pipeline/scene_builder.h"
#include "pipeline/sim_cache.h"
#include "sim/simulator.h"
#include "sim/watchdog.h"

namespace pba {

struct LiveSim {
  Simulator sim;
  std::optional<FrameBuilder> builder;
  Watchdog watchdog;
  CacheWriter* cache = nullptr;  // the caller's; null without --cache
  std::optional<Checkpointer> checkpoints;

  // The scene's simulation setup moves in (its bodies' arrays end in the phyxels).
  explicit LiveSim(SimulationSetup setup);
  // Built from the first frame's state, also when resuming.
  void build_surfels(const Scene& scene, const JobSpec& job);
  // Checkpoints of a run with a cache (none without `cache_dir`).
  void start_checkpoints(const JobSpec& job, const std::string& cache_dir, int every, bool resume);
  // --resume: the state of the checkpoint; the first frame still to simulate.
  int resume(bool quiet);
  void checkpoint(int k);
  // A signal before frame k: the last frame, if not yet saved, is checkpointed.
  void checkpoint_if_interrupted(int k, int start);
  // Simulates up to frame k and checks it; its deformation gradients, if `gradients` (else
  // none: the check needs only det F, and a large job's peak memory is at this point).
  std::vector<Mat3> advance(int k, int fps, const FrameHook& before_frame, bool gradients = true);
  void finish();  // the cache's manifest; the checkpoint is no longer needed
  void fill_stats(const Scene& scene, RunStats& s) const;
};

// What an interrupted run leaves for --resume; "" without a checkpoint (or without `live`).
std::string resume_note(const LiveSim* live, const std::string& cache_dir);
// Where an interrupted simulation stopped: "at t = 0.431 s of the simulation".
std::string stopped_at(const Simulator& sim);

}  // namespace pba
