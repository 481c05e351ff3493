#include "pipeline/run_job.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "pipeline/frame_builder.h"
#include "pipeline/live_sim.h"
#include "pipeline/phyxel_export.h"
#include "pipeline/progress.h"
#include "pipeline/run_outputs.h"
#include "pipeline/scene_builder.h"
#include "pipeline/sim_cache.h"
#include "pipeline/surfel_export.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "util/output_paths.h"
#include "video/atomic_file.h"

namespace pba {

namespace {

using Clock = RunClock;

// simulate --export: a phyxel PLY (with --surfels also a surfel PLY) per frame, then the series
// files (ParaView opens each as a time series) and, last, the manifest that marks it complete.
class PlyExport {
 public:
  PlyExport(std::string dir, bool surfels) : dir_(std::move(dir)), surfels_(surfels) {
    make_dir(dir_);
    begin_phyxel_export(dir_);
  }

  void write(int k, const Simulator& sim, const std::vector<Mat3>& f, const SplatFrame& splats,
             const std::optional<FrameBuilder>& builder) {
    const auto te = Clock::now();
    const std::string path = phyxel_frame_path(dir_, k);
    write_phyxel_ply(path, sim.phyxels(), f);
    phyxel_files_.push_back(std::filesystem::path(path).filename().string());
    if (surfels_) {
      const std::string sp = surfel_frame_path(dir_, k);
      write_surfel_ply(sp, splats, builder->splat_bodies());
      surfel_files_.push_back(std::filesystem::path(sp).filename().string());
    }
    times_.push_back(sim.time());
    seconds_ += since(te);
  }

  void finish(const JobSpec& job, int frames, std::size_t phyxels) const {
    const std::filesystem::path dir(dir_);
    write_series_file((dir / "phyxels.ply.series").string(), phyxel_files_, times_);
    if (surfels_) write_series_file((dir / "surfels.ply.series").string(), surfel_files_, times_);
    finish_phyxel_export(dir_, frames, job.render.fps, phyxels, job.path);
  }

  // What an interrupted export leaves; empty if nothing was written.
  std::string left(int frames) const {
    if (times_.empty()) return "";
    return std::to_string(times_.size()) + " of " + std::to_string(frames) + " frames stay in '" +
           dir_ + "' without " + phyxel_manifest_path(dir_) + ", which marks a complete export";
  }
  double seconds() const { return seconds_; }

 private:
  std::string dir_;
  bool surfels_;
  std::vector<std::string> phyxel_files_, surfel_files_;
  std::vector<double> times_;
  double seconds_ = 0;
};

// simulate: frame k, exported and cached; the seconds spent caching it.
double simulate_frame(LiveSim& live, int k, int fps, const FrameHook& before_frame,
                      std::optional<PlyExport>& ply) {
  const std::vector<Mat3> f = live.advance(k, fps, before_frame, live.builder || ply);
  SplatFrame splats;
  if (live.builder) splats = live.builder->build(live.sim, f);
  if (ply) ply->write(k, live.sim, f, splats, live.builder);
  if (!live.cache) return 0;
  const auto tc = Clock::now();
  live.cache->write({k, live.sim.time(), std::move(splats)});
  live.checkpoint(k);
  return since(tc);
}

RunEstimate estimate_for(const JobSpec& job, const Simulator& sim, int threads) {
  const long substeps = static_cast<long>(std::ceil(1.0 / job.render.fps / sim.time_step() - 1e-9));
  return estimate_run(sim.phyxels().size(), substeps * (job.frame_count() - 1), threads,
                      sim.state_bytes());
}

}  // namespace

RunEstimate estimate_job(const JobSpec& job, int threads) {
  const Scene scene = build_scene(job, /*render=*/false, /*surfels=*/false);
  return estimate_for(job, Simulator(scene.sim), threads);
}

RunStats simulate_job(const JobSpec& job, const SimulateOptions& opt) {
  const auto t0 = Clock::now();
  refuse_unwritable({{opt.export_dir, output_dir_problem(opt.export_dir)},
                     {opt.stats_path, output_file_problem(opt.stats_path)}});
  check_resume(opt.resume, opt.cache_dir, opt.export_dir, "--export (export in another run)");
  const bool surfels = opt.export_surfels && !opt.export_dir.empty();
  // The cache and the surfel export need the surfels; else sampling them is wasted set-up.
  Scene scene = build_scene(job, /*render=*/false, !opt.cache_dir.empty() || surfels);
  const double ground = lowest_rest_y(scene.sim);
  LiveSim live(std::move(scene.sim));  // not held twice (a 1M-phyxel job peaks in the set-up)
  defer_interrupts();  // outputs from here on: stop between frames and say what stays
  std::optional<PlyExport> ply;
  if (!opt.export_dir.empty()) ply.emplace(opt.export_dir, surfels);
  make_stats_dir(opt.stats_path);
  live.start_checkpoints(job, opt.cache_dir, opt.checkpoint_every, opt.resume);
  std::optional<CacheWriter> cache;
  if (!opt.cache_dir.empty()) cache.emplace(opt.cache_dir, job, ground), live.cache = &*cache;
  if (cache || surfels) live.build_surfels(scene, job);
  const int start = opt.resume ? live.resume(opt.quiet) : 0;

  const int frames = job.frame_count();
  Progress progress("simulate", frames, !opt.quiet);
  double cache_seconds = 0;
  try {
    for (int k = start; k < frames; ++k) {
      live.checkpoint_if_interrupted(k, start);
      throw_if_interrupted();
      cache_seconds += simulate_frame(live, k, job.render.fps, opt.before_frame, ply);
      progress.update(k + 1, live.sim.time());
    }
  } catch (const Interrupted& e) {
    std::string left = resume_note(&live, opt.cache_dir);
    if (ply && !ply->left(frames).empty())
      left = ply->left(frames) + (left.empty() ? "" : "; " + left);
    throw Interrupted(e.signal, left, stopped_at(live.sim));
  }
  live.finish();
  if (ply) ply->finish(job, frames, live.sim.phyxels().size());
  progress.finish();

  RunStats s;
  live.fill_stats(scene, s);
  s.frames = frames;
  if (ply) s.stages["export"] = ply->seconds();
  if (cache) s.stages["cache"] = cache_seconds, s.cache_bytes = cache->bytes();
  finish_stats(s, t0, opt.stats_path);
  return s;
}

}  // namespace pba
