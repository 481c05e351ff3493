// Slurm as it is: pba writes sbatch scripts (job arrays, one task per variant or per frame
// range) into the output folder and submits them with `sbatch --parsable`, chaining the steps
// with --dependency. Nothing here schedules; Slurm does. Resources come from pba's own
// estimate (pipeline/run_job.h estimate_job); SBATCH_* environment variables (partition,
// account, ...) reach sbatch unchanged.
#pragma once

#include <string>
#include <vector>

#include "app/sweep.h"

namespace pba {

struct SbatchScript {
  std::string name;   // --job-name
  std::string path;   // where the script is written
  std::string logs;   // folder of the tasks' Slurm output files
  std::string array;  // "0,2,3" or "0-3"; "" = not an array
  int cpus = 1;
  double mem_bytes = 0;
  double seconds = 0;              // the estimate; --time adds a margin
  std::vector<std::string> lines;  // the body, after the #SBATCH lines
};

// The script's text: #SBATCH lines (--chdir: the current directory, so relative paths in the
// job mean what they mean here), then the body.
std::string sbatch_text(const SbatchScript& s);

// Writes the script and submits it, after the jobs in `after` have ended (afterok, or afterany
// when `any`). Returns the job id. InputError when sbatch is not on PATH.
std::string submit_sbatch(const SbatchScript& s, const std::vector<std::string>& after, bool any);

// 'text' for a POSIX shell.
std::string shell_quote(const std::string& text);

// `--mem` with a margin: twice the estimate plus 512 MiB for the libraries and the renderer.
double slurm_memory(double estimate_bytes);

// --cpus-per-task for a simulation of `phyxels`: one thread per kPhyxelsPerThread (below that
// the threads' barriers cost more than they save, docs/performance.md), 1 to 16.
int slurm_cpus(double phyxels);
constexpr double kPhyxelsPerThread = 10000;

// The array of `todo` (one task per variant: `pba sweep-task DIR INDEX`) and a collect job
// after it; prints the job ids. Returns 0.
int submit_sweep(const std::string& dir, const std::vector<SweepVariant>& all,
                 const std::vector<const SweepVariant*>& todo, int cpus, bool quiet);

}  // namespace pba
