// A job file with command-line overrides applied, written out as a TOML file of its own: what
// `pba sweep` stores for each variant, so a variant can run anywhere (a Slurm node) from its
// file alone. Mesh paths, relative to the original job's folder, are made absolute.
#pragma once

#include <string>
#include <vector>

#include "job/overrides.h"

namespace pba {

// The TOML text of the job at `path` after `overrides`. InputError for an unreadable file, a
// syntax error or a bad override (the same messages as load_job); the values themselves are
// checked by parsing the text (parse_job), not here.
std::string variant_job_text(const std::string& path, const std::vector<Override>& overrides);

}  // namespace pba
