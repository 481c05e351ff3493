#include "pipeline/render_pipeline.h"

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "pipeline/bounded_queue.h"
#include "pipeline/progress.h"
#include "render/splat_renderer.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "video/png_io.h"

namespace pba {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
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
// render's three stages, each on its own thread, joined by bounded queues: simulate (or read
// the cache) -> render -> encode and write. The first error of any stage stops all three.
class RenderPipeline {
 public:
  RenderPipeline(const JobSpec& job, const RenderOptions& opt, const RenderPlan& plan,
                 const Scene& scene, const CacheReader* from_cache, LiveSim* live, int start)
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
      throw Interrupted(e.signal, interrupted_note(), live_ ? stopped_at(live_->sim) : "");
    }
  }

  RunStats stats() const {
    RunStats s;
    if (live_) live_->fill_stats(scene_, s);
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
    const std::string frames =
        done_ == 1 ? " completed PNG frame stays" : " completed PNG frames stay";
    return std::to_string(done_) + frames + " in '" + plan_.png_dir + "'" + no_video +
           (note.empty() ? "" : "; " + note);
  }

  const JobSpec& job_;
  const RenderOptions& opt_;
  const RenderPlan& plan_;
  const Scene& scene_;
  const CacheReader* from_cache_;
  LiveSim* live_;
  const int start_;  // frames before it are in the cache (--resume)
  int sim_team_ = 0;
  BoundedQueue<FramePacket> frames_;
  BoundedQueue<ImagePacket> images_;
  FirstError error_;
  double sim_busy_ = 0, surfel_busy_ = 0, render_busy_ = 0, encode_busy_ = 0;
  int done_ = 0;  // frames encoded and written
};
}  // namespace

RunStats run_render_pipeline(const JobSpec& job, const RenderOptions& opt, const RenderPlan& plan,
                             const Scene& scene, const CacheReader* from_cache, LiveSim* live,
                             int start) {
  RenderPipeline pipeline(job, opt, plan, scene, from_cache, live, start);
  pipeline.run();
  return pipeline.stats();
}

}  // namespace pba
