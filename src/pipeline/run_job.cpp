#include "pipeline/run_job.h"

#include <omp.h>

#include <chrono>
#include <filesystem>
#include <initializer_list>
#include <memory>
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

// Refuses outputs that cannot be written (path, problem), before the scene is built.
void refuse_unwritable(std::initializer_list<std::pair<std::string, std::string>> outputs) {
  for (const auto& [path, problem] : outputs)
    if (!problem.empty()) throw InputError("cannot write '" + path + "': " + problem);
}

// The --stats file's directory, made and checked with the other outputs.
void make_stats_dir(const std::string& path) {
  if (!path.empty()) make_parent_dirs(path), check_output_directory(path);
}

void finish_stats(RunStats& s, Clock::time_point t0, const std::string& path) {
  s.wall_seconds = since(t0);
  if (!path.empty()) write_stats(path, s);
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

// A simulation under way and what checks and keeps its frames: the watchdog, the surfels (when
// something needs them), the cache (the caller's) and its checkpoints.
struct Live {
  Simulator sim;
  std::optional<FrameBuilder> builder;
  Watchdog watchdog;
  CacheWriter* cache = nullptr;
  std::optional<Checkpointer> checkpoints;

  explicit Live(const Scene& scene) : sim(scene.sim), watchdog(sim) {
    sim.set_abort_check(throw_if_interrupted);
  }
  // Built from the first frame's state, also when resuming.
  void build_surfels(const Scene& scene, const JobSpec& job) {
    builder.emplace(sim, scene.surfels, scene.static_surfels, job.render, object_colors(job),
                    scene.multi_surface);
  }
  void start_checkpoints(const JobSpec& job, const std::string& cache_dir, int every, bool resume) {
    checkpoints = make_checkpointer(job, cache_dir, every, resume);
    if (checkpoints) sim.set_abort_check(nullptr);  // a frame is finished, then checkpointed
  }
  // --resume: the state of the checkpoint; the first frame still to simulate.
  int resume(bool quiet) { return checkpoints->resume(sim, watchdog, *builder, *cache, quiet); }
  void checkpoint(int k) {
    if (checkpoints) checkpoints->frame_done(k, sim, watchdog, *builder, *cache);
  }
  // A signal before frame k: the last frame, if not yet saved, is checkpointed.
  void checkpoint_if_interrupted(int k, int start) {
    if (checkpoints && k > start && interrupt_signal()) checkpoint(k - 1);
  }
  // Simulates up to frame k and checks it; its deformation gradients.
  std::vector<Mat3> advance(int k, int fps, const FrameHook& before_frame) {
    advance_to_frame(sim, k, fps, before_frame);
    std::vector<Mat3> f = sim.deformation_gradients();
    watchdog.check(sim, k, f);
    return f;
  }
  void finish() {
    if (cache) cache->finish();
    if (checkpoints) checkpoints->finish();
  }
};

std::string resume_note(const Live* live, const std::string& dir) {
  if (!live || !live->checkpoints || live->checkpoints->saved() < 0) return "";
  return "frames up to " + std::to_string(live->checkpoints->saved()) +
         " and a checkpoint stay in '" + dir +
         "': run again with --resume (and the same --cache) to continue";
}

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
double simulate_frame(Live& live, int k, int fps, const FrameHook& before_frame,
                      std::optional<PlyExport>& ply) {
  const std::vector<Mat3> f = live.advance(k, fps, before_frame);
  SplatFrame splats;
  if (live.builder) splats = live.builder->build(live.sim, f);
  if (ply) ply->write(k, live.sim, f, splats, live.builder);
  if (!live.cache) return 0;
  const auto tc = Clock::now();
  live.cache->write({k, live.sim.time(), std::move(splats)});
  live.checkpoint(k);
  return since(tc);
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

// render's outputs and frames, checked before anything is built or made.
struct RenderPlan {
  std::string video, png_dir;
  int first = 0, last = 0;  // frames [first, last)
  VideoSettings vs;
};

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

// render's three stages, each on its own thread, joined by bounded queues: simulate (or read
// the cache) -> render -> encode and write. The first error of any stage stops all three.
class RenderPipeline {
 public:
  RenderPipeline(const JobSpec& job, const RenderOptions& opt, const RenderPlan& plan,
                 const Scene& scene, const CacheReader* from_cache, Live* live, int start)
      : job_(job),
        opt_(opt),
        plan_(plan),
        scene_(scene),
        from_cache_(from_cache),
        live_(live),
        start_(start),
        frames_(opt.queue_capacity),
        images_(opt.queue_capacity) {}

  void run() {
    // OpenMP's thread count is per thread: the simulation thread must set its own, or it runs
    // with the default team (all cores, spinning against llvmpipe) whatever the plan says.
    sim_team_ = opt_.sim_threads > 0 ? opt_.sim_threads : omp_get_max_threads();
    std::thread simulate([this] { simulate_stage(); });
    std::thread render([this] { render_stage(); });
    std::thread encode([this] { encode_stage(); });
    simulate.join();
    render.join();
    encode.join();
    try {
      error_.rethrow();
    } catch (const Interrupted& e) {
      const std::string note = interrupted_note();
      if (note.empty()) throw;
      throw Interrupted(e.signal, note);
    }
  }

  RunStats stats() const {
    RunStats s;
    if (live_) fill_sim_stats(live_->sim, scene_, s);
    if (live_ && live_->cache) s.cache_bytes = live_->cache->bytes();
    s.frames = plan_.last - plan_.first;
    if (live_) s.stages["surfels"] = surfel_busy_;
    s.pipeline["simulate"] = sim_busy_ + surfel_busy_;
    s.pipeline["render"] = render_busy_;
    s.pipeline["encode"] = encode_busy_;
    return s;
  }

 private:
  void fail(const char* stage) {
    error_.set(stage, std::current_exception());
    frames_.abort();
    images_.abort();
  }

  void simulate_stage() {
    omp_set_num_threads(sim_team_);
    try {
      for (int k = from_cache_ ? plan_.first : 0; k < plan_.last; ++k) {
        if (live_) live_->checkpoint_if_interrupted(k, start_);
        throw_if_interrupted();
        if (!next_frame(k)) return;
      }
      if (live_) live_->finish();
      frames_.close();
    } catch (...) {
      fail("simulation");
    }
  }

  // Frame k, read or simulated, handed on if selected; false once the pipeline stopped.
  bool next_frame(int k) {
    const auto ts = Clock::now();
    if (from_cache_) return hand_on(k, from_cache_->read(k), ts);
    if (k < start_) {  // resumed: simulated before, the frame is in the cache
      if (k < plan_.first) return true;
      return hand_on(k, live_->cache->reread(k), ts);
    }
    Simulator& sim = live_->sim;
    const std::vector<Mat3> f = live_->advance(k, job_.render.fps, opt_.before_frame);
    sim_busy_ += since(ts);
    if (k < plan_.first) return true;
    const auto tf = Clock::now();
    FramePacket packet{k, sim.time(), live_->builder->build(sim, f)};
    if (live_->cache) live_->cache->write({k, packet.time, packet.splats});
    live_->checkpoint(k);
    surfel_busy_ += since(tf);
    if (frames_.push(std::move(packet))) return true;
    // Stopped while waiting to hand the frame on (a signal stopped the other stages): the
    // frame is cached, so it is checkpointed now.
    live_->checkpoint(k);
    return false;
  }

  bool hand_on(int k, CachedFrame c, Clock::time_point ts) {
    sim_busy_ += since(ts);
    return frames_.push({k, c.time, std::move(c.splats)});
  }

  void render_stage() {
    try {
      SplatRenderer renderer(scene_.render);
      while (std::optional<FramePacket> f = frames_.pop()) {
        throw_if_interrupted();
        const auto tr = Clock::now();
        ImagePacket packet{f->frame, f->time, renderer.render(f->splats, scene_.camera)};
        render_busy_ += since(tr);
        if (!images_.push(std::move(packet))) return;
      }
      images_.close();
    } catch (...) {
      fail("render");
    }
  }

  void encode_stage() {
    try {
      std::optional<VideoEncoder> encoder;
      if (!plan_.video.empty()) encoder.emplace(plan_.vs);
      Progress progress("render", plan_.last - plan_.first, !opt_.quiet);
      while (std::optional<ImagePacket> img = images_.pop()) {
        throw_if_interrupted();
        const auto te = Clock::now();
        if (encoder) encoder->write(img->image);
        if (!plan_.png_dir.empty()) {
          char name[32];
          std::snprintf(name, sizeof name, "frame_%05d.png", img->frame);
          write_png((std::filesystem::path(plan_.png_dir) / name).string(), img->image);
        }
        encode_busy_ += since(te);
        progress.update(++done_, img->time);
      }
      progress.finish();
      // Only a complete run renames the video into place; otherwise ~VideoEncoder deletes it.
      if (done_ == plan_.last - plan_.first && encoder) encoder->finish();
    } catch (...) {
      fail("encode");
    }
  }

  // What an interrupted render leaves: PNG frames, a checkpoint; empty if nothing.
  std::string interrupted_note() const {
    const std::string note = resume_note(live_, opt_.cache_dir);
    const std::string no_video = plan_.video.empty() ? "" : "; no video was left";
    if (plan_.png_dir.empty() || done_ == 0) return note.empty() ? "" : note + no_video;
    return std::to_string(done_) + " completed PNG frames stay in '" + plan_.png_dir + "'" +
           no_video + (note.empty() ? "" : "; " + note);
  }

  const JobSpec& job_;
  const RenderOptions& opt_;
  const RenderPlan& plan_;
  const Scene& scene_;
  const CacheReader* from_cache_;
  Live* live_;
  const int start_;  // frames before it are in the cache (--resume)
  int sim_team_ = 0;
  BoundedQueue<FramePacket> frames_;
  BoundedQueue<ImagePacket> images_;
  FirstError error_;
  double sim_busy_ = 0, surfel_busy_ = 0, render_busy_ = 0, encode_busy_ = 0;
  int done_ = 0;  // frames encoded and written
};

}  // namespace

RunEstimate estimate_job(const JobSpec& job, int threads) {
  const Scene scene = build_scene(job, /*render=*/false);
  return estimate_for(job, Simulator(scene.sim), threads);
}

RunStats simulate_job(const JobSpec& job, const SimulateOptions& opt) {
  const auto t0 = Clock::now();
  refuse_unwritable({{opt.export_dir, output_dir_problem(opt.export_dir)},
                     {opt.stats_path, output_file_problem(opt.stats_path)}});
  check_resume(opt.resume, opt.cache_dir, opt.export_dir, "--export (export in another run)");
  const Scene scene = build_scene(job, /*render=*/false);
  Live live(scene);
  defer_interrupts();  // outputs from here on: stop between frames and say what stays
  const bool surfels = opt.export_surfels && !opt.export_dir.empty();
  std::optional<PlyExport> ply;
  if (!opt.export_dir.empty()) ply.emplace(opt.export_dir, surfels);
  make_stats_dir(opt.stats_path);
  live.start_checkpoints(job, opt.cache_dir, opt.checkpoint_every, opt.resume);
  std::optional<CacheWriter> cache;
  if (!opt.cache_dir.empty())
    cache.emplace(opt.cache_dir, job, lowest_rest_y(scene.sim)), live.cache = &*cache;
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
    if (left.empty()) throw;
    throw Interrupted(e.signal, left);
  }
  live.finish();
  if (ply) ply->finish(job, frames, live.sim.phyxels().size());
  progress.finish();

  RunStats s;
  fill_sim_stats(live.sim, scene, s);
  s.frames = frames;
  if (ply) s.stages["export"] = ply->seconds();
  if (cache) s.stages["cache"] = cache_seconds, s.cache_bytes = cache->bytes();
  finish_stats(s, t0, opt.stats_path);
  return s;
}

RunStats render_job(const JobSpec& job, const RenderOptions& opt) {
  const auto t0 = Clock::now();
  const RenderPlan plan = plan_render(job, opt);
  const std::optional<CacheReader> from_cache = open_from_cache(job, opt.from_cache, plan);
  const Scene scene = from_cache ? view_scene(job, *from_cache) : build_scene(job);
  std::optional<CacheWriter> to_cache;
  if (!opt.cache_dir.empty() && !from_cache)
    to_cache.emplace(opt.cache_dir, job, lowest_rest_y(scene.sim));
  if (!plan.video.empty()) make_parent_dirs(plan.video);
  if (!plan.png_dir.empty()) make_dir(plan.png_dir);
  make_stats_dir(opt.stats_path);

  std::unique_ptr<Live> live;  // what a direct render simulates with
  if (!from_cache) {
    live = std::make_unique<Live>(scene);
    live->build_surfels(scene, job);
    if (to_cache) live->cache = &*to_cache;
  }
  defer_interrupts();  // outputs from here on: every stage stops cleanly on a signal
  int start = 0;       // frames before it are in the cache (--resume)
  if (live) {
    live->start_checkpoints(job, opt.cache_dir, opt.checkpoint_every, opt.resume);
    if (opt.resume) start = live->resume(opt.quiet);
  }

  RenderPipeline pipeline(job, opt, plan, scene, from_cache ? &*from_cache : nullptr, live.get(),
                          start);
  pipeline.run();
  RunStats s = pipeline.stats();
  finish_stats(s, t0, opt.stats_path);
  return s;
}

}  // namespace pba
