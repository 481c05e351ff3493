#include "app/job_commands.h"

#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/cli_support.h"
#include "job/job_parser.h"
#include "pipeline/resource_estimate.h"
#include "tools/fault_injection.h"
#include "util/error.h"

namespace pba {

namespace {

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

void add_job_options(CLI::App* sub, JobOptions& o, const std::string& threads_help) {
  sub->add_option("job", o.job, "Job file (TOML)")->required();
  sub->add_option("--set", o.sets,
                  "Change a job key: --set render.width=640 (repeatable; "
                  "checked like the file)");
  sub->add_option("--threads", o.threads, threads_help);
  sub->add_flag("--quiet", o.quiet, "No progress output and no closing summary");
  sub->add_flag("-n,--no-clobber", o.no_clobber, "Refuse to overwrite any existing output");
}

std::vector<Override> overrides(const JobOptions& o, const std::string& video,
                                const std::string& png_dir) {
  std::vector<Override> v;
  for (const std::string& s : o.sets) v.push_back(parse_set_option(s));
  // -o and --png-dir name the outputs: the job's other output is not written.
  if (!video.empty() || !png_dir.empty()) {
    const auto set = [&](const std::string& key, const std::string& value, const char* option) {
      Override x{key, value, std::string(option) + " " + value};
      x.erase = value.empty();
      v.push_back(x);
    };
    set("output.video", video, "-o");
    set("output.frames", png_dir, "--png-dir");
  }
  return v;
}

void add_resume_options(CLI::App* sub, Command& c) {
  sub->add_flag("--resume", c.resume,
                "Continue the interrupted run whose --cache DIR holds a checkpoint");
  sub->add_option("--checkpoint-every", c.checkpoint_every,
                  "With --cache: checkpoint every N frames (0 = only when interrupted; default " +
                      std::to_string(kDefaultCheckpointEvery) + ")")
      ->check(CLI::Range(0, 1000000));
}

void define_simulate_cli(CLI::App& app, Command& c) {
  auto* sim = c.sim =
      app.add_subcommand("simulate", "Simulate a job; optionally export phyxel PLY frames");
  add_job_options(sim, c.jo, "OpenMP threads (0 = OMP_NUM_THREADS, or all cores)");
  sim->add_option("--export", c.export_dir,
                  "Write DIR/phyxels_NNNNN.ply for every frame, and phyxels.ply.series");
  sim->add_flag("--surfels", c.export_surfels,
                "With --export: also DIR/surfels_NNNNN.ply (the surface) and "
                "surfels.ply.series");
  sim->add_option("--stats", c.stats, "Write run statistics as JSON");
  sim->add_option("--cache", c.cache_dir, "Keep every frame for render --from-cache in DIR");
  add_resume_options(sim, c);
}

void define_validate_cli(CLI::App& app, Command& c) {
  c.validate = app.add_subcommand("validate", "Check a job file and its meshes without running it");
  add_job_options(c.validate, c.jo,
                  "OpenMP threads for sampling (0 = OMP_NUM_THREADS, or all cores)");
}

// OMP_NUM_THREADS's first entry ("4" or "4,2"), 0 when it is unset or not a count.
static int omp_env_threads() {
  const char* env = std::getenv("OMP_NUM_THREADS");
  if (env == nullptr) return 0;
  char* end = nullptr;
  const long n = std::strtol(env, &end, 10);
  return end != env && (*end == '\0' || *end == ',') && n > 0 && n <= 4096 ? static_cast<int>(n)
                                                                           : 0;
}

ThreadPlan apply_threads(const std::string& threads, ThreadUse use) {
  // Automatic (--threads 0 or none) takes OMP_NUM_THREADS where it is set, as OpenMP programs
  // and batch systems expect; the plan would otherwise override it with every core.
  int requested = parse_count(threads, "--threads");
  if (requested == 0) requested = omp_env_threads();
  const ThreadPlan plan =
      plan_threads(requested, use, omp_get_num_procs(), std::getenv("LP_NUM_THREADS"));
  apply_thread_plan(plan);
  return plan;
}

void Summary::operator()(const std::string& what, const std::vector<std::string>& outputs) const {
  if (quiet_) return;
  std::fprintf(stderr, "pba: %s in %.1f s: %s\n", what.c_str(), seconds_since(t0_),
               outputs_text(outputs).c_str());
}

void run_simulate(Command& c, const Summary& summary) {
  const JobSpec job = load_job(c.jo.job, overrides(c.jo, "", ""));
  if (c.export_surfels && c.export_dir.empty())
    throw InputError("--surfels: needs --export DIR (where the PLY files go)");
  if (c.jo.no_clobber)
    check_no_clobber({c.stats}, {{c.export_dir, "phyxels_"},
                                 {c.export_dir, c.export_surfels ? "surfels_" : "phyxels_"},
                                 {c.resume ? "" : c.cache_dir, "frame_"}});
  c.kept_dirs = {c.export_dir, c.cache_dir};
  const SimulateOptions o{
      c.export_dir,       c.stats,  c.jo.quiet,          c.cache_dir, c.export_surfels,
      c.checkpoint_every, c.resume, nan_injection_hook()};
  const RunStats s = simulate_job(job, o);
  summary(
      "simulated " + std::to_string(s.frames) + " frames of " + std::to_string(s.phyxels) +
          " phyxels",
      {c.export_dir.empty() ? "" : c.export_dir + "/ (PLY)",
       c.cache_dir.empty() ? "" : c.cache_dir + "/ (cache, " + format_bytes(s.cache_bytes) + ")",
       c.stats});
}

void run_validate(const Command& c) {
  std::cout << describe_job(load_job(c.jo.job, overrides(c.jo, "", "")));
}

}  // namespace pba
