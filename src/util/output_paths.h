// Whether an output could be written, checked without creating anything, so the job parser
// (with the key's FILE:LINE:COL) and the start of `pba render` (for -o / --png-dir / --stats)
// refuse an impossible output: a path under a regular file, an existing non-directory where
// the PNG directory should go, a directory where the video should go, an unwritable directory.
#pragma once

#include <string>

namespace pba {

// Why a file could not be written at `path` ("" when it could, or when `path` is empty).
std::string output_file_problem(const std::string& path);
// Why a directory (PNG frames) could not be created or reused at `path` ("" when it could).
std::string output_dir_problem(const std::string& path);

}  // namespace pba
