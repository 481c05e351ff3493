// What `simulate` (pipeline/run_job.cpp) and `render` (pipeline/render_job.cpp) share around a
// run: its output directories, the checks of --resume and unwritable outputs made before the
// scene is built, and the --stats file.
#pragma once

#include <chrono>
#include <initializer_list>
#include <string>
#include <utility>

#include "pipeline/run_stats.h"

namespace pba {

using RunClock = std::chrono::steady_clock;
double since(RunClock::time_point t0);

// The directory of `file` and the directory `dir`, made if missing (exit 2 if they cannot be,
// exit 1 on a full disk).
void make_parent_dirs(const std::string& file);
void make_dir(const std::string& dir);

// --resume needs the cache to resume and no output it cannot resume (`other`, the option
// `other_option`): checked before the scene is built.
void check_resume(bool resume, const std::string& cache_dir, const std::string& other,
                  const char* other_option);

// Refuses outputs that cannot be written (path, problem), before the scene is built.
void refuse_unwritable(std::initializer_list<std::pair<std::string, std::string>> outputs);

// The --stats file's directory, made and checked with the other outputs.
void make_stats_dir(const std::string& path);

// The run's wall time since t0, and the --stats file written when `path` names one.
void finish_stats(RunStats& s, RunClock::time_point t0, const std::string& path);

}  // namespace pba
