#include "pipeline/resource_estimate.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>

#include "util/error.h"

namespace pba {

namespace {

// Simulator state: 913 B measured at about 25 neighbours (`pba validate` of
// bench/jobs/box_10k.toml, 10164 phyxels), plus the second-order rows' d_ij
// (Neighborhoods::quadratic_mls, 48 B per pair of edges: 133 B per phyxel of that box, whose
// surface rows are second-order; a thin body has more of them, a large one fewer), plus the first
// step estimate's two work vectors, alive at the set-up's peak; a damped object adds the damping
// solve's five vectors (98 B measured with box_10k_damped.toml) and the viscous gather's c_i
// (InternalForces); hourglass control adds its rest sums and beta_i (Neighborhoods::rest_sum,
// rest_moment, 9 doubles, and one); damping, plasticity and melting keep each force pass's F_i
// (InternalForces::keep_gradients). tests/pipeline/resource_estimate_test.cpp checks both against
// the simulator's own count.
constexpr double kBytesPerPhyxel = 913 + 133 + 2 * 24;
constexpr double kBytesPerGradientPhyxel = 72;
constexpr double kBytesPerDampedPhyxel = 6 * 24;
constexpr double kBytesPerHourglassPhyxel = 10 * 8;
// Rest surfels (3 Vec3 + colour + body), deformer weights (16 x (4 + 8)), the deformed copy
// (3 Vec3) and up to 5 splat frames in flight (4 x glm::vec3 each: two queues of 3, minus
// what is waiting), plus the sampling's temporaries (SurfacePoint, centres, radii).
constexpr double kBytesPerSurfel = 86 + 16 * 12 + 72 + 5 * 48 + 88;
// Per pixel: llvmpipe's attachments (accumulation RGBA32F, normals, depth, final RGBA8 and
// resolve copies, about 64 B), 5 RGBA8 images in flight and the encoder's frames (YUV 4:2:0
// and its lookahead, about 40 B).
constexpr double kBytesPerPixel = 64 + 5 * 4 + 40;
// Surfel density of the Poisson-disk sampler (geometry/solid.h).
constexpr double kSurfelDensity = 0.7;

// The number in the first "KEY: N kB" line of /proc/meminfo, in bytes.
std::optional<double> meminfo(const std::string& key) {
  std::ifstream in("/proc/meminfo");
  std::string name, unit;
  double value = 0;
  while (in >> name >> value) {
    std::getline(in, unit);
    if (name == key + ":") return value * 1024.0;
  }
  return std::nullopt;
}

// A number in a cgroup file ("max" and absurd v1 "unlimited" values are nullopt).
std::optional<double> read_number(const std::string& path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text == "max") return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !(v > 0) || v >= 0x1p62) return std::nullopt;
  return v;
}

// This process's cgroup v2 directory ("0::/path" in /proc/self/cgroup).
std::string cgroup_v2_dir() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("0::", 0) == 0) return "/sys/fs/cgroup" + line.substr(3);
  return "/sys/fs/cgroup";
}

// Address space this process has mapped already (VmSize in /proc/self/status), in bytes.
std::optional<double> mapped_bytes() {
  std::ifstream in("/proc/self/status");
  std::string name;
  while (in >> name) {
    if (name == "VmSize:") {
      double kib = 0;
      if (in >> kib) return kib * 1024.0;
      return std::nullopt;
    }
    std::getline(in, name);
  }
  return std::nullopt;
}

std::mutex g_note_mutex;
std::string g_note;

void consider(std::optional<MemoryLimit>& best, double bytes, const char* source) {
  if (!best || bytes < best->bytes) best = MemoryLimit{std::max(0.0, bytes), source};
}

}  // namespace

std::string format_bytes(double bytes) {
  static const char* const kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) bytes /= 1024, ++u;
  char s[32];
  std::snprintf(s, sizeof s, u == 0 ? "%.0f %s" : "%.3g %s", bytes, kUnits[u]);
  return s;
}

std::string ResourceEstimate::str() const {
  std::ostringstream o;
  o.precision(3);
  o << "about " << phyxels << " phyxels (" << format_bytes(phyxel_bytes) << "), " << surfels
    << " surfels (" << format_bytes(surfel_bytes) << ")";
  if (pixels > 0) o << ", " << pixels << "-pixel frames (" << format_bytes(frame_bytes) << ")";
  return o.str();
}

ResourceEstimate estimate_resources(const std::vector<ObjectExtent>& objects, int width, int height,
                                    bool render) {
  ResourceEstimate e;
  for (const ObjectExtent& o : objects) {
    const double phyxels = o.volume / (o.phyxel_spacing * o.phyxel_spacing * o.phyxel_spacing);
    e.phyxels += phyxels;
    e.phyxel_bytes += phyxels * (kBytesPerPhyxel + (o.damped ? kBytesPerDampedPhyxel : 0.0) +
                                 (o.hourglass ? kBytesPerHourglassPhyxel : 0.0) +
                                 (o.gradients ? kBytesPerGradientPhyxel : 0.0));
    e.surfels += kSurfelDensity * o.area / (o.surfel_spacing * o.surfel_spacing);
  }
  if (render) e.pixels = static_cast<double>(width) * height;
  e.surfel_bytes = e.surfels * kBytesPerSurfel;
  e.frame_bytes = e.pixels * kBytesPerPixel;
  return e;
}

std::optional<MemoryLimit> available_memory(bool render) {
  std::optional<MemoryLimit> best;
  if (auto a = meminfo("MemAvailable")) consider(best, *a, "MemAvailable");
  const std::string v2 = cgroup_v2_dir();
  if (auto max = read_number(v2 + "/memory.max"))
    consider(best, *max - read_number(v2 + "/memory.current").value_or(0), "cgroup memory.max");
  if (auto max = read_number("/sys/fs/cgroup/memory/memory.limit_in_bytes"))
    consider(best, *max - read_number("/sys/fs/cgroup/memory/memory.usage_in_bytes").value_or(0),
             "cgroup memory.limit_in_bytes");
  rlimit as{};
  if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY)
    // What the process maps already (libraries, llvmpipe, thread stacks) counts against it.
    consider(best,
             static_cast<double>(as.rlim_cur) - mapped_bytes().value_or(0) -
                 (render ? kRendererAddressSpace : 0.0),
             render ? "RLIMIT_AS less the address space in use and the renderer's reserve"
                    : "RLIMIT_AS less the address space in use");
  return best;
}

void check_memory(const ResourceEstimate& estimate, const std::optional<MemoryLimit>& limit,
                  const std::string& job_path) {
  {
    std::lock_guard lock(g_note_mutex);
    g_note = job_path + " was estimated to need " + format_bytes(estimate.total_bytes()) + " (" +
             estimate.str() + ")" +
             (limit ? ", with " + format_bytes(limit->bytes) + " available (" + limit->source + ")"
                    : std::string());
  }
  if (!limit || !(estimate.total_bytes() > limit->bytes)) return;
  throw InputError(job_path + ": the job needs an estimated " +
                   format_bytes(estimate.total_bytes()) + " of memory (" + estimate.str() +
                   "), more than the " + format_bytes(limit->bytes) + " available (" +
                   limit->source +
                   "): use a larger phyxel_spacing or surfel_spacing, or a smaller frame");
}

}  // namespace pba

namespace pba {
std::string memory_estimate_note() {
  std::lock_guard lock(g_note_mutex);
  return g_note;
}
}  // namespace pba
