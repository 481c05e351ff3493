#include "pipeline/run_job.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>

#include "pipeline/bounded_queue.h"
#include "pipeline/fault_injection.h"
#include "pipeline/frame_builder.h"
#include "pipeline/phyxel_export.h"
#include "pipeline/progress.h"
#include "pipeline/scene_builder.h"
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
void advance_to_frame(Simulator& sim, int k, int fps, const std::optional<NanInjection>& nan) {
  inject_nan(nan, k, sim);
  try {
    sim.advance_to(static_cast<double>(k) / fps);
  } catch (const SimulationError& e) {
    throw SimulationError("frame " + std::to_string(k) + ": " + e.what());
  }
}

// Simulation and rasterisation run at the same time, so they split the cores instead of both
// taking all of them: oversubscribed OpenMP barriers cost a time slice each, which made the
// demo 1.7x slower on 2 cores. llvmpipe gets a quarter (at least one), the simulator the rest.
// An explicit --threads or LP_NUM_THREADS wins. Results do not depend on either count.
void split_threads(int sim_threads) {
  const int cores = std::max(1, omp_get_num_procs());
  int raster = std::max(1, cores / 4);
  if (const char* lp = std::getenv("LP_NUM_THREADS"))
    raster = std::max(1, std::atoi(lp));
  else
    setenv("LP_NUM_THREADS", std::to_string(raster).c_str(), 0);
  omp_set_num_threads(sim_threads > 0 ? sim_threads : std::max(1, cores - raster));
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

}  // namespace

std::string describe_job(const JobSpec& job) {
  const Scene scene = build_scene(job);
  Simulator sim(scene.sim);
  std::ostringstream o;
  o << job.path << ": valid\n";
  for (std::size_t b = 0; b < scene.objects.size(); ++b) {
    const ObjectSummary& s = scene.objects[b];
    o << "  object '" << s.name << "': " << s.phyxels << " phyxels (" << s.pinned << " pinned), "
      << s.surfels << " surfels, volume " << s.volume << " m^3, mass " << s.mass << " kg\n";
  }
  const RestStateReport& r = sim.rest_report();
  o << "  neighbours per phyxel: mean " << r.neighbors_mean << ", min " << r.neighbors_min
    << ", max " << r.neighbors_max << "\n";
  if (r.grown) o << "  " << r.grown << " phyxels needed a larger support for a well-posed fit\n";
  if (r.regularized)
    o << "  " << r.regularized
      << " phyxels have coplanar or collinear neighbours (thin parts): regularised MLS fit\n";
  const double frame_dt = 1.0 / job.render.fps;
  o << "  time step " << sim.time_step() << " s (CFL limit " << sim.cfl_time_step() << " s), "
    << std::ceil(frame_dt / sim.time_step() - 1e-9) << " substeps per frame, " << job.frame_count()
    << " frames\n";
  o << "  stages:";
  for (const std::string& s : sim.stage_names()) o << " " << s;
  o << "\n";
  return o.str();
}

RunStats simulate_job(const JobSpec& job, const SimulateOptions& opt) {
  const auto t0 = Clock::now();
  for (const auto& [path, problem] :
       {std::pair{opt.export_dir, output_dir_problem(opt.export_dir)},
        std::pair{opt.stats_path, output_file_problem(opt.stats_path)}})
    if (!problem.empty()) throw InputError("cannot write '" + path + "': " + problem);
  const std::optional<NanInjection> nan = nan_injection_from_env();
  const Scene scene = build_scene(job, /*render=*/false);
  Simulator sim(scene.sim);
  sim.set_abort_check(throw_if_interrupted);
  defer_interrupts();  // outputs from here on: stop between frames and say what stays
  const bool exporting = !opt.export_dir.empty();
  if (exporting) make_dir(opt.export_dir), begin_phyxel_export(opt.export_dir);
  if (!opt.stats_path.empty())
    make_parent_dirs(opt.stats_path), check_output_directory(opt.stats_path);
  Watchdog watchdog(sim);
  const int frames = job.frame_count();
  Progress progress("simulate", frames, !opt.quiet);
  double export_seconds = 0;
  int exported = 0;
  try {
    for (int k = 0; k < frames; ++k) {
      throw_if_interrupted();
      advance_to_frame(sim, k, job.render.fps, nan);
      const std::vector<Mat3> f = sim.deformation_gradients();
      watchdog.check(sim, k, f);
      if (exporting) {
        const auto te = Clock::now();
        write_phyxel_ply(phyxel_frame_path(opt.export_dir, k), sim.phyxels(), f);
        export_seconds += since(te);
        ++exported;
      }
      progress.update(k + 1, sim.time());
    }
  } catch (const Interrupted& e) {
    if (!exporting || exported == 0) throw;
    throw Interrupted(e.signal, std::to_string(exported) + " of " + std::to_string(frames) +
                                    " frames stay in '" + opt.export_dir + "' without " +
                                    phyxel_manifest_path(opt.export_dir) +
                                    ", which marks a complete export");
  }
  if (exporting)
    finish_phyxel_export(opt.export_dir, frames, job.render.fps, sim.phyxels().size(), job.path);
  progress.finish();
  RunStats s;
  fill_sim_stats(sim, scene, s);
  s.frames = frames;
  if (!opt.export_dir.empty()) s.stages["export"] = export_seconds;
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
  const std::optional<NanInjection> nan = nan_injection_from_env();
  split_threads(opt.sim_threads);
  // Until the first output is made a signal ends the process at once (util/interrupt.h): the
  // slow set-up (sampling, neighbourhoods, surfel weights) needs no polling.
  const Scene scene = build_scene(job);
  Simulator sim(scene.sim);
  sim.set_abort_check(throw_if_interrupted);
  FrameBuilder builder(sim, scene.surfels, scene.static_surfels, job.render, object_colors(job),
                       scene.multi_surface);
  Watchdog watchdog(sim);
  defer_interrupts();  // outputs from here on: every stage stops cleanly on a signal
  if (!video.empty()) make_parent_dirs(video);
  if (!png_dir.empty()) make_dir(png_dir);
  if (!opt.stats_path.empty())
    make_parent_dirs(opt.stats_path), check_output_directory(opt.stats_path);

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
  // with the default team (all cores, spinning against llvmpipe) whatever --threads says.
  const int sim_team = omp_get_max_threads();
  std::thread simulate([&] {
    omp_set_num_threads(sim_team);
    try {
      for (int k = 0; k < last; ++k) {
        throw_if_interrupted();
        const auto ts = Clock::now();
        advance_to_frame(sim, k, job.render.fps, nan);
        const std::vector<Mat3> f = sim.deformation_gradients();
        watchdog.check(sim, k, f);
        sim_busy += since(ts);
        if (k < first) continue;
        const auto tf = Clock::now();
        FramePacket packet{k, sim.time(), builder.build(sim, f)};
        surfel_busy += since(tf);
        if (!frames.push(std::move(packet))) return;
      }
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
    if (png_dir.empty() || done == 0) throw;
    throw Interrupted(e.signal, std::to_string(done) + " completed PNG frames stay in '" + png_dir +
                                    "'" + (video.empty() ? "" : "; no video was left"));
  }

  RunStats s;
  fill_sim_stats(sim, scene, s);
  s.frames = last - first;
  s.stages["surfels"] = surfel_busy;
  s.pipeline["simulate"] = sim_busy + surfel_busy;
  s.pipeline["render"] = render_busy;
  s.pipeline["encode"] = encode_busy;
  s.wall_seconds = since(t0);
  if (!opt.stats_path.empty()) write_stats(opt.stats_path, s);
  return s;
}

}  // namespace pba
