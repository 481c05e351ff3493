// pba-core: every command of pba (the launcher src/launcher/launcher.c runs simulate and
// validate with pba-sim, src/app/sim_main.cpp, instead). Thin; all logic lives in the library,
// main's frame and pba's exit codes in app/cli_main.h.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/cli_main.h"
#include "app/cli_support.h"
#include "app/command.h"
#include "app/job_commands.h"
#include "app/pieces.h"
#include "app/sweep.h"
#include "app/sweep_collect.h"
#include "app/thread_plan.h"
#include "job/job_parser.h"
#include "pipeline/figure.h"
#include "pipeline/frame_selection.h"
#include "pipeline/run_job.h"
#include "render/render_settings.h"
#include "render/splat_renderer.h"
#include "tools/fault_injection.h"
#include "tools/stress_suite.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "video/ffmpeg_log.h"
#include "video/image_compare.h"
#include "video/png_io.h"
#include "video/video_concat.h"
#include "video/video_probe.h"

namespace {

using pba::Command;
using pba::Summary;

int compare(const std::string& a, const std::string& b, const std::string& diff_path, int max_diff,
            double min_psnr, int threshold, double max_fraction) {
  const pba::ImageDiff d = pba::compare_images(pba::read_png(a), pba::read_png(b), threshold);
  std::printf("max_abs_diff %d\npsnr_db %.3f\nfraction_over_%d %.6f\n", d.max_abs_diff, d.psnr_db,
              threshold, d.fraction_over);
  if (!diff_path.empty()) pba::write_png(diff_path, d.diff);
  const bool ok =
      d.max_abs_diff <= max_diff && d.psnr_db >= min_psnr && d.fraction_over <= max_fraction;
  std::printf("%s\n", ok ? "within tolerance" : "OUTSIDE tolerance");
  return ok ? 0 : 1;
}

int info() {
  pba::RenderSettings rs;
  rs.width = rs.height = 16;
  pba::SplatRenderer renderer(rs);
  std::printf("renderer: %s\n", renderer.gl_description().c_str());
  std::printf("encoders:");
  for (const std::string& e : pba::available_encoders()) std::printf(" %s", e.c_str());
  std::printf("\nthreads: %d (OpenMP)\n", omp_get_max_threads());
  // The launcher sets OMP_WAIT_POLICY=passive on a busy machine (src/launcher/launcher.c).
  const char* wait = std::getenv("OMP_WAIT_POLICY");
  std::printf("OpenMP wait policy: %s\n",
              wait != nullptr ? wait : "libgomp's default (spin, then sleep)");
  return 0;
}

void define_sweep_cli(CLI::App& app, Command& c) {
  auto* sw = c.sweep = app.add_subcommand(
      "sweep", "Simulate a job once per combination of --vary values; one CSV of the results");
  add_job_options(sw, c.jo, "OpenMP threads of each variant (0 = the cores split by --jobs)");
  sw->add_option("--vary", c.varies, "key.path=v1,v2,... (repeatable: every combination)")
      ->required();
  sw->add_option("-o,--output", c.sweep_dir, "Folder of the variants and results.csv")->required();
  sw->add_option("--jobs", c.jobs, "Variants run at once here (0 = one per core)");
  sw->add_flag("--slurm", c.slurm, "Submit a Slurm job array instead (sbatch), and a collect job");
  sw->add_option("--cpus", c.cpus, "With --slurm: CPUs per task (0 = from pba's estimate)");
  auto* st = c.sweep_task = app.add_subcommand(
      "sweep-task", "Run variant INDEX of a prepared sweep (a Slurm array task)");
  st->add_option("dir", c.sweep_dir, "The sweep's folder")->required();
  st->add_option("index", c.task_index, "The variant's index in DIR/manifest.tsv")->required();
  st->add_option("--threads", c.jo.threads, "OpenMP threads (0 = all cores)");
  auto* sc = c.sweep_collect = app.add_subcommand(
      "sweep-collect", "Write DIR/results.csv from a sweep's variants (the Slurm collect job)");
  sc->add_option("dir", c.sweep_dir, "The sweep's folder")->required();

  auto* cat = c.concat = app.add_subcommand(
      "concat", "Join videos rendered in pieces (--from-cache --frames A:B) into one");
  cat->add_option("pieces", c.concat_inputs, "The pieces, in order (FFV1 .mkv)")->required();
  cat->add_option("-o,--output", c.copt.output, "The video: .mp4 (H.264) or .mkv (FFV1)")
      ->required();
  cat->add_option("--crf", c.copt.crf, "H.264 quality, as [output] crf (default 18)");
  cat->add_option("--preset", c.copt.preset, "x264 preset, as [output] preset (default medium)");
  cat->add_flag("--quiet", c.jo.quiet, "No closing summary");
  cat->add_flag("-n,--no-clobber", c.jo.no_clobber, "Refuse to overwrite the output");

  auto* pc = c.pieces = app.add_subcommand(
      "render-pieces", "Render a clip from its cache in pieces, then join them (here or on Slurm)");
  pc->add_option("job", c.popt.job, "Job file (TOML)")->required();
  pc->add_option("--set", c.popt.sets, "Change a job key (repeatable; passed to every step)");
  pc->add_option("--cache", c.popt.cache, "The simulation cache (simulated first when missing)")
      ->required();
  pc->add_option("--pieces", c.popt.pieces, "Number of pieces (frame ranges)");
  pc->add_option("-o,--output", c.popt.output, "The joined video (.mp4 or .mkv)")->required();
  pc->add_option("--work", c.popt.work, "Folder of the pieces (default OUTPUT.pieces)");
  pc->add_option("--jobs", c.jobs, "Pieces rendered at once here (0 = one per core)");
  pc->add_flag("--slurm", c.popt.slurm, "Submit Slurm jobs: simulation, piece array, concat");
  pc->add_option("--cpus", c.cpus, "With --slurm: CPUs per piece (0 = 2)");
  pc->add_flag("--quiet", c.popt.quiet, "No closing summary");
}

int run_sweep_command(Command& c, int threads) {
  if (*c.sweep_task)
    return pba::run_sweep_task(c.sweep_dir, c.task_index,
                               threads > 0 ? threads : omp_get_num_procs());
  if (*c.sweep_collect) return pba::report_sweep(c.sweep_dir, false);
  if (c.jo.no_clobber)  // a sweep folder is otherwise resumed
    pba::check_no_clobber({c.sweep_dir + "/manifest.tsv", c.sweep_dir + "/results.csv"}, {});
  pba::SweepOptions o;
  o.job = c.jo.job;
  o.sets = overrides(c.jo, "", "");
  for (const std::string& v : c.varies) o.varies.push_back(pba::parse_vary(v));
  o.dir = c.sweep_dir;
  o.jobs = pba::parse_count(c.jobs, "--jobs");
  o.threads = threads;
  o.cpus = pba::parse_count(c.cpus, "--cpus");
  o.slurm = c.slurm;
  o.quiet = c.jo.quiet;
  return pba::run_sweep(o);
}

void define_cli(CLI::App& app, Command& c) {
  define_simulate_cli(app, c);

  auto* render = c.render =
      app.add_subcommand("render", "Simulate and render a job to video and/or PNG frames");
  add_job_options(render, c.jo, "OpenMP threads for the simulator (0 = automatic)");
  render->add_option("-o,--output", c.video, "Video file (replaces the job's [output])");
  render->add_option("--frames", c.frames, "Render only these frames: N, A:B (A to B-1), A: or :B");
  render->add_option("--png-dir", c.png_dir, "PNG frames into DIR (replaces the job's [output])");
  render->add_option("--stats", c.stats, "Write run statistics as JSON");
  render->add_option("--cache", c.cache_dir, "Also keep the rendered frames as a cache in DIR");
  render->add_option("--from-cache", c.from_cache,
                     "Render from the cache in DIR instead of simulating (same physics)");
  add_resume_options(render, c);

  define_validate_cli(app, c);

  auto* cmp = c.cmp = app.add_subcommand("compare", "Compare two PNG images (golden-image tests)");
  cmp->add_option("a", c.img_a, "First image")->required();
  cmp->add_option("b", c.img_b, "Second image")->required();
  cmp->add_option("--diff", c.diff_path, "Write a diff image");
  cmp->add_option("--max-diff", c.max_diff, "Largest allowed channel difference (0-255)");
  cmp->add_option("--min-psnr", c.min_psnr, "Smallest allowed PSNR in dB");
  cmp->add_option("--threshold", c.threshold,
                  "Channel difference that counts a pixel as differing");
  cmp->add_option("--max-fraction", c.max_fraction, "Largest allowed fraction of differing pixels");

  auto* fig = c.fig = app.add_subcommand(
      "figure", "Render a filmstrip of chosen times for print (PNG, SVG or PDF)");
  add_job_options(fig, c.jo,
                  "OpenMP threads for the simulator (0 = OMP_NUM_THREADS, or all cores)");
  fig->add_option("--at", c.fig_at, "Simulated times in s, e.g. 0,1.0,2.0");
  fig->add_option("--frames", c.fig_frames,
                  "Frames instead: a list of N, A:B, A: or :B, e.g. 0,30,60");
  fig->add_option("-o,--output", c.fopt.output, "Output file: .png, .svg or .pdf")->required();
  fig->add_option("--width", c.fopt.panel_width, "Width of each panel in px (keeps the aspect)");
  fig->add_option("--scale", c.fopt.scale, "Panel size relative to the job's width x height");
  fig->add_option("--background", c.fig_background, "job, white or transparent");
  fig->add_option("--gap", c.fopt.gap, "px between panels (default 2% of the panel width)");
  fig->add_option("--dpi", c.fopt.dpi,
                  "Print resolution written into the PNG (SVG, PDF: px * 72/dpi pt); captions are "
                  "then 9 pt at it");
  fig->add_flag("!--no-labels", c.fopt.labels, "No 't = ... s' caption under the panels");
  fig->add_option("--from-cache", c.fopt.from_cache,
                  "Panels from the cache in DIR (no simulation)");

  auto* str = c.str =
      app.add_subcommand("stress", "Stability stress suite; exit 1 if any case explodes");
  str->add_flag("--quick", c.sopt.quick, "The short subset the test suite runs");
  str->add_option("-o,--output", c.sopt.output_dir, "Write stress.md and stress.csv into DIR");
  str->add_option("--group", c.sopt.group,
                  "Only this group of cases (e.g. drop), no step searches");
  str->add_option("--case", c.sopt.name, "Only cases whose name contains TEXT, no step searches");
  str->add_option_function<std::string>(
         "--model",
         [&c](const std::string& v) {
           c.sopt.model = v == "stvk" ? pba::ElasticModel::StVK : pba::ElasticModel::NeoHookean;
         },
         "Every case with this material model (stvk, neo_hookean; default each case's own)")
      ->check(CLI::IsMember({"stvk", "neo_hookean"}));
  str->add_option_function<double>(
         "--damping", [&c](double v) { c.sopt.damping = v; },
         "Every case with this material damping in s (default each case's own)")
      ->check(CLI::NonNegativeNumber);
  str->add_option_function<double>(
         "--hourglass", [&c](double v) { c.sopt.hourglass = v; },
         "Every case with this material hourglass strength (default each case's own)")
      ->check(CLI::NonNegativeNumber);
  str->add_option("--threads", c.jo.threads, "OpenMP threads (default 1: the bodies are small)");
  str->add_flag("--quiet", c.jo.quiet, "No progress output");

  c.inf = app.add_subcommand("info", "Print the GL renderer and the available encoders");
  define_sweep_cli(app, c);
}

void run_render(Command& c, const pba::ThreadPlan& plan, const Summary& summary) {
  const pba::JobSpec job = pba::load_job(c.jo.job, overrides(c.jo, c.video, c.png_dir));
  pba::RenderOptions& o = c.ropt;
  o.before_frame = pba::nan_injection_hook();
  if (!c.cache_dir.empty() && !c.from_cache.empty())
    throw pba::InputError("--cache and --from-cache: give one (a render from a cache writes none)");
  if (!c.frames.empty()) {
    const std::vector<int> f = pba::parse_frame_selection(c.frames, job.frame_count(), true);
    o.first_frame = f.front();
    o.last_frame = f.back() + 1;
  }
  if (c.jo.no_clobber)
    pba::check_no_clobber({job.output.video, c.stats},
                          {{job.output.frames, "frame_"}, {c.resume ? "" : c.cache_dir, "frame_"}});
  c.kept_dirs = {job.output.frames, c.cache_dir};
  o.cache_dir = c.cache_dir;
  o.from_cache = c.from_cache;
  o.checkpoint_every = c.checkpoint_every;
  o.resume = c.resume;
  o.stats_path = c.stats;
  o.sim_threads = plan.sim;
  o.quiet = c.jo.quiet;
  const pba::RunStats s = pba::render_job(job, o);
  summary("rendered " + std::to_string(s.frames) + " frames",
          {job.output.video, job.output.frames.empty() ? "" : job.output.frames + "/ (PNG)",
           c.cache_dir.empty() ? "" : c.cache_dir + "/ (cache)", c.stats});
}

void run_figure(Command& c, const Summary& summary) {
  const pba::JobSpec job = pba::load_job(c.jo.job, overrides(c.jo, "", ""));
  pba::FigureOptions& o = c.fopt;
  if (!c.fig_at.empty()) o.times = pba::parse_time_list(c.fig_at, "--at");
  if (!c.fig_frames.empty())
    o.frames = pba::parse_frame_selection(c.fig_frames, job.frame_count(), false);
  if (c.fig_background == "white")
    o.background = pba::FigureBackground::White;
  else if (c.fig_background == "transparent")
    o.background = pba::FigureBackground::Transparent;
  else if (c.fig_background != "job")
    throw pba::InputError("--background: expected job, white or transparent, got '" +
                          c.fig_background + "'");
  o.quiet = c.jo.quiet;
  if (c.jo.no_clobber) pba::check_no_clobber({o.output}, {});
  pba::write_figure(job, o);
  const std::size_t n = o.times.size() + o.frames.size();
  summary("figure of " + std::to_string(n) + (n == 1 ? " panel" : " panels"), {o.output});
}

// Runs the parsed command; pba's exceptions propagate to main.
int run(Command& c) {
  pba::quiet_ffmpeg_log();
  const pba::ThreadUse use =
      *c.render ? (c.from_cache.empty() ? pba::ThreadUse::SimAndRender : pba::ThreadUse::RenderOnly)
      : *c.fig  ? pba::ThreadUse::RenderOnly
      : *c.str  ? pba::ThreadUse::SmallBodies
                : pba::ThreadUse::Simulate;
  const pba::ThreadPlan plan = pba::apply_threads(c.jo.threads, use);
  const Summary summary(c.jo.quiet);
  if (*c.sweep || *c.sweep_task || *c.sweep_collect)
    return run_sweep_command(c, pba::parse_count(c.jo.threads, "--threads"));
  if (*c.pieces) {
    c.popt.jobs = pba::parse_count(c.jobs, "--jobs");
    c.popt.cpus = pba::parse_count(c.cpus, "--cpus");
    return pba::run_pieces(c.popt);
  }
  if (*c.concat) {
    if (c.jo.no_clobber) pba::check_no_clobber({c.copt.output}, {});
    pba::defer_interrupts();
    const int n = pba::concat_videos(c.concat_inputs, c.copt);
    summary("joined " + std::to_string(c.concat_inputs.size()) + " pieces, " + std::to_string(n) +
                " frames",
            {c.copt.output});
    return 0;
  }
  if (*c.sim) run_simulate(c, summary);
  if (*c.render) run_render(c, plan, summary);
  if (*c.fig) run_figure(c, summary);
  if (*c.validate) run_validate(c);
  if (*c.str) {
    c.sopt.quiet = c.jo.quiet;
    return pba::run_stress(c.sopt) == 0 ? 0 : 1;
  }
  if (*c.cmp)
    return compare(c.img_a, c.img_b, c.diff_path, c.max_diff, c.min_psnr, c.threshold,
                   c.max_fraction);
  if (*c.inf) return info();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pba::cli_main(argc, argv, define_cli, run);
}
