// Memory a job will need, estimated from the spec before anything big is sampled, and the
// memory the process may use: a job that would not fit is refused up front (InputError, exit
// 2) instead of dying in the middle of sampling or of the run.
//
// Counts: phyxels ~ volume / phyxel_spacing^3 (the cubic lattice), surfels ~ 0.7 area /
// surfel_spacing^2 (Poisson-disk density, geometry/solid.h). Bytes per item are upper
// estimates of what the run holds at once (constants in resource_estimate.cpp).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace pba {

struct ObjectExtent {
  std::string name;
  double volume = 0;          // m^3
  double area = 0;            // m^2
  double phyxel_spacing = 0;  // m
  double surfel_spacing = 0;  // m (already resolved: never 0)
  bool damped = false;        // material damping > 0: the damping solve's vectors
  bool hourglass = false;     // material hourglass > 0: the rest sums of its term
  bool gradients = false;     // damped, plastic or melting: F_i kept from each force pass
};

struct ResourceEstimate {
  double phyxels = 0, surfels = 0, pixels = 0;  // counts (pixels: of one frame)
  double phyxel_bytes = 0, surfel_bytes = 0, frame_bytes = 0;
  double total_bytes() const { return phyxel_bytes + surfel_bytes + frame_bytes; }
  // "about 1.2e+09 phyxels (1.1 TiB), 3.4e+07 surfels (19 GiB), 1280x720 frames (113 MiB)"
  std::string str() const;
};

// pixels = 0 when nothing is rendered (simulate).
ResourceEstimate estimate_resources(const std::vector<ObjectExtent>& objects, int width, int height,
                                    bool render);

struct MemoryLimit {
  double bytes = 0;
  std::string source;  // "MemAvailable", "cgroup memory.max", "RLIMIT_AS"
};

// The smallest of MemAvailable (/proc/meminfo), the cgroup's remaining limit (v2 memory.max
// minus memory.current, or v1 limit_in_bytes minus usage_in_bytes) and RLIMIT_AS less the
// address space the process has mapped already (VmSize: libraries alone are about 400 MiB);
// nullopt if none can be read.
// `render`: under RLIMIT_AS, also keep kRendererAddressSpace free for llvmpipe, the encoder and
// their threads (their stacks and malloc arenas are address space, not resident memory).
std::optional<MemoryLimit> available_memory(bool render = false);
constexpr double kRendererAddressSpace = 256.0 * 1024 * 1024;

// Throws InputError naming `job_path`, the estimate and the limit when the estimate exceeds it.
void check_memory(const ResourceEstimate& estimate, const std::optional<MemoryLimit>& limit,
                  const std::string& job_path);

// 1536 -> "1.5 KiB".
std::string format_bytes(double bytes);

// What the last check_memory estimated and found available, for an out-of-memory message
// ("" before any check).
std::string memory_estimate_note();

}  // namespace pba
