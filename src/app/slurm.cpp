#include "app/slurm.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/child_process.h"
#include "job/job_parser.h"
#include "pipeline/atomic_write.h"
#include "pipeline/run_job.h"
#include "util/error.h"

namespace pba {

namespace fs = std::filesystem;

std::string shell_quote(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

double slurm_memory(double estimate_bytes) {
  return 2 * estimate_bytes + 512.0 * 1024 * 1024;
}

int slurm_cpus(double phyxels) {
  return std::clamp(static_cast<int>(std::ceil(phyxels / kPhyxelsPerThread)), 1, 16);
}

std::string sbatch_text(const SbatchScript& s) {
  // --time: three times the estimate and ten minutes, in whole minutes.
  const long minutes = static_cast<long>(std::ceil((3 * s.seconds + 600) / 60));
  const long mem_mib = static_cast<long>(std::ceil(s.mem_bytes / (1024.0 * 1024)));
  std::string t = "#!/bin/bash\n# written by pba; submit with sbatch\n";
  t += "#SBATCH --job-name=" + s.name + "\n";
  if (!s.array.empty()) t += "#SBATCH --array=" + s.array + "\n";
  t += "#SBATCH --cpus-per-task=" + std::to_string(s.cpus) + "\n";
  t += "#SBATCH --mem=" + std::to_string(std::max(1L, mem_mib)) + "M\n";
  t += "#SBATCH --time=" + std::to_string(minutes) + "\n";
  t += "#SBATCH --chdir=" + fs::current_path().string() + "\n";
  t += "#SBATCH --output=" + fs::absolute(s.logs).string() +
       (s.array.empty() ? "/%x-%j.out\n" : "/%x-%A_%a.out\n");
  // A job whose dependency failed is cancelled rather than left pending for ever.
  t += "#SBATCH --kill-on-invalid-dep=yes\n";
  t += "set -eu\n";
  for (const std::string& l : s.lines) t += l + "\n";
  return t;
}

std::string submit_sbatch(const SbatchScript& s, const std::vector<std::string>& after, bool any) {
  fs::create_directories(s.logs);
  write_file_atomically(s.path, sbatch_text(s), "the sbatch script");
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  if (!after.empty()) {
    std::string d = any ? "--dependency=afterany" : "--dependency=afterok";
    for (const std::string& id : after) d += ":" + id;
    argv.push_back(d);
  }
  argv.push_back(s.path);
  std::string out = run_and_capture(argv);
  out = out.substr(0, out.find_first_of(";\n"));  // "123" or "123;cluster"
  if (out.empty() || out.find_first_not_of("0123456789") != std::string::npos)
    throw InternalError("sbatch " + s.path + ": unexpected answer '" + out + "'");
  return out;
}

int submit_sweep(const std::string& dir, const std::vector<SweepVariant>& all,
                 const std::vector<const SweepVariant*>& todo, int cpus, bool quiet) {
  const std::string pba = self_executable();
  const std::string adir = fs::absolute(dir).string();
  std::vector<std::string> ids;
  if (!todo.empty()) {
    SbatchScript a;
    a.name = "pba-sweep";
    a.path = adir + "/sweep.sbatch";
    a.logs = adir + "/slurm";
    a.mem_bytes = slurm_memory(0);
    std::string& array = a.array;
    // One array for every variant still to run, sized by the largest estimate among them: as
    // many CPUs as a body of that size uses well (about kPhyxelsPerThread a thread).
    for (const SweepVariant* v : todo) {
      array += (array.empty() ? "" : ",") + std::to_string(v->index);
      RunEstimate e;
      try {
        e = estimate_job(load_job(v->dir + "/job.toml"), 1);
      } catch (const InputError&) {
        continue;  // too large for this machine: the node says whether it fits there
      }
      a.mem_bytes = std::max(a.mem_bytes, slurm_memory(e.state_bytes));
      a.seconds = std::max(a.seconds, e.seconds);
      a.cpus = std::max(a.cpus, slurm_cpus(e.phyxels));
    }
    if (cpus > 0) a.cpus = cpus;
    a.seconds /= a.cpus;
    a.lines = {"exec " + shell_quote(pba) + " sweep-task " + shell_quote(adir) +
               " \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-1}\""};
    ids.push_back(submit_sbatch(a, {}, false));
  }
  SbatchScript c;
  c.name = "pba-collect";
  c.path = adir + "/collect.sbatch";
  c.logs = adir + "/slurm";
  c.mem_bytes = slurm_memory(0);
  c.lines = {"exec " + shell_quote(pba) + " sweep-collect " + shell_quote(adir)};
  const std::string collect = submit_sbatch(c, ids, true);
  if (!quiet)
    std::fprintf(stderr,
                 "pba: sweep: submitted %s%s (%zu of %zu variants), collect job %s: results in "
                 "%s/results.csv when it ends\n",
                 ids.empty() ? "no array" : "array job ", ids.empty() ? "" : ids[0].c_str(),
                 todo.size(), all.size(), collect.c_str(), adir.c_str());
  std::printf("%s%s%s\n", ids.empty() ? "" : ids[0].c_str(), ids.empty() ? "" : " ",
              collect.c_str());
  return 0;
}

}  // namespace pba
