#include "fuzz_targets.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string_view>

#include "geometry/mesh_check.h"
#include "geometry/mesh_loader.h"
#include "job/job_parser.h"
#include "util/error.h"

namespace pba::fuzz {

namespace {

// One scratch directory per process, in tmpfs when there is one (the mesh loader reads
// files); removed at exit.
class ScratchDir {
 public:
  ScratchDir() {
    const std::filesystem::path base = std::filesystem::is_directory("/dev/shm")
                                           ? std::filesystem::path("/dev/shm")
                                           : std::filesystem::temp_directory_path();
    path_ = base / ("pba-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

const std::filesystem::path& scratch_dir() {
  static const ScratchDir dir;
  return dir.path();
}

}  // namespace

Outcome run_job_parser(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const JobSpec job = parse_job(text, (scratch_dir() / "fuzz.toml").string());
    if (job.frame_count() < 1) throw InternalError("an accepted job has no frames");
    return Outcome::kAccepted;
  } catch (const InputError&) {
    return Outcome::kInputError;
  }
}

Outcome run_mesh_loader(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const std::string path = (scratch_dir() / ("fuzz" + extension)).string();
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw InternalError("cannot write the scratch file " + path);
    const bool ok = std::fwrite(data, 1, size, f) == size;
    if (std::fclose(f) != 0 || !ok) throw InternalError("cannot write the scratch file " + path);
  }
  try {
    TriangleMesh mesh = load_mesh(path);
    orient_outward(mesh);
    validate_solid_mesh(mesh, path);
    return Outcome::kAccepted;
  } catch (const InputError&) {
    return Outcome::kInputError;
  }
}

}  // namespace pba::fuzz
