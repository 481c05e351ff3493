#include "sim/clamp_mirror.h"

#include "sim/point_index.h"

namespace pba {

std::vector<std::uint32_t> clamp_mirrors(std::span<const Vec3> rest,
                                         std::span<const std::uint8_t> pinned, const Vec3& point,
                                         const Vec3& normal, double tolerance) {
  std::vector<std::uint32_t> mirror(rest.size(), kNoMirror);
  std::vector<std::uint8_t> taken(rest.size(), 0);
  PointIndex index(rest);
  std::vector<std::uint32_t> near;
  for (std::size_t g = 0; g < rest.size(); ++g) {
    if (!pinned[g]) continue;
    const double d = (rest[g] - point).dot(normal);
    if (d >= 0) continue;
    const Vec3 image = rest[g] - 2 * d * normal;
    index.within(image, tolerance, g, near);
    std::uint32_t best = kNoMirror;
    double best_d2 = tolerance * tolerance;
    for (std::uint32_t j : near) {
      const double d2 = (rest[j] - image).squaredNorm();
      if (!pinned[j] && !taken[j] && d2 < best_d2) best = j, best_d2 = d2;
    }
    if (best != kNoMirror) mirror[g] = best, taken[best] = 1;
  }
  return mirror;
}

}  // namespace pba
