// render_job (pipeline/run_job.h): kept apart from simulate_job, so that pba-sim, which runs
// simulate and validate, links none of the renderer's and video's libraries (docs/design.md).
#include <algorithm>
#include <memory>

#include "pipeline/live_sim.h"
#include "pipeline/render_pipeline.h"
#include "pipeline/run_job.h"
#include "pipeline/run_outputs.h"
#include "pipeline/scene_builder.h"
#include "pipeline/sim_cache.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "util/output_paths.h"
#include "video/video_encoder.h"

namespace pba {

namespace {

VideoSettings video_settings(const JobSpec& job, const std::string& video) {
  VideoSettings vs;
  vs.path = video;
  vs.width = job.render.width;
  vs.height = job.render.height;
  vs.fps = job.render.fps;
  vs.codec = job.output.codec;
  vs.crf = job.output.crf;
  vs.preset = job.output.preset;
  return vs;
}

RenderPlan plan_render(const JobSpec& job, const RenderOptions& opt) {
  RenderPlan p;
  p.video = !opt.video.empty() ? opt.video : job.output.video;
  p.png_dir = !opt.png_dir.empty() ? opt.png_dir : job.output.frames;
  if (p.video.empty() && p.png_dir.empty())
    throw InputError(job.path +
                     ": nothing to render: set [output] video or frames, or pass -o / --png-dir");
  const int total = job.frame_count();
  p.first = std::clamp(opt.first_frame, 0, total);
  p.last = opt.last_frame < 0 ? total : std::min(opt.last_frame, total);
  if (p.first >= p.last)
    throw InputError("--frames selects no frames (job has " + std::to_string(total) + ")");
  check_resume(opt.resume, opt.cache_dir, opt.from_cache, "--from-cache (nothing is simulated)");
  p.vs = video_settings(job, p.video);
  // Everything that can be rejected (settings, meshes, memory) is checked before any
  // directory is made.
  if (!p.video.empty()) validate_video_settings(p.vs);
  // Impossible outputs (-o, --png-dir and --stats too) are refused before the scene is built.
  refuse_unwritable({{p.video, output_file_problem(p.video)},
                     {p.png_dir, output_dir_problem(p.png_dir)},
                     {opt.stats_path, output_file_problem(opt.stats_path)}});
  return p;
}

// render --from-cache: the cache, with the selected frames verified before anything is written.
std::optional<CacheReader> open_from_cache(const JobSpec& job, const std::string& dir,
                                           const RenderPlan& plan) {
  if (dir.empty()) return std::nullopt;
  std::optional<CacheReader> cache(std::in_place, dir, job);
  for (int k = plan.first; k < plan.last; ++k) cache->verify(k);
  return cache;
}

// From a cache only the view is built (no sampling, no simulator).
Scene view_scene(const JobSpec& job, const CacheReader& cache) {
  Scene scene;
  set_render_view(job, cache.ground_y(), scene.render, scene.camera);
  return scene;
}

}  // namespace

RunStats render_job(const JobSpec& job, const RenderOptions& opt) {
  const auto t0 = RunClock::now();
  const RenderPlan plan = plan_render(job, opt);
  const std::optional<CacheReader> from_cache = open_from_cache(job, opt.from_cache, plan);
  Scene scene = from_cache ? view_scene(job, *from_cache) : build_scene(job);
  std::optional<CacheWriter> to_cache;
  if (!opt.cache_dir.empty() && !from_cache)
    to_cache.emplace(opt.cache_dir, job, lowest_rest_y(scene.sim));
  if (!plan.video.empty()) make_parent_dirs(plan.video);
  if (!plan.png_dir.empty()) make_dir(plan.png_dir);
  make_stats_dir(opt.stats_path);

  std::unique_ptr<LiveSim> live;  // what a direct render simulates with
  if (!from_cache) {
    live = std::make_unique<LiveSim>(std::move(scene.sim));
    live->build_surfels(scene, job);
    if (to_cache) live->cache = &*to_cache;
  }
  defer_interrupts();  // outputs from here on: every stage stops cleanly on a signal
  int start = 0;       // frames before it are in the cache (--resume)
  if (live) {
    live->start_checkpoints(job, opt.cache_dir, opt.checkpoint_every, opt.resume);
    if (opt.resume) start = live->resume(opt.quiet);
  }

  RunStats s = run_render_pipeline(job, opt, plan, scene, from_cache ? &*from_cache : nullptr,
                                   live.get(), start);
  finish_stats(s, t0, opt.stats_path);
  return s;
}

}  // namespace pba
