#include "pipeline/live_sim.h"

#include <cstdio>

#include "util/error.h"
#include "util/interrupt.h"
#include "video/atomic_file.h"

namespace pba {

namespace {

// Simulates up to frame k. The simulator names the substep, time, phyxel and quantity of a
// numerical fault; the frame is the pipeline's, so it is added here.
void advance_to_frame(Simulator& sim, int k, int fps, const FrameHook& before_frame) {
  if (before_frame) before_frame(k, sim);
  try {
    sim.advance_to(static_cast<double>(k) / fps);
  } catch (const SimulationError& e) {
    throw SimulationError("frame " + std::to_string(k) + ": " + e.what());
  }
}

// Checkpoints of a run with a cache (pipeline/checkpoint.h).
std::optional<Checkpointer> make_checkpointer(const JobSpec& job, const std::string& cache_dir,
                                              int every, bool resume) {
  if (cache_dir.empty()) return std::nullopt;
  if (!resume) remove_quietly(checkpoint_path(cache_dir));  // an older run's: this one starts over
  // A signal lets the frame under way finish, so that it can be checkpointed.
  defer_interrupts(
      "pba: interrupted; finishing the frame to save a checkpoint (interrupt again to stop at "
      "once)\n");
  return std::optional<Checkpointer>(std::in_place, cache_dir, job, every);
}

}  // namespace

LiveSim::LiveSim(SimulationSetup setup) : sim(std::move(setup)), watchdog(sim) {
  sim.set_abort_check(throw_if_interrupted);
}

void LiveSim::build_surfels(const Scene& scene, const JobSpec& job) {
  builder.emplace(sim, scene.surfels, scene.static_surfels, job.render, object_colors(job),
                  scene.multi_surface);
}

void LiveSim::start_checkpoints(const JobSpec& job, const std::string& cache_dir, int every,
                                bool resume) {
  checkpoints = make_checkpointer(job, cache_dir, every, resume);
  if (checkpoints) sim.set_abort_check(nullptr);  // a frame is finished, then checkpointed
}

int LiveSim::resume(bool quiet) {
  return checkpoints->resume(sim, watchdog, *builder, *cache, quiet);
}

void LiveSim::checkpoint(int k) {
  if (checkpoints) checkpoints->frame_done(k, sim, watchdog, *builder, *cache);
}

void LiveSim::checkpoint_if_interrupted(int k, int start) {
  if (checkpoints && k > start && interrupt_signal()) checkpoint(k - 1);
}

std::vector<Mat3> LiveSim::advance(int k, int fps, const FrameHook& before_frame, bool gradients) {
  advance_to_frame(sim, k, fps, before_frame);
  if (!gradients) {
    watchdog.check(sim, k, sim.gradient_determinants());
    return {};
  }
  std::vector<Mat3> f = sim.deformation_gradients();
  watchdog.check(sim, k, f);
  return f;
}

void LiveSim::finish() {
  if (cache) cache->finish();
  if (checkpoints) checkpoints->finish();
}

void LiveSim::fill_stats(const Scene& scene, RunStats& s) const {
  s.phyxels = sim.phyxels().size();
  s.surfels = scene.surfels.size();
  s.neighbors_mean = sim.rest_report().neighbors_mean;
  s.substeps = sim.substeps();
  s.time_step = sim.time_step();
  for (const auto& [k, v] : sim.stage_seconds()) s.stages[k] = v;
  if (const ReferenceUpdate* ref = sim.reference_update())
    s.rebases = static_cast<long>(ref->rebases());
}

std::string resume_note(const LiveSim* live, const std::string& dir) {
  if (!live || !live->checkpoints || live->checkpoints->saved() < 0) return "";
  return "frames up to " + std::to_string(live->checkpoints->saved()) +
         " and a checkpoint stay in '" + dir +
         "': run again with --resume (and the same --cache) to continue";
}

std::string stopped_at(const Simulator& sim) {
  char t[32];
  std::snprintf(t, sizeof t, "%.4g", sim.time());
  return std::string("at t = ") + t + " s of the simulation";
}

}  // namespace pba
