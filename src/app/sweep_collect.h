// The results of a sweep in one table: DIR/results.csv, one row per variant of DIR/manifest.tsv
// with its values, status (ok, failed, invalid, pending), exit code, error message and the
// numbers of its --stats (as written there). What `pba sweep` ends with and what the Slurm
// collect job (`pba sweep-collect DIR`) runs.
#pragma once

#include <string>

namespace pba {

// The statistics taken from each variant's stats.json, in the CSV's order.
inline constexpr const char* kSweepStats[] = {
    "phyxels",  "surfels",      "neighbors_mean", "frames",       "time_step",
    "substeps", "phyxel_steps", "rebases",        "wall_seconds", "phyxel_steps_per_second"};

// Writes DIR/results.csv (atomically) and returns how many variants are not ok. InputError when
// DIR has no manifest.
int collect_sweep(const std::string& dir);

// collect_sweep, then a line per variant that is not ok on stderr and a closing line; returns 0
// when all are ok, else 1.
int report_sweep(const std::string& dir, bool quiet);

// The whole file at `path`; "" when it cannot be read.
std::string read_small_file(const std::string& path);

// The last line a pba child wrote to its log, its error message, without "pba: " and "error: ".
std::string last_message(const std::string& log_path);

// The numeric value of a top-level "key": in the JSON text, as written; "" when absent.
std::string json_number(const std::string& json, const std::string& key);

}  // namespace pba
