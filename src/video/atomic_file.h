// Output files are written under a temporary name in the target's directory and renamed when
// complete, so a failed or interrupted write never leaves a file under the final path.
#pragma once

#include <string>

namespace pba {

// "<dir>/.<name>.partial-<pid>" for "<dir>/<name>".
std::string temporary_path_for(const std::string& path);

// Throws InputError naming `path` if its directory does not exist or is not a directory, or if
// `path` itself is a directory.
void check_output_directory(const std::string& path);

// rename(from, to), atomic on POSIX; InternalError naming both on failure.
void commit_temporary(const std::string& from, const std::string& to);

// Removes `path` if present; never throws (used from destructors).
void remove_quietly(const std::string& path) noexcept;

}  // namespace pba
