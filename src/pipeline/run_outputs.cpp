#include "pipeline/run_outputs.h"

#include <filesystem>

#include "util/error.h"
#include "util/output_paths.h"
#include "video/atomic_file.h"

namespace pba {

double since(RunClock::time_point t0) {
  return std::chrono::duration<double>(RunClock::now() - t0).count();
}

void make_parent_dirs(const std::string& file) {
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw_cannot_create(file + ": cannot create output directory '" + dir.string() + "'",
                        ec.value());  // a full disk (no inodes left) is exit 1
}

void make_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw_cannot_create(dir + ": cannot create output directory", ec.value());
  if (!std::filesystem::is_directory(dir))
    throw InputError(dir + ": cannot create output directory");
}

void check_resume(bool resume, const std::string& cache_dir, const std::string& other,
                  const char* other_option) {
  if (resume && cache_dir.empty())
    throw InputError("--resume: needs --cache DIR (the cache and checkpoint to continue)");
  if (resume && !other.empty()) throw InputError(std::string("--resume: not with ") + other_option);
}

void refuse_unwritable(std::initializer_list<std::pair<std::string, std::string>> outputs) {
  for (const auto& [path, problem] : outputs)
    if (!problem.empty()) throw InputError("cannot write '" + path + "': " + problem);
}

void make_stats_dir(const std::string& path) {
  if (!path.empty()) make_parent_dirs(path), check_output_directory(path);
}

void finish_stats(RunStats& s, RunClock::time_point t0, const std::string& path) {
  s.wall_seconds = since(t0);
  if (!path.empty()) write_stats(path, s);
}

}  // namespace pba
