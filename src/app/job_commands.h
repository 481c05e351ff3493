// The commands pba-core and pba-sim both run, simulate and validate (pba-sim runs only these,
// so that a simulation maps none of the renderer's and video's libraries), the options every job
// command shares, and the closing summary.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <string>
#include <vector>

#include "app/command.h"
#include "app/thread_plan.h"
#include "job/overrides.h"

namespace pba {

// --set, --threads (help text `threads_help`), --quiet, -n on `sub`.
void add_job_options(CLI::App* sub, JobOptions& o, const std::string& threads_help);
// The job's overrides: the --set options, then -o and --png-dir (empty = not given).
std::vector<Override> overrides(const JobOptions& o, const std::string& video,
                                const std::string& png_dir);
// --resume, --checkpoint-every (simulate, render).
void add_resume_options(CLI::App* sub, Command& c);

void define_simulate_cli(CLI::App& app, Command& c);
void define_validate_cli(CLI::App& app, Command& c);

// --threads for `use`, planned and applied (app/thread_plan.h); returns the plan.
ThreadPlan apply_threads(const std::string& threads, ThreadUse use);

// The closing line: what was done, in how long, and where it went (stderr, even
// without a terminal; --quiet turns it off).
class Summary {
 public:
  explicit Summary(bool quiet) : quiet_(quiet), t0_(std::chrono::steady_clock::now()) {}
  void operator()(const std::string& what, const std::vector<std::string>& outputs) const;

 private:
  bool quiet_;
  std::chrono::steady_clock::time_point t0_;
};

void run_simulate(Command& c, const Summary& summary);
void run_validate(const Command& c);

}  // namespace pba
