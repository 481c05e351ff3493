#include "pipeline/surfel_export.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <glm/geometric.hpp>

#include "pipeline/atomic_write.h"
#include "util/error.h"
#include "util/version.h"

namespace pba {

static_assert(std::endian::native == std::endian::little, "PLY writer assumes little endian");

namespace {

std::uint8_t srgb_byte(float linear) {
  const double c = std::clamp(static_cast<double>(linear), 0.0, 1.0);
  const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(s * 255));
}

}  // namespace

std::string surfel_frame_path(const std::string& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "surfels_%05d.ply", frame);
  return (std::filesystem::path(dir) / name).string();
}

void write_surfel_ply(const std::string& path, const SplatFrame& f,
                      const std::vector<std::uint16_t>& bodies) {
  const std::size_t n = f.centers.size();
  if (bodies.size() != n) throw InternalError("surfel export: one body per splat expected");
  std::ostringstream head;
  head << "ply\nformat binary_little_endian 1.0\ncomment pba " << pba_version()
       << " surfels\nelement vertex " << n
       << "\nproperty float x\nproperty float y\nproperty float z\n"
          "property float nx\nproperty float ny\nproperty float nz\nproperty float radius\n"
          "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty ushort body\n"
          "end_header\n";
  std::string b = head.str();
  b.reserve(b.size() + n * 33);
  auto put = [&](float v) { b.append(reinterpret_cast<const char*>(&v), 4); };
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 c = f.centers[i], u = f.axis_u[i], v = f.axis_v[i];
    const glm::vec3 cr = glm::cross(u, v);
    const float len = glm::length(cr);
    const glm::vec3 normal = len > 0 ? cr / len : glm::vec3(0, 0, 1);
    for (int k = 0; k < 3; ++k) put(c[k]);
    for (int k = 0; k < 3; ++k) put(normal[k]);
    put(std::sqrt(glm::length(u) * glm::length(v)));
    for (int k = 0; k < 3; ++k) b.push_back(static_cast<char>(srgb_byte(f.colors[i][k])));
    b.append(reinterpret_cast<const char*>(&bodies[i]), 2);
  }
  write_file_atomically(path, b, "the surfel export");
}

void write_series_file(const std::string& path, const std::vector<std::string>& names,
                       const std::vector<double>& times) {
  std::ostringstream o;
  o.precision(17);
  o << "{\n  \"file-series-version\": \"1.0\",\n  \"files\": [\n";
  for (std::size_t i = 0; i < names.size(); ++i)
    o << "    {\"name\": \"" << names[i] << "\", \"time\": " << times[i] << "}"
      << (i + 1 < names.size() ? "," : "") << "\n";
  o << "  ]\n}\n";
  write_file_atomically(path, o.str(), "the series file");
}

}  // namespace pba
