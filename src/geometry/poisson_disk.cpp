#include "geometry/poisson_disk.h"

#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

#include "util/error.h"

namespace pba {

std::size_t poisson_candidate_count(double area, double radius) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw InputError("surface sample spacing must be positive and finite, got " +
                     std::to_string(radius));
  const double n = std::ceil(kPoissonCandidatesPerArea * area / (radius * radius));
  if (!(n <= 2.0e8))
    throw InputError("surface sample spacing " + std::to_string(radius) +
                     " is too small for a surface of area " + std::to_string(area));
  return static_cast<std::size_t>(std::max(n, 1.0));
}

namespace {

// Cell key: three 21-bit signed cell coordinates packed into 64 bits.
std::uint64_t cell_key(std::int64_t x, std::int64_t y, std::int64_t z) {
  constexpr std::int64_t kOffset = 1 << 20;
  constexpr std::uint64_t kMask = (1u << 21) - 1;
  return (static_cast<std::uint64_t>(x + kOffset) & kMask) |
         ((static_cast<std::uint64_t>(y + kOffset) & kMask) << 21) |
         ((static_cast<std::uint64_t>(z + kOffset) & kMask) << 42);
}

}  // namespace

std::vector<SurfacePoint> poisson_disk_eliminate(const std::vector<SurfacePoint>& candidates,
                                                 double radius) {
  std::vector<SurfacePoint> kept;
  if (candidates.empty()) return kept;
  // Spatial hash with cells of edge `radius`: conflicts lie in the 27 surrounding cells.
  // Each cell holds a linked list (head in the map, links in `next`) of kept samples.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::unordered_map<std::uint64_t, std::uint32_t> head;
  head.reserve(candidates.size() / 8 + 16);
  std::vector<std::uint32_t> next;
  const double inv = 1.0 / radius;
  const double r2 = radius * radius;
  for (const SurfacePoint& c : candidates) {
    const std::int64_t cx = static_cast<std::int64_t>(std::floor(c.position.x() * inv));
    const std::int64_t cy = static_cast<std::int64_t>(std::floor(c.position.y() * inv));
    const std::int64_t cz = static_cast<std::int64_t>(std::floor(c.position.z() * inv));
    if (std::abs(cx) >= (1 << 20) || std::abs(cy) >= (1 << 20) || std::abs(cz) >= (1 << 20))
      throw InputError("surface sample spacing " + std::to_string(radius) +
                       " is too small for the size of the object");
    bool conflict = false;
    // Own cell first: that is where most conflicts are found.
    static constexpr int kOrder[3] = {0, -1, 1};
    for (int a = 0; a < 3 && !conflict; ++a)
      for (int b = 0; b < 3 && !conflict; ++b)
        for (int d = 0; d < 3 && !conflict; ++d) {
          auto it = head.find(cell_key(cx + kOrder[a], cy + kOrder[b], cz + kOrder[d]));
          if (it == head.end()) continue;
          for (std::uint32_t k = it->second; k != kNone; k = next[k])
            if ((kept[k].position - c.position).squaredNorm() < r2) {
              conflict = true;
              break;
            }
        }
    if (conflict) continue;
    const std::uint32_t index = static_cast<std::uint32_t>(kept.size());
    kept.push_back(c);
    auto [it, inserted] = head.try_emplace(cell_key(cx, cy, cz), index);
    next.push_back(inserted ? kNone : it->second);
    it->second = index;
  }
  return kept;
}

}  // namespace pba
