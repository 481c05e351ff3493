// `pba stress`: runs every case of the stability stress suite and the step searches, prints
// the Markdown report and optionally writes it (and the CSV) into a directory.
#pragma once

#include <optional>
#include <string>

#include "sim/elastic_model.h"

namespace pba {

struct StressOptions {
  bool quick = false;
  std::string output_dir;  // writes stress.md and stress.csv here; empty = print only
  std::string group;       // only this group's cases and no step searches; empty = all
  std::string name;        // only cases whose name contains this (and no step searches)
  bool quiet = false;
  std::optional<ElasticModel> model;  // every body's material model; empty = each case's own
  std::optional<double> damping;      // s, every body's damping; empty = each case's own
  std::optional<double> hourglass;    // every body's hourglass strength; empty = each case's own
};

// Returns the number of exploded cases.
int run_stress(const StressOptions& options);

}  // namespace pba
