// Reads a job file (TOML) into a validated JobSpec. Format: docs/job-format.md.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "job/job_spec.h"
#include "job/overrides.h"

namespace pba {

// Larger job files are refused unread (docs/job-format.md).
constexpr std::uintmax_t kMaxJobFileBytes = 16u << 20;

// Reads and parses the job file at `path`. Throws InputError (with file:line:column and key
// path) for an unreadable file, a TOML syntax error or any value the format does not allow.
// `overrides` (--set, -o, --png-dir) replace keys before anything is checked.
JobSpec load_job(const std::string& path, const std::vector<Override>& overrides = {});

// The text of the job file at `path`; InputError naming it when it is a directory, larger
// than kMaxJobFileBytes or unreadable.
std::string read_job_text(const std::string& path);

// Parses job text; `path` names the file in messages and anchors relative mesh paths (which
// are resolved against its directory and stored absolute). Output paths stay as written.
JobSpec parse_job(std::string_view toml_text, const std::string& path,
                  const std::vector<Override>& overrides = {});

}  // namespace pba
