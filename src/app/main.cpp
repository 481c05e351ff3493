// pba command line: thin; all logic lives in the library. Exit codes: 0 success, 2 bad input,
// 1 internal failure or instability, 128 + signal when interrupted.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli_support.h"
#include "app/thread_plan.h"
#include "job/job_parser.h"
#include "pipeline/figure.h"
#include "pipeline/frame_selection.h"
#include "pipeline/interrupt.h"
#include "pipeline/resource_estimate.h"
#include "pipeline/run_job.h"
#include "pipeline/stress.h"
#include "render/render_settings.h"
#include "render/splat_renderer.h"
#include "util/error.h"
#include "util/version.h"
#include "video/ffmpeg_log.h"
#include "video/image_compare.h"
#include "video/png_io.h"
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
                  "Change a job key: --set render.width=640 (repeatable; checked like the file)");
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pba: point-based animation of elastic, plastic and melting objects"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pba ") + pba::pba_version());
  JobOptions jo;
  std::string stats;

  auto* sim = app.add_subcommand("simulate", "Simulate a job; optionally export phyxel PLY frames");
  std::string export_dir;
  add_job_options(sim, jo, "OpenMP threads (0 = all cores)");
  bool export_surfels = false;
  sim->add_option("--export", export_dir,
                  "Write DIR/phyxels_NNNNN.ply for every frame, and phyxels.ply.series");
  sim->add_flag("--surfels", export_surfels,
                "With --export: also DIR/surfels_NNNNN.ply (the surface) and surfels.ply.series");
  sim->add_option("--stats", stats, "Write run statistics as JSON");
  std::string cache_dir, from_cache;
  sim->add_option("--cache", cache_dir, "Keep every frame for render --from-cache in DIR");

  auto* render =
      app.add_subcommand("render", "Simulate and render a job to video and/or PNG frames");
  pba::RenderOptions ropt;
  std::string frames, video, png_dir;
  add_job_options(render, jo, "OpenMP threads for the simulator (0 = automatic)");
  render->add_option("-o,--output", video, "Video file (replaces the job's [output])");
  render->add_option("--frames", frames, "Render only these frames: N, A:B (A to B-1), A: or :B");
  render->add_option("--png-dir", png_dir, "PNG frames into DIR (replaces the job's [output])");
  render->add_option("--stats", stats, "Write run statistics as JSON");
  render->add_option("--cache", cache_dir, "Also keep the rendered frames as a cache in DIR");
  render->add_option("--from-cache", from_cache,
                     "Render from the cache in DIR instead of simulating (same physics)");

  auto* validate =
      app.add_subcommand("validate", "Check a job file and its meshes without running it");
  add_job_options(validate, jo, "OpenMP threads for sampling (0 = all cores)");

  auto* cmp = app.add_subcommand("compare", "Compare two PNG images (golden-image tests)");
  std::string img_a, img_b, diff_path;
  int max_diff = 16, threshold = 2;  // defaults: the golden-image tolerance (docs/testing.md)
  double min_psnr = 40, max_fraction = 0.001;
  cmp->add_option("a", img_a, "First image")->required();
  cmp->add_option("b", img_b, "Second image")->required();
  cmp->add_option("--diff", diff_path, "Write a diff image");
  cmp->add_option("--max-diff", max_diff, "Largest allowed channel difference (0-255)");
  cmp->add_option("--min-psnr", min_psnr, "Smallest allowed PSNR in dB");
  cmp->add_option("--threshold", threshold, "Channel difference that counts a pixel as differing");
  cmp->add_option("--max-fraction", max_fraction, "Largest allowed fraction of differing pixels");

  auto* fig = app.add_subcommand("figure", "Render a filmstrip of chosen times for print (PNG)");
  pba::FigureOptions fopt;
  std::string fig_at, fig_frames, fig_background = "job";
  add_job_options(fig, jo, "OpenMP threads for the simulator (0 = all cores)");
  fig->add_option("--at", fig_at, "Simulated times in s, e.g. 0,1.0,2.0");
  fig->add_option("--frames", fig_frames,
                  "Frames instead: a list of N, A:B, A: or :B, e.g. 0,30,60");
  fig->add_option("-o,--output", fopt.output, "PNG file")->required();
  fig->add_option("--width", fopt.panel_width, "Width of each panel in px (keeps the aspect)");
  fig->add_option("--scale", fopt.scale, "Panel size relative to the job's width x height");
  fig->add_option("--background", fig_background, "job, white or transparent");
  fig->add_option("--gap", fopt.gap, "px between panels (default 2% of the panel width)");
  fig->add_flag("!--no-labels", fopt.labels, "No 't = ... s' caption under the panels");
  fig->add_option("--from-cache", fopt.from_cache, "Panels from the cache in DIR (no simulation)");

  auto* str = app.add_subcommand("stress", "Stability stress suite; exit 1 if any case explodes");
  pba::StressOptions sopt;
  str->add_flag("--quick", sopt.quick, "The short subset the test suite runs");
  str->add_option("-o,--output", sopt.output_dir, "Write stress.md and stress.csv into DIR");
  str->add_option("--threads", jo.threads, "OpenMP threads (default 1: the bodies are small)");
  str->add_flag("--quiet", jo.quiet, "No progress output");

  auto* inf = app.add_subcommand("info", "Print the GL renderer and the available encoders");

  // A word that names no subcommand gets pba's own message (CLI11 would say "A subcommand is
  // required"); options of the wrong kind get the pba: prefix like every other error.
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

  const auto t0 = std::chrono::steady_clock::now();
  const auto started = std::filesystem::file_time_type::clock::now();
  std::vector<std::string> kept_dirs;  // where an interrupted run may leave finished files
  try {
    pba::quiet_ffmpeg_log();
    pba::install_interrupt_handlers();
    const int threads = pba::parse_count(jo.threads, "--threads");
    const pba::ThreadUse use =
        *render ? (from_cache.empty() ? pba::ThreadUse::SimAndRender : pba::ThreadUse::RenderOnly)
        : *fig  ? pba::ThreadUse::RenderOnly
        : *str  ? pba::ThreadUse::SmallBodies
                : pba::ThreadUse::Simulate;
    const pba::ThreadPlan plan =
        pba::plan_threads(threads, use, omp_get_num_procs(), std::getenv("LP_NUM_THREADS"));
    pba::apply_thread_plan(plan);
    const auto summary = [&](const std::string& what, const std::vector<std::string>& outputs) {
      if (jo.quiet) return;
      std::fprintf(stderr, "pba: %s in %.1f s: %s\n", what.c_str(), seconds_since(t0),
                   outputs_text(outputs).c_str());
    };
    if (*sim) {
      const pba::JobSpec job = pba::load_job(jo.job, overrides(jo, "", ""));
      if (jo.no_clobber)
        pba::check_no_clobber({stats}, {{export_dir, "phyxels_"},
                                        {export_dir, export_surfels ? "surfels_" : "phyxels_"},
                                        {cache_dir, "frame_"}});
      kept_dirs = {export_dir};
      pba::SimulateOptions o{export_dir, stats, jo.quiet, cache_dir, export_surfels};
      if (export_surfels && export_dir.empty())
        throw pba::InputError("--surfels: needs --export DIR (where the PLY files go)");
      const pba::RunStats s = pba::simulate_job(job, o);
      summary(
          "simulated " + std::to_string(s.frames) + " frames of " + std::to_string(s.phyxels) +
              " phyxels",
          {export_dir.empty() ? "" : export_dir + "/ (PLY)",
           cache_dir.empty() ? ""
                             : cache_dir + "/ (cache, " + pba::format_bytes(s.cache_bytes) + ")",
           stats});
    } else if (*render) {
      const pba::JobSpec job = pba::load_job(jo.job, overrides(jo, video, png_dir));
      if (!frames.empty()) {
        const std::vector<int> f = pba::parse_frame_selection(frames, job.frame_count(), true);
        ropt.first_frame = f.front();
        ropt.last_frame = f.back() + 1;
      }
      if (jo.no_clobber)
        pba::check_no_clobber({job.output.video, stats},
                              {{job.output.frames, "frame_"}, {cache_dir, "frame_"}});
      kept_dirs = {job.output.frames};
      ropt.cache_dir = cache_dir;
      ropt.from_cache = from_cache;
      ropt.stats_path = stats;
      ropt.sim_threads = plan.sim;
      ropt.quiet = jo.quiet;
      const pba::RunStats s = pba::render_job(job, ropt);
      summary("rendered " + std::to_string(s.frames) + " frames",
              {job.output.video, job.output.frames.empty() ? "" : job.output.frames + "/ (PNG)",
               cache_dir.empty() ? "" : cache_dir + "/ (cache)", stats});
    } else if (*fig) {
      const pba::JobSpec job = pba::load_job(jo.job, overrides(jo, "", ""));
      if (!fig_at.empty()) fopt.times = pba::parse_time_list(fig_at, "--at");
      if (!fig_frames.empty())
        fopt.frames = pba::parse_frame_selection(fig_frames, job.frame_count(), false);
      if (fig_background == "white")
        fopt.background = pba::FigureBackground::White;
      else if (fig_background == "transparent")
        fopt.background = pba::FigureBackground::Transparent;
      else if (fig_background != "job")
        throw pba::InputError("--background: expected job, white or transparent, got '" +
                              fig_background + "'");
      fopt.quiet = jo.quiet;
      if (jo.no_clobber) pba::check_no_clobber({fopt.output}, {});
      pba::write_figure(job, fopt);
      const std::size_t n = fopt.times.size() + fopt.frames.size();
      summary("figure of " + std::to_string(n) + (n == 1 ? " panel" : " panels"), {fopt.output});
    } else if (*str) {
      sopt.quiet = jo.quiet;
      return pba::run_stress(sopt) == 0 ? 0 : 1;
    } else if (*validate) {
      std::cout << pba::describe_job(pba::load_job(jo.job, overrides(jo, "", "")));
    } else if (*cmp) {
      return compare(img_a, img_b, diff_path, max_diff, min_psnr, threshold, max_fraction);
    } else if (*inf) {
      return info();
    }
    return 0;
  } catch (const pba::Interrupted& e) {
    const std::vector<std::string> left = pba::files_left(kept_dirs, started);
    if (left.empty()) {
      std::cerr << "pba: interrupted; no output was left under the requested names\n";
    } else {
      std::cerr << "pba: interrupted; unfinished outputs were removed; finished files remain in\n";
      for (const std::string& l : left) std::cerr << "  " << l << "\n";
    }
    return 128 + e.signal;
  } catch (const pba::InputError& e) {
    std::cerr << "pba: error: " << e.what() << "\n";
    return 2;
  } catch (const pba::SimulationError& e) {
    std::cerr << "pba: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "pba: internal error: " << e.what() << "\n";
    return 1;
  }
}
