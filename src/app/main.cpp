// pba command line: thin; all logic lives in the library. Exit codes: 0 success, 2 bad input,
// 1 internal failure or instability, 128 + signal when interrupted.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <new>

#include "job/job_parser.h"
#include "pipeline/figure.h"
#include "pipeline/resource_estimate.h"
#include "pipeline/run_job.h"
#include "pipeline/stress.h"
#include "render/render_settings.h"
#include "render/splat_renderer.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "video/ffmpeg_log.h"
#include "video/image_compare.h"
#include "video/png_io.h"
#include "video/video_probe.h"

namespace {

// "A:B" -> [A, B); "A:" -> [A, end); "A" -> [A, A+1).
void parse_frame_range(const std::string& s, int* first, int* last) {
  const auto colon = s.find(':');
  try {
    if (colon == std::string::npos) {
      *first = std::stoi(s);
      *last = *first + 1;
    } else {
      *first = colon == 0 ? 0 : std::stoi(s.substr(0, colon));
      *last = colon + 1 == s.size() ? -1 : std::stoi(s.substr(colon + 1));
    }
  } catch (const std::exception&) {
    throw pba::InputError("--frames: expected A:B, got '" + s + "'");
  }
  if (*first < 0 || (*last >= 0 && *last <= *first))
    throw pba::InputError("--frames: expected 0 <= A < B, got '" + s + "'");
}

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

}  // namespace

int main(int argc, char** argv) {
  pba::install_interrupt_handlers();  // before anything slow: loading a job can take a while
  CLI::App app{"pba: point-based animation of elastic, plastic and melting objects"};
  app.require_subcommand(1);
  int threads = 0;
  bool quiet = false;
  std::string job_path, stats;

  auto* sim = app.add_subcommand("simulate", "Simulate a job; optionally export phyxel PLY frames");
  std::string export_dir;
  sim->add_option("job", job_path, "Job file (TOML)")->required();
  sim->add_option("--export", export_dir, "Write DIR/phyxels_NNNNN.ply for every frame");
  sim->add_option("--stats", stats, "Write run statistics as JSON");
  sim->add_option("--threads", threads, "OpenMP threads (0 = all cores)");
  sim->add_flag("--quiet", quiet, "No progress output");

  auto* render =
      app.add_subcommand("render", "Simulate and render a job to video and/or PNG frames");
  pba::RenderOptions ropt;
  std::string frames;
  render->add_option("job", job_path, "Job file (TOML)")->required();
  render->add_option("-o,--output", ropt.video, "Video file (overrides [output] video)");
  render->add_option("--frames", frames, "Render only frames A:B (half-open)");
  render->add_option("--png-dir", ropt.png_dir, "Also write PNG frames into DIR");
  render->add_option("--stats", stats, "Write run statistics as JSON");
  render->add_option("--threads", threads, "OpenMP threads for the simulator (0 = all cores)");
  render->add_flag("--quiet", quiet, "No progress output");

  auto* validate =
      app.add_subcommand("validate", "Check a job file and its meshes without running it");
  validate->add_option("job", job_path, "Job file (TOML)")->required();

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
  fig->add_option("job", job_path, "Job file (TOML)")->required();
  fig->add_option("--at", fig_at, "Simulated times in s, e.g. 0,1.0,2.0");
  fig->add_option("--frames", fig_frames, "Output frame numbers instead, e.g. 0,30,60");
  fig->add_option("-o,--output", fopt.output, "PNG file")->required();
  fig->add_option("--width", fopt.panel_width, "Width of each panel in px (keeps the aspect)");
  fig->add_option("--scale", fopt.scale, "Panel size relative to the job's width x height");
  fig->add_option("--background", fig_background, "job, white or transparent");
  fig->add_option("--gap", fopt.gap, "px between panels (default 2% of the panel width)");
  fig->add_flag("!--no-labels", fopt.labels, "No 't = ... s' caption under the panels");
  fig->add_option("--threads", threads, "OpenMP threads for the simulator (0 = all cores)");
  fig->add_flag("--quiet", quiet, "No progress output");

  auto* str = app.add_subcommand("stress", "Stability stress suite; exit 1 if any case explodes");
  pba::StressOptions sopt;
  str->add_flag("--quick", sopt.quick, "The short subset the test suite runs");
  str->add_option("-o,--output", sopt.output_dir, "Write stress.md and stress.csv into DIR");
  str->add_option("--threads", threads, "OpenMP threads (default 1: the bodies are small)");
  str->add_flag("--quiet", quiet, "No progress output");

  auto* inf = app.add_subcommand("info", "Print the GL renderer and the available encoders");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    pba::quiet_ffmpeg_log();
    if (threads < 0)
      throw pba::InputError("--threads: expected a count >= 0, got " + std::to_string(threads));
    if (threads > 0 && !*render && !*fig) omp_set_num_threads(threads);
    // The stress bodies are small: one thread beats two (barriers cost more than the work).
    if (threads == 0 && *str) omp_set_num_threads(1);
    if (*sim) {
      pba::SimulateOptions o{export_dir, stats, quiet};
      pba::simulate_job(pba::load_job(job_path), o);
    } else if (*render) {
      if (!frames.empty()) parse_frame_range(frames, &ropt.first_frame, &ropt.last_frame);
      ropt.stats_path = stats;
      ropt.sim_threads = threads;
      ropt.quiet = quiet;
      pba::render_job(pba::load_job(job_path), ropt);
    } else if (*fig) {
      if (!fig_at.empty()) fopt.times = pba::parse_time_list(fig_at, "--at");
      if (!fig_frames.empty()) fopt.frames = pba::parse_frame_list(fig_frames, "--frames");
      if (fig_background == "white")
        fopt.background = pba::FigureBackground::White;
      else if (fig_background == "transparent")
        fopt.background = pba::FigureBackground::Transparent;
      else if (fig_background != "job")
        throw pba::InputError("--background: expected job, white or transparent, got '" +
                              fig_background + "'");
      fopt.sim_threads = threads;
      fopt.quiet = quiet;
      pba::write_figure(pba::load_job(job_path), fopt);
    } else if (*str) {
      sopt.quiet = quiet;
      return pba::run_stress(sopt) == 0 ? 0 : 1;
    } else if (*validate) {
      std::cout << pba::describe_job(pba::load_job(job_path));
    } else if (*cmp) {
      return compare(img_a, img_b, diff_path, max_diff, min_psnr, threshold, max_fraction);
    } else if (*inf) {
      return info();
    }
    return 0;
  } catch (const pba::Interrupted& e) {
    std::cerr << "pba: interrupted; "
              << (e.left.empty() ? "no output was left under the requested names" : e.left) << "\n";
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
