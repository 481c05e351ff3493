// pba command line: thin; all logic lives in the library. Exit codes: 0
// success, 2 bad input, 1 internal failure or instability, 128 + signal when
// interrupted.
#include <omp.h>

#include <malloc.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>

#include "app/cli_support.h"
#include "app/pieces.h"
#include "app/sweep.h"
#include "app/sweep_collect.h"
#include "app/thread_plan.h"
#include "job/job_parser.h"
#include "pipeline/figure.h"
#include "pipeline/frame_selection.h"
#include "pipeline/resource_estimate.h"
#include "pipeline/run_job.h"
#include "render/render_settings.h"
#include "render/splat_renderer.h"
#include "tools/fault_injection.h"
#include "tools/stress_suite.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "util/version.h"
#include "video/ffmpeg_log.h"
#include "video/image_compare.h"
#include "video/png_io.h"
#include "video/video_concat.h"
#include "video/video_probe.h"

namespace {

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
  return 0;
}

// Options every job subcommand shares: --set, --threads, --quiet, -n.
struct JobOptions {
  std::string job;
  std::vector<std::string> sets;
  std::string threads = "0";
  bool quiet = false, no_clobber = false;
};

void add_job_options(CLI::App* sub, JobOptions& o, const std::string& threads_help) {
  sub->add_option("job", o.job, "Job file (TOML)")->required();
  sub->add_option("--set", o.sets,
                  "Change a job key: --set render.width=640 (repeatable; "
                  "checked like the file)");
  sub->add_option("--threads", o.threads, threads_help);
  sub->add_flag("--quiet", o.quiet, "No progress output and no closing summary");
  sub->add_flag("-n,--no-clobber", o.no_clobber, "Refuse to overwrite any existing output");
}

std::vector<pba::Override> overrides(const JobOptions& o, const std::string& video,
                                     const std::string& png_dir) {
  std::vector<pba::Override> v;
  for (const std::string& s : o.sets) v.push_back(pba::parse_set_option(s));
  // -o and --png-dir name the outputs: the job's other output is not written.
  if (!video.empty() || !png_dir.empty()) {
    const auto set = [&](const std::string& key, const std::string& value, const char* option) {
      pba::Override x{key, value, std::string(option) + " " + value};
      x.erase = value.empty();
      v.push_back(x);
    };
    set("output.video", video, "-o");
    set("output.frames", png_dir, "--png-dir");
  }
  return v;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string outputs_text(const std::vector<std::string>& outputs) {
  std::string s;
  for (const std::string& o : outputs)
    if (!o.empty()) s += (s.empty() ? "" : ", ") + o;
  return s.empty() ? "nothing written" : s;
}

// Everything the command line can say, filled by define_cli.
struct Command {
  CLI::App *sim = nullptr, *render = nullptr, *validate = nullptr, *cmp = nullptr, *fig = nullptr,
           *str = nullptr, *inf = nullptr, *sweep = nullptr, *sweep_task = nullptr,
           *sweep_collect = nullptr, *concat = nullptr, *pieces = nullptr;
  JobOptions jo;
  std::string stats, export_dir, cache_dir, from_cache;
  bool export_surfels = false;
  bool resume = false;  // simulate, render: --resume, --checkpoint-every
  int checkpoint_every = pba::kDefaultCheckpointEvery;
  std::string frames, video, png_dir;  // render
  pba::RenderOptions ropt;
  std::string img_a, img_b, diff_path;  // compare
  int max_diff = 16,
      threshold = 2;  // defaults: the golden-image tolerance (docs/testing.md)
  double min_psnr = 40, max_fraction = 0.001;
  pba::FigureOptions fopt;
  std::string fig_at, fig_frames, fig_background = "job";
  pba::StressOptions sopt;
  std::vector<std::string> varies;  // sweep
  std::string sweep_dir, jobs = "0", cpus = "0";
  bool slurm = false;
  int task_index = 0;
  std::vector<std::string> concat_inputs;  // concat
  pba::ConcatSettings copt;
  pba::PiecesOptions popt;             // render-pieces
  std::vector<std::string> kept_dirs;  // where an interrupted run may leave finished files
};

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

void add_resume_options(CLI::App* sub, Command& c) {
  sub->add_flag("--resume", c.resume,
                "Continue the interrupted run whose --cache DIR holds a checkpoint");
  sub->add_option("--checkpoint-every", c.checkpoint_every,
                  "With --cache: checkpoint every N frames (0 = only when interrupted; default " +
                      std::to_string(pba::kDefaultCheckpointEvery) + ")")
      ->check(CLI::Range(0, 1000000));
}

void define_cli(CLI::App& app, Command& c) {
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pba ") + pba::pba_version());

  auto* sim = c.sim =
      app.add_subcommand("simulate", "Simulate a job; optionally export phyxel PLY frames");
  add_job_options(sim, c.jo, "OpenMP threads (0 = all cores)");
  sim->add_option("--export", c.export_dir,
                  "Write DIR/phyxels_NNNNN.ply for every frame, and phyxels.ply.series");
  sim->add_flag("--surfels", c.export_surfels,
                "With --export: also DIR/surfels_NNNNN.ply (the surface) and "
                "surfels.ply.series");
  sim->add_option("--stats", c.stats, "Write run statistics as JSON");
  sim->add_option("--cache", c.cache_dir, "Keep every frame for render --from-cache in DIR");
  add_resume_options(sim, c);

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

  c.validate = app.add_subcommand("validate", "Check a job file and its meshes without running it");
  add_job_options(c.validate, c.jo, "OpenMP threads for sampling (0 = all cores)");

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
  add_job_options(fig, c.jo, "OpenMP threads for the simulator (0 = all cores)");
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

// The closing line: what was done, in how long, and where it went (stderr, even
// without a terminal; --quiet turns it off).
class Summary {
 public:
  explicit Summary(bool quiet) : quiet_(quiet), t0_(std::chrono::steady_clock::now()) {}
  void operator()(const std::string& what, const std::vector<std::string>& outputs) const {
    if (quiet_) return;
    std::fprintf(stderr, "pba: %s in %.1f s: %s\n", what.c_str(), seconds_since(t0_),
                 outputs_text(outputs).c_str());
  }

 private:
  bool quiet_;
  std::chrono::steady_clock::time_point t0_;
};

void run_simulate(Command& c, const Summary& summary) {
  const pba::JobSpec job = pba::load_job(c.jo.job, overrides(c.jo, "", ""));
  if (c.export_surfels && c.export_dir.empty())
    throw pba::InputError("--surfels: needs --export DIR (where the PLY files go)");
  if (c.jo.no_clobber)
    pba::check_no_clobber({c.stats}, {{c.export_dir, "phyxels_"},
                                      {c.export_dir, c.export_surfels ? "surfels_" : "phyxels_"},
                                      {c.resume ? "" : c.cache_dir, "frame_"}});
  c.kept_dirs = {c.export_dir, c.cache_dir};
  const pba::SimulateOptions o{c.export_dir,     c.stats,
                               c.jo.quiet,       c.cache_dir,
                               c.export_surfels, c.checkpoint_every,
                               c.resume,         pba::nan_injection_hook()};
  const pba::RunStats s = pba::simulate_job(job, o);
  summary(
      "simulated " + std::to_string(s.frames) + " frames of " + std::to_string(s.phyxels) +
          " phyxels",
      {c.export_dir.empty() ? "" : c.export_dir + "/ (PLY)",
       c.cache_dir.empty() ? ""
                           : c.cache_dir + "/ (cache, " + pba::format_bytes(s.cache_bytes) + ")",
       c.stats});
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
  const int threads = pba::parse_count(c.jo.threads, "--threads");
  const pba::ThreadUse use =
      *c.render ? (c.from_cache.empty() ? pba::ThreadUse::SimAndRender : pba::ThreadUse::RenderOnly)
      : *c.fig  ? pba::ThreadUse::RenderOnly
      : *c.str  ? pba::ThreadUse::SmallBodies
                : pba::ThreadUse::Simulate;
  const pba::ThreadPlan plan =
      pba::plan_threads(threads, use, omp_get_num_procs(), std::getenv("LP_NUM_THREADS"));
  pba::apply_thread_plan(plan);
  const Summary summary(c.jo.quiet);
  if (*c.sweep || *c.sweep_task || *c.sweep_collect) return run_sweep_command(c, threads);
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
  if (*c.validate) std::cout << pba::describe_job(pba::load_job(c.jo.job, overrides(c.jo, "", "")));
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
  // Arrays over 1 MiB get their own mapping, given back when freed: glibc's default threshold
  // grows with the arrays freed, and the set-up's freed search rows then stay resident under
  // the simulator's arrays (1M phyxels: 32 MB of the peak, docs/performance.md).
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  pba::install_interrupt_handlers();  // before anything slow: loading a job can take a while
  CLI::App app{"pba: point-based animation of elastic, plastic and melting objects"};
  Command c;
  define_cli(app, c);

  // A word that names no subcommand gets pba's own message (CLI11 would say "A
  // subcommand is required"); options of the wrong kind get the pba: prefix
  // like every other error.
  std::vector<std::string> names;
  for (const CLI::App* s : app.get_subcommands({})) names.push_back(s->get_name());
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(names.begin(), names.end(), argv[1]) == names.end()) {
    std::cerr << "pba: error: " << pba::unknown_subcommand_message(argv[1], names) << "\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "pba: error: " << e.what() << " (pba --help lists the options)\n";
    return 2;
  }

  const auto started = std::filesystem::file_time_type::clock::now();
  try {
    return run(c);
  } catch (const pba::Interrupted& e) {
    const std::vector<std::string> left = pba::files_left(c.kept_dirs, started);
    const std::string said = "pba: interrupted" + (e.at.empty() ? "" : " " + e.at) + "; ";
    if (!e.left.empty()) std::cerr << said << e.left << "\n";
    if (left.empty()) {
      if (e.left.empty()) std::cerr << said << "no output was left under the requested names\n";
    } else {
      std::cerr << (e.left.empty() ? said : "pba: ")
                << "unfinished outputs were removed; finished files remain in\n";
      for (const std::string& l : left) std::cerr << "  " << l << "\n";
    }
    return 128 + e.signal;
  } catch (const pba::InputError& e) {
    std::cerr << "pba: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    const std::string note = pba::memory_estimate_note();
    std::cerr << "pba: internal error: out of memory" << (note.empty() ? "" : ": " + note)
              << "; use a larger phyxel_spacing or surfel_spacing, or a smaller frame\n";
    return 1;
  } catch (const pba::SimulationError& e) {
    std::cerr << "pba: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "pba: internal error: " << e.what() << "\n";
    return 1;
  }
}
