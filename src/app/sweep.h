// `pba sweep`: a job run once per combination of --vary values (app/sweep_plan.h).
//
// DIR/manifest.tsv   the job, the varied keys and one line per variant (index, name, values)
// DIR/NAME/job.toml  the variant's job file (self-contained: app/../job/job_variant.h)
// DIR/NAME/log.txt   what `pba simulate` said
// DIR/NAME/stats.json its --stats
// DIR/NAME/status    the completion marker, written atomically when the variant has ended:
//                    "ok", "failed EXIT" or "invalid" and then the error message
// DIR/results.csv    every variant's values, status, error and statistics (app/sweep_collect.h)
//
// A variant is complete when its status says ok and its job.toml is the one the sweep would
// write now; a new run of the same command skips complete variants and runs the others again.
#pragma once

#include <string>
#include <vector>

#include "app/sweep_plan.h"
#include "job/overrides.h"

namespace pba {

struct SweepOptions {
  std::string job;             // the job file
  std::vector<Override> sets;  // --set, applied to every variant before its --vary values
  std::vector<Vary> varies;    // --vary
  std::string dir;             // -o
  int jobs = 0;                // --jobs: variants at once (0 = one per core)
  int threads = 0;             // --threads of each variant (0 = the cores split by jobs)
  int cpus = 0;                // --cpus: Slurm CPUs per task (0 = from the estimate)
  bool slurm = false;          // submit a Slurm array instead of running here
  bool quiet = false;
};

struct SweepVariant {
  int index = 0;
  Variant variant;
  std::string dir;    // DIR/NAME
  std::string error;  // the validation message of an invalid variant, else ""
  bool complete = false;
};

// Writes the variant jobs and the manifest; validates every variant. InputError (exit 2) when
// every variant is invalid (a bad --set, an unknown key); some invalid ones are only marked so.
std::vector<SweepVariant> prepare_sweep(const SweepOptions& options);

// Runs one variant: `pba simulate NAME/job.toml --stats ... --threads T` as a child process,
// then writes its status. Returns the child's exit code.
int run_sweep_variant(const std::string& variant_dir, int threads);

// prepare, then run here with a pool or submit to Slurm, then collect (here) and report.
// Returns 0 when every variant succeeded, 1 otherwise (the CSV lists them all).
int run_sweep(const SweepOptions& options);

// `pba sweep-task DIR INDEX`: one variant of a prepared sweep (what a Slurm array task runs).
int run_sweep_task(const std::string& dir, int index, int threads);

}  // namespace pba
