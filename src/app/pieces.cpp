#include "app/pieces.h"

#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/child_process.h"
#include "app/slurm.h"
#include "app/sweep_collect.h"
#include "app/thread_plan.h"
#include "job/job_parser.h"
#include "pipeline/run_job.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "video/video_concat.h"

namespace pba {

namespace fs = std::filesystem;

namespace {

std::string piece_path(const std::string& work, std::size_t i) {
  char b[32];
  std::snprintf(b, sizeof b, "/piece_%04zu.mkv", i);
  return work + b;
}

std::vector<std::string> with_sets(std::vector<std::string> argv, const PiecesOptions& o) {
  for (const std::string& s : o.sets) argv.insert(argv.end(), {"--set", s});
  return argv;
}

std::vector<std::string> simulate_argv(const std::string& pba, const PiecesOptions& o) {
  return with_sets({pba, "simulate", o.job, "--cache", o.cache, "--quiet"}, o);
}

std::vector<std::string> piece_argv(const std::string& pba, const PiecesOptions& o,
                                    const std::string& frames, const std::string& out) {
  return with_sets({pba, "render", o.job, "--from-cache", o.cache, "--frames", frames, "-o", out,
                    "--quiet", "--set", "output.codec=\"ffv1\""},
                   o);
}

std::string range_text(std::pair<int, int> r) {
  return std::to_string(r.first) + ":" + std::to_string(r.second);
}

// Runs the tasks here; the first that fails is an error naming its log and last line (InputError
// when the child's was, exit 2).
void run_here(std::vector<ChildTask> tasks, int jobs) {
  std::string failed;
  int failed_code = 0;
  for (ChildTask& t : tasks) {
    const std::string log = t.log;
    t.done = [log, &failed, &failed_code](int code) {
      if (code == 0 || !failed.empty()) return;
      failed =
          "render-pieces: " + log + ": exit " + std::to_string(code) + ": " + last_message(log);
      failed_code = code;
    };
  }
  run_children(tasks, jobs);
  if (failed_code == 2) throw InputError(failed);  // bad input stays bad input
  if (!failed.empty()) throw InternalError(failed);
}

std::string quoted_argv(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + shell_quote(a);
  return s;
}

int submit(const PiecesOptions& o, const std::string& pba,
           const std::vector<std::pair<int, int>>& ranges, const JobSpec& job, bool simulate) {
  const std::string logs = o.work + "/slurm";
  std::vector<std::string> after;
  if (simulate) {
    const RunEstimate e = estimate_job(job, 1);
    const int cpus = slurm_cpus(e.phyxels);
    SbatchScript s;
    s.name = "pba-simulate";
    s.path = o.work + "/simulate.sbatch";
    s.logs = logs;
    s.cpus = cpus;
    s.mem_bytes = slurm_memory(e.state_bytes);
    s.seconds = e.seconds / cpus;
    s.lines = {"exec " + quoted_argv(simulate_argv(pba, o)) +
               " --threads \"${SLURM_CPUS_PER_TASK:-1}\""};
    after.push_back(submit_sbatch(s, {}, false));
  }
  // A frame at 64 bytes a pixel and sample covers the image, its supersampled buffers and the
  // splats of a frame read from the cache.
  const double frame = 64.0 * job.render.width * job.render.height * job.render.samples;
  // --time: about a second a frame per million pixel samples (llvmpipe, three passes), for the
  // longest piece; the script adds its margin.
  const double pixels = double(job.render.width) * job.render.height * job.render.samples;
  double seconds = 0;
  for (const auto& [first, end] : ranges) seconds = std::max(seconds, (end - first) * pixels / 1e6);
  SbatchScript a;
  a.name = "pba-piece";
  a.path = o.work + "/pieces.sbatch";
  a.logs = logs;
  a.array = "0-" + std::to_string(ranges.size() - 1);
  a.cpus = o.cpus > 0 ? o.cpus : 2;
  a.mem_bytes = slurm_memory(frame);
  a.seconds = seconds;
  a.lines.push_back("export LP_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-2}\"");
  a.lines.push_back("case \"$SLURM_ARRAY_TASK_ID\" in");
  for (std::size_t i = 0; i < ranges.size(); ++i)
    a.lines.push_back(
        "  " + std::to_string(i) + ") exec " +
        quoted_argv(piece_argv(pba, o, range_text(ranges[i]), piece_path(o.work, i))) + " ;;");
  a.lines.push_back("esac");
  a.lines.push_back("exit 1");
  const std::string array = submit_sbatch(a, after, false);
  std::vector<std::string> cat = {pba, "concat"};
  for (std::size_t i = 0; i < ranges.size(); ++i) cat.push_back(piece_path(o.work, i));
  cat.insert(cat.end(), {"-o", o.output, "--crf", std::to_string(job.output.crf), "--preset",
                         job.output.preset, "--quiet"});
  SbatchScript c;
  c.name = "pba-concat";
  c.path = o.work + "/concat.sbatch";
  c.logs = logs;
  c.mem_bytes = slurm_memory(frame);
  c.seconds = 0.05 * job.frame_count();  // an H.264 encode
  c.lines = {"exec " + quoted_argv(cat)};
  const std::string concat = submit_sbatch(c, {array}, false);
  if (!o.quiet)
    std::fprintf(stderr,
                 "pba: render-pieces: submitted %s%s%s, %zu pieces as array job %s, concat job "
                 "%s: the video is %s when it ends\n",
                 simulate ? "simulation job " : "", simulate ? after[0].c_str() : "",
                 simulate ? "," : "", ranges.size(), array.c_str(), concat.c_str(),
                 o.output.c_str());
  std::printf("%s%s%s %s\n", simulate ? after[0].c_str() : "", simulate ? " " : "", array.c_str(),
              concat.c_str());
  return 0;
}

}  // namespace

std::vector<std::pair<int, int>> piece_ranges(int frames, int pieces) {
  if (pieces < 1 || pieces > frames)
    throw InputError("--pieces " + std::to_string(pieces) + ": expected 1 to " +
                     std::to_string(frames) + " (the job's frames)");
  std::vector<std::pair<int, int>> r;
  for (int i = 0; i < pieces; ++i)
    r.emplace_back(static_cast<int>(static_cast<long>(frames) * i / pieces),
                   static_cast<int>(static_cast<long>(frames) * (i + 1) / pieces));
  return r;
}

int run_pieces(const PiecesOptions& in) {
  PiecesOptions o = in;
  std::vector<Override> sets;
  for (const std::string& s : o.sets) sets.push_back(parse_set_option(s));
  const JobSpec job = load_job(o.job, sets);
  const auto ranges = piece_ranges(job.frame_count(), o.pieces);
  ConcatSettings cs{o.output, job.output.crf, job.output.preset};
  if (o.work.empty()) o.work = o.output + ".pieces";
  // Absolute paths: the Slurm scripts run them from anywhere, and the children need them alike.
  o.work = fs::absolute(o.work).string();
  o.cache = fs::absolute(o.cache).string();
  o.output = cs.output = fs::absolute(o.output).string();
  o.job = fs::absolute(o.job).string();
  fs::create_directories(o.work);
  const bool simulate = !fs::exists(o.cache + "/manifest.txt");
  const std::string pba = self_executable();
  defer_interrupts();
  if (o.slurm) return submit(o, pba, ranges, job, simulate);

  if (simulate) run_here({{simulate_argv(pba, o), o.work + "/simulate.log", nullptr}}, 1);
  const int cores = omp_get_num_procs();
  const int jobs = o.jobs > 0 ? o.jobs : cores;
  setenv("LP_NUM_THREADS", std::to_string(pool_threads(jobs, cores)).c_str(), 1);
  std::vector<ChildTask> tasks;
  std::vector<std::string> paths;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    paths.push_back(piece_path(o.work, i));
    tasks.push_back({piece_argv(pba, o, range_text(ranges[i]), paths.back()),
                     o.work + "/piece_" + std::to_string(i) + ".log", nullptr});
  }
  run_here(tasks, jobs);
  const int frames = concat_videos(paths, cs);
  if (!o.quiet)
    std::fprintf(stderr, "pba: render-pieces: %d frames in %zu pieces: %s\n", frames, ranges.size(),
                 o.output.c_str());
  return 0;
}

}  // namespace pba
