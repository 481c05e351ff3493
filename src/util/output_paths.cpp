#include "util/output_paths.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace pba {

namespace fs = std::filesystem;

namespace {

// `dir` (which may not exist yet) could be created and written into: its nearest existing
// ancestor is a directory we may write into.
std::string dir_problem(const fs::path& dir) {
  fs::path p = dir.empty() ? fs::path(".") : dir;
  std::error_code ec;
  while (!fs::exists(fs::symlink_status(p, ec)) && p.has_parent_path() && p != p.parent_path())
    p = p.parent_path();
  if (!fs::exists(p, ec)) p = ".";  // a relative path none of whose parts exists yet
  if (!fs::is_directory(p, ec)) return "'" + p.string() + "' is not a directory";
  if (::access(p.c_str(), W_OK | X_OK) != 0)
    return "cannot write into '" + p.string() + "': " + std::strerror(errno);
  return "";
}

}  // namespace

std::string output_file_problem(const std::string& path) {
  if (path.empty()) return "";
  std::error_code ec;
  if (fs::is_directory(path, ec)) return "a directory of that name exists";
  return dir_problem(fs::path(path).parent_path());
}

std::string output_dir_problem(const std::string& path) {
  if (path.empty()) return "";
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec))
    return "it exists and is not a directory";
  return dir_problem(path);
}

}  // namespace pba
