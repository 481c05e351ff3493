// Writes a whole file from memory under a temporary name in the target's directory and renames
// it (video/atomic_file.h), so a failed or interrupted write leaves nothing under `path`.
#pragma once

#include <string>

namespace pba {

// `what` names the file in messages ("the surfel export"): InputError when it cannot be
// created, InternalError when writing fails (full disk).
void write_file_atomically(const std::string& path, const std::string& bytes,
                           const std::string& what);

}  // namespace pba
