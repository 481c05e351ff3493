#include "video/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <system_error>

#include "util/error.h"
#include "util/interrupt.h"

namespace pba {

namespace fs = std::filesystem;

std::string temporary_path_for(const std::string& path) {
  const fs::path p(path);
  const fs::path name = "." + p.filename().string() + ".partial-" + std::to_string(::getpid());
  return (p.parent_path() / name).string();
}

namespace {

// The PID of a ".NAME.partial-PID" file name, or 0.
long partial_pid(const std::string& name) {
  const std::size_t at = name.rfind(".partial-");
  if (name.empty() || name[0] != '.' || at == std::string::npos || at == 0) return 0;
  const std::string digits = name.substr(at + 9);
  if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != digits.npos)
    return 0;
  return std::strtol(digits.c_str(), nullptr, 10);
}

// Once per directory and process: a PNG directory gets thousands of temporaries.
void clean_directory_once(const fs::path& dir) {
  static std::mutex mutex;
  static std::set<std::string> done;
  const std::string key = dir.empty() ? "." : dir.string();
  {
    std::lock_guard lock(mutex);
    if (!done.insert(key).second) return;
  }
  remove_stale_temporaries(key);
}

}  // namespace

int remove_stale_temporaries(const std::string& dir) {
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const long pid = partial_pid(entry.path().filename().string());
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
    std::error_code rm;
    if (entry.is_regular_file(rm) && fs::remove(entry.path(), rm)) ++removed;
  }
  return removed;
}

TemporaryFile::TemporaryFile(std::string final_path)
    : final_(std::move(final_path)), temp_(temporary_path_for(final_)) {
  clean_directory_once(fs::path(final_).parent_path());
  slot_ = track_temporary(temp_);
}

TemporaryFile::~TemporaryFile() {
  if (!committed_) remove_quietly(temp_);
  untrack_temporary(slot_);
}

void TemporaryFile::commit() {
  try {
    commit_temporary(temp_, final_);
  } catch (...) {
    remove_quietly(temp_);
    throw;
  }
  committed_ = true;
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

void throw_cannot_create(const std::string& what, int error_number) {
  const std::string message = what + ": " + std::strerror(error_number);
  if (error_number == ENOSPC || error_number == EDQUOT || error_number == EFBIG)
    throw InternalError(message);
  throw InputError(message);
}

}  // namespace pba
