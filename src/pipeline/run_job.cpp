#include "pipeline/run_job.h"

#include <omp.h>

#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include "pipeline/bounded_queue.h"
#include "pipeline/frame_builder.h"
#include "pipeline/phyxel_export.h"
#include "pipeline/progress.h"
#include "pipeline/scene_builder.h"
#include "pipeline/sim_cache.h"
#include "pipeline/surfel_export.h"
#include "render/splat_renderer.h"
#include "sim/watchdog.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "util/output_paths.h"
#include "video/atomic_file.h"
#include "video/png_io.h"
#include "video/video_encoder.h"

namespace pba {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void make_parent_dirs(const std::string& file) {
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw_cannot_create(file + ": cannot create output directory '" + dir.string() + "'",
                        ec.value());  // a full disk (no inodes left) is exit 1
}

void make_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw_cannot_create(dir + ": cannot create output directory", ec.value());
  if (!std::filesystem::is_directory(dir))
    throw InputError(dir + ": cannot create output directory");
}

void fill_sim_stats(const Simulator& sim, const Scene& scene, RunStats& s) {
  s.phyxels = sim.phyxels().size();
  s.surfels = scene.surfels.size();
  s.neighbors_mean = sim.rest_report().neighbors_mean;
  s.substeps = sim.substeps();
  s.time_step = sim.time_step();
  for (const auto& [k, v] : sim.stage_seconds()) s.stages[k] = v;
  if (const ReferenceUpdate* ref = sim.reference_update())
    s.rebases = static_cast<long>(ref->rebases());
}

// The first error of any stage, kept with the stage's name; the others stop.
class FirstError {
 public:
  void set(const char* stage, std::exception_ptr e) {
    std::lock_guard lock(mutex_);
    if (!error_) error_ = e, stage_ = stage;
  }
  // Rethrows the error with the stage named, keeping its category (exit code).
  void rethrow() const {
    if (!error_) return;
    try {
      std::rethrow_exception(error_);
    } catch (const Interrupted&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;  // main reports it with the memory estimate
    } catch (const InputError& e) {
      throw InputError(stage_ + " stage: " + e.what());
    } catch (const SimulationError& e) {
      throw SimulationError(stage_ + " stage: " + e.what());
    } catch (const std::exception& e) {
      throw InternalError(stage_ + " stage: " + e.what());
    }
  }

 private:
  std::mutex mutex_;
  std::exception_ptr error_;
  std::string stage_;
};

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

// --resume needs the cache to resume and no output it cannot resume (`other`, the option
// `other_option`): checked before the scene is built.
void check_resume(bool resume, const std::string& cache_dir, const std::string& other,
                  const char* other_option) {
  if (resume && cache_dir.empty())
    throw InputError("--resume: needs --cache DIR (the cache and checkpoint to continue)");
  if (resume && !other.empty()) throw InputError(std::string("--resume: not with ") + other_option);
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

std::string resume_note(const std::optional<Checkpointer>& c, const std::string& dir) {
  if (!c || c->saved() < 0) return "";
  return "frames up to " + std::to_string(c->saved()) + " and a checkpoint stay in '" + dir +
         "': run again with --resume (and the same --cache) to continue";
}

struct FramePacket {
  int frame = 0;
  double time = 0;
  SplatFrame splats;
};
struct ImagePacket {
  int frame = 0;
  double time = 0;
  Image image;
};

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
  for (const auto& [path, problem] :
       {std::pair{opt.export_dir, output_dir_problem(opt.export_dir)},
        std::pair{opt.stats_path, output_file_problem(opt.stats_path)}})
    if (!problem.empty()) throw InputError("cannot write '" + path + "': " + problem);
  const bool exporting = !opt.export_dir.empty();
  check_resume(opt.resume, opt.cache_dir, opt.export_dir, "--export (export in another run)");
  const bool surfels = opt.export_surfels && exporting;
  // The cache and the surfel export need the surfels; else sampling them is wasted set-up.
  const Scene scene = build_scene(job, /*render=*/false, !opt.cache_dir.empty() || surfels);
  Simulator sim(scene.sim);
  sim.set_abort_check(throw_if_interrupted);
  defer_interrupts();  // outputs from here on: stop between frames and say what stays
  if (exporting) make_dir(opt.export_dir), begin_phyxel_export(opt.export_dir);
  if (!opt.stats_path.empty())
    make_parent_dirs(opt.stats_path), check_output_directory(opt.stats_path);
  Watchdog watchdog(sim);
  std::optional<CacheWriter> cache;
  std::optional<FrameBuilder> builder;
  std::optional<Checkpointer> checkpoints =
      make_checkpointer(job, opt.cache_dir, opt.checkpoint_every, opt.resume);
  if (checkpoints) sim.set_abort_check(nullptr);  // a frame is finished, then checkpointed
  if (!opt.cache_dir.empty()) cache.emplace(opt.cache_dir, job, lowest_rest_y(scene.sim));
  if (cache || surfels)  // built from the first frame's state, also when resuming
    builder.emplace(sim, scene.surfels, scene.static_surfels, job.render, object_colors(job),
                    scene.multi_surface);
  const int start =
      opt.resume ? checkpoints->resume(sim, watchdog, *builder, *cache, opt.quiet) : 0;
  std::vector<std::string> phyxel_files, surfel_files;
  std::vector<double> times;
  const int frames = job.frame_count();
  Progress progress("simulate", frames, !opt.quiet);
  double export_seconds = 0, cache_seconds = 0;
  int exported = 0;
  try {
    for (int k = start; k < frames; ++k) {
      if (checkpoints && k > start && interrupt_signal())  // the last frame, if not yet saved
        checkpoints->frame_done(k - 1, sim, watchdog, *builder, *cache);
      throw_if_interrupted();
      advance_to_frame(sim, k, job.render.fps, opt.before_frame);
      const std::vector<Mat3> f = sim.deformation_gradients();
      watchdog.check(sim, k, f);
      SplatFrame splats;
      if (builder) splats = builder->build(sim, f);
      if (exporting) {
        const auto te = Clock::now();
        const std::string path = phyxel_frame_path(opt.export_dir, k);
        write_phyxel_ply(path, sim.phyxels(), f);
        phyxel_files.push_back(std::filesystem::path(path).filename().string());
        if (surfels) {
          const std::string sp = surfel_frame_path(opt.export_dir, k);
          write_surfel_ply(sp, splats, builder->splat_bodies());
          surfel_files.push_back(std::filesystem::path(sp).filename().string());
        }
        times.push_back(sim.time());
        export_seconds += since(te);
        ++exported;
      }
      if (cache) {
        const auto tc = Clock::now();
        cache->write({k, sim.time(), std::move(splats)});
        if (checkpoints) checkpoints->frame_done(k, sim, watchdog, *builder, *cache);
        cache_seconds += since(tc);
      }
      progress.update(k + 1, sim.time());
    }
  } catch (const Interrupted& e) {
    std::string left = resume_note(checkpoints, opt.cache_dir);
    if (exporting && exported > 0)
      left = std::to_string(exported) + " of " + std::to_string(frames) + " frames stay in '" +
             opt.export_dir + "' without " + phyxel_manifest_path(opt.export_dir) +
             ", which marks a complete export" + (left.empty() ? "" : "; " + left);
    if (left.empty()) throw;
    throw Interrupted(e.signal, left);
  }
  if (cache) cache->finish();
  if (checkpoints) checkpoints->finish();
  if (exporting) {  // the series files (ParaView opens each as a time series), the manifest last
    const std::filesystem::path dir(opt.export_dir);
    write_series_file((dir / "phyxels.ply.series").string(), phyxel_files, times);
    if (surfels) write_series_file((dir / "surfels.ply.series").string(), surfel_files, times);
    finish_phyxel_export(opt.export_dir, frames, job.render.fps, sim.phyxels().size(), job.path);
  }
  progress.finish();
  RunStats s;
  fill_sim_stats(sim, scene, s);
  s.frames = frames;
  if (!opt.export_dir.empty()) s.stages["export"] = export_seconds;
  if (cache) s.stages["cache"] = cache_seconds, s.cache_bytes = cache->bytes();
  s.wall_seconds = since(t0);
  if (!opt.stats_path.empty()) write_stats(opt.stats_path, s);
  return s;
}

RunStats render_job(const JobSpec& job, const RenderOptions& opt) {
  const auto t0 = Clock::now();
  const std::string video = !opt.video.empty() ? opt.video : job.output.video;
  const std::string png_dir = !opt.png_dir.empty() ? opt.png_dir : job.output.frames;
  if (video.empty() && png_dir.empty())
    throw InputError(job.path +
                     ": nothing to render: set [output] video or frames, or pass -o / --png-dir");
  const int total = job.frame_count();
  const int first = std::clamp(opt.first_frame, 0, total);
  const int last = opt.last_frame < 0 ? total : std::min(opt.last_frame, total);
  if (first >= last)
    throw InputError("--frames selects no frames (job has " + std::to_string(total) + ")");
  check_resume(opt.resume, opt.cache_dir, opt.from_cache, "--from-cache (nothing is simulated)");
  VideoSettings vs;
  vs.path = video;
  vs.width = job.render.width;
  vs.height = job.render.height;
  vs.fps = job.render.fps;
  vs.codec = job.output.codec;
  vs.crf = job.output.crf;
  vs.preset = job.output.preset;
  // Everything that can be rejected (settings, meshes, memory) is checked before any
  // directory is made.
  if (!video.empty()) validate_video_settings(vs);
  // Impossible outputs (-o, --png-dir and --stats too) are refused before the scene is built.
  for (const auto& [path, problem] :
       {std::pair{video, output_file_problem(video)},
        std::pair{png_dir, output_dir_problem(png_dir)},
        std::pair{opt.stats_path, output_file_problem(opt.stats_path)}})
    if (!problem.empty()) throw InputError("cannot write '" + path + "': " + problem);
  // From a cache: only the view is built (no sampling, no simulator).
  std::optional<CacheReader> from_cache;
  if (!opt.from_cache.empty()) {
    from_cache.emplace(opt.from_cache, job);
    for (int k = first; k < last; ++k) from_cache->verify(k);  // before anything is written
  }
  Scene scene;
  if (from_cache)
    set_render_view(job, from_cache->ground_y(), scene.render, scene.camera);
  else
    scene = build_scene(job);
  std::optional<CacheWriter> to_cache;
  if (!opt.cache_dir.empty() && !from_cache)
    to_cache.emplace(opt.cache_dir, job, lowest_rest_y(scene.sim));
  if (!video.empty()) make_parent_dirs(video);
  if (!png_dir.empty()) make_dir(png_dir);
  if (!opt.stats_path.empty())
    make_parent_dirs(opt.stats_path), check_output_directory(opt.stats_path);

  struct Live {  // what a direct render simulates with
    Simulator sim;
    FrameBuilder builder;
    Watchdog watchdog;
    Live(const Scene& scene, const JobSpec& job)
        : sim(scene.sim),
          builder(sim, scene.surfels, scene.static_surfels, job.render, object_colors(job),
                  scene.multi_surface),
          watchdog(sim) {
      sim.set_abort_check(throw_if_interrupted);
    }
  };
  std::unique_ptr<Live> live = from_cache ? nullptr : std::make_unique<Live>(scene, job);
  defer_interrupts();  // outputs from here on: every stage stops cleanly on a signal
  std::optional<Checkpointer> checkpoints;
  int start = 0;  // frames before it are in the cache (--resume)
  if (live) {
    checkpoints = make_checkpointer(job, opt.cache_dir, opt.checkpoint_every, opt.resume);
    if (checkpoints) live->sim.set_abort_check(nullptr);  // a frame is finished, checkpointed
    if (opt.resume)
      start = checkpoints->resume(live->sim, live->watchdog, live->builder, *to_cache, opt.quiet);
  }

  BoundedQueue<FramePacket> frames(opt.queue_capacity);
  BoundedQueue<ImagePacket> images(opt.queue_capacity);
  FirstError error;
  auto fail = [&](const char* stage) {
    error.set(stage, std::current_exception());
    frames.abort();
    images.abort();
  };
  double sim_busy = 0, surfel_busy = 0, render_busy = 0, encode_busy = 0;
  int done = 0;  // frames encoded and written

  // OpenMP's thread count is per thread: the simulation thread must set its own, or it runs
  // with the default team (all cores, spinning against llvmpipe) whatever the plan says.
  const int sim_team = opt.sim_threads > 0 ? opt.sim_threads : omp_get_max_threads();
  std::thread simulate([&] {
    omp_set_num_threads(sim_team);
    try {
      for (int k = from_cache ? first : 0; k < last; ++k) {
        if (checkpoints && k > start && interrupt_signal())  // the last frame, if not yet saved
          checkpoints->frame_done(k - 1, live->sim, live->watchdog, live->builder, *to_cache);
        throw_if_interrupted();
        const auto ts = Clock::now();
        if (from_cache) {
          CachedFrame c = from_cache->read(k);
          sim_busy += since(ts);
          if (!frames.push({k, c.time, std::move(c.splats)})) return;
          continue;
        }
        if (k < start) {  // resumed: simulated before, the frame is in the cache
          if (k < first) continue;
          CachedFrame c = to_cache->reread(k);
          sim_busy += since(ts);
          if (!frames.push({k, c.time, std::move(c.splats)})) return;
          continue;
        }
        Simulator& sim = live->sim;
        advance_to_frame(sim, k, job.render.fps, opt.before_frame);
        const std::vector<Mat3> f = sim.deformation_gradients();
        live->watchdog.check(sim, k, f);
        sim_busy += since(ts);
        if (k < first) continue;
        const auto tf = Clock::now();
        FramePacket packet{k, sim.time(), live->builder.build(sim, f)};
        if (to_cache) to_cache->write({k, packet.time, packet.splats});
        if (checkpoints) checkpoints->frame_done(k, sim, live->watchdog, live->builder, *to_cache);
        surfel_busy += since(tf);
        if (!frames.push(std::move(packet))) {
          // Stopped while waiting to hand the frame on (a signal stopped the other stages):
          // the frame is cached, so it is checkpointed now.
          if (checkpoints)
            checkpoints->frame_done(k, sim, live->watchdog, live->builder, *to_cache);
          return;
        }
      }
      if (to_cache) to_cache->finish();
      if (checkpoints) checkpoints->finish();
      frames.close();
    } catch (...) {
      fail("simulation");
    }
  });

  std::thread render([&] {
    try {
      SplatRenderer renderer(scene.render);
      while (std::optional<FramePacket> f = frames.pop()) {
        throw_if_interrupted();
        const auto tr = Clock::now();
        ImagePacket packet{f->frame, f->time, renderer.render(f->splats, scene.camera)};
        render_busy += since(tr);
        if (!images.push(std::move(packet))) return;
      }
      images.close();
    } catch (...) {
      fail("render");
    }
  });

  std::thread encode([&] {
    try {
      std::optional<VideoEncoder> encoder;
      if (!video.empty()) encoder.emplace(vs);
      Progress progress("render", last - first, !opt.quiet);
      while (std::optional<ImagePacket> img = images.pop()) {
        throw_if_interrupted();
        const auto te = Clock::now();
        if (encoder) encoder->write(img->image);
        if (!png_dir.empty()) {
          char name[32];
          std::snprintf(name, sizeof name, "frame_%05d.png", img->frame);
          write_png((std::filesystem::path(png_dir) / name).string(), img->image);
        }
        encode_busy += since(te);
        progress.update(++done, img->time);
      }
      progress.finish();
      // Only a complete run renames the video into place; otherwise ~VideoEncoder deletes it.
      if (done == last - first && encoder) encoder->finish();
    } catch (...) {
      fail("encode");
    }
  });

  simulate.join();
  render.join();
  encode.join();
  try {
    error.rethrow();
  } catch (const Interrupted& e) {
    const std::string note = resume_note(checkpoints, opt.cache_dir);
    if (png_dir.empty() || done == 0) {
      if (note.empty()) throw;
      throw Interrupted(e.signal, note + (video.empty() ? "" : "; no video was left"));
    }
    throw Interrupted(e.signal, std::to_string(done) + " completed PNG frames stay in '" + png_dir +
                                    "'" + (video.empty() ? "" : "; no video was left") +
                                    (note.empty() ? "" : "; " + note));
  }

  RunStats s;
  if (live) fill_sim_stats(live->sim, scene, s);
  if (to_cache) s.cache_bytes = to_cache->bytes();
  s.frames = last - first;
  if (live) s.stages["surfels"] = surfel_busy;
  s.pipeline["simulate"] = sim_busy + surfel_busy;
  s.pipeline["render"] = render_busy;
  s.pipeline["encode"] = encode_busy;
  s.wall_seconds = since(t0);
  if (!opt.stats_path.empty()) write_stats(opt.stats_path, s);
  return s;
}

}  // namespace pba
