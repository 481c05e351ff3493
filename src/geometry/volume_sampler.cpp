#include "geometry/volume_sampler.h"

#include <cmath>
#include <string>

#include "geometry/random.h"
#include "util/error.h"
#include "util/text.h"

namespace pba {

std::vector<Eigen::Vector3d> sample_volume(const Solid& solid, double spacing, double jitter,
                                           std::uint64_t seed) {
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw InputError("volume sample spacing must be positive and finite, got " +
                     format_limit(spacing));
  if (!(jitter >= 0.0 && jitter < 0.5))
    throw InputError("volume sample jitter must be in [0, 0.5), got " + format_limit(jitter));
  const Aabb box = solid.bounds();
  const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
  const Eigen::Vector3d extent = box.max - box.min;
  // n points per axis fit in the bounds, centred; `extra` layers beyond them may jitter in.
  const int extra = jitter > 0.0 ? 1 : 0;
  Eigen::Vector3i n;
  double total = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double count = std::floor(extent[a] / spacing) + 1.0 + 2.0 * extra;
    total *= count;
    if (!(total < 2147483648.0))
      throw InputError("phyxel_spacing " + format_limit(spacing) + " gives more than 2^31 " +
                       "lattice points in the object's bounding box " + format_limit(extent[0]) +
                       " x " + format_limit(extent[1]) + " x " + format_limit(extent[2]) + " m");
    n[a] = static_cast<int>(count);
  }
  auto lattice = [&](int a, int i) { return centre[a] + (i - 0.5 * (n[a] - 1)) * spacing; };
  // One slab per z layer, filled in parallel and concatenated in order.
  std::vector<std::vector<Eigen::Vector3d>> slabs(n.z());
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < n.z(); ++k) {
    std::vector<Eigen::Vector3d>& slab = slabs[k];
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        Eigen::Vector3d p(lattice(0, i), lattice(1, j), lattice(2, k));
        if (jitter > 0.0) {
          std::uint64_t h = mix64(seed ^ mix64(static_cast<std::uint64_t>(i) ^
                                               mix64(static_cast<std::uint64_t>(j) ^
                                                     mix64(static_cast<std::uint64_t>(k)))));
          for (int a = 0; a < 3; ++a) {
            h = mix64(h);
            p[a] += (2.0 * to_unit_double(h) - 1.0) * jitter * spacing;
          }
        }
        if (solid.contains(p)) slab.push_back(p);
      }
  }
  std::vector<Eigen::Vector3d> points;
  std::size_t count = 0;
  for (const auto& slab : slabs) count += slab.size();
  points.reserve(count);
  for (const auto& slab : slabs) points.insert(points.end(), slab.begin(), slab.end());
  return points;
}

}  // namespace pba
