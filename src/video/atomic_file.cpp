#include "video/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "util/error.h"

namespace pba {

namespace fs = std::filesystem;

std::string temporary_path_for(const std::string& path) {
  const fs::path p(path);
  const fs::path name = "." + p.filename().string() + ".partial-" + std::to_string(::getpid());
  return (p.parent_path() / name).string();
}

void check_output_directory(const std::string& path) {
  const fs::path p(path);
  if (p.filename().empty()) throw InputError("output path has no file name: '" + path + "'");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (ec || !fs::is_directory(st))
    throw InputError("cannot write '" + path + "': directory '" + dir.string() +
                     "' does not exist or is not a directory");
  if (fs::is_directory(p, ec))
    throw InputError("cannot write '" + path + "': a directory of that name exists");
}

void commit_temporary(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw InternalError("cannot rename '" + from + "' to '" + to + "': " + std::strerror(errno));
}

void remove_quietly(const std::string& path) noexcept {
  if (!path.empty()) ::unlink(path.c_str());
}

}  // namespace pba
