#include "sim/spatial_hash.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "util/error.h"

namespace pba {

namespace {
constexpr std::int64_t kBias = 1 << 20;  // cell coordinates fit 21 bits each
}

std::uint64_t SpatialHash::key_of(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x + kBias) << 42) |
         (static_cast<std::uint64_t>(y + kBias) << 21) | static_cast<std::uint64_t>(z + kBias);
}

// Clamped so a far-flung point cannot wrap into another cell's key.
std::int64_t SpatialHash::coordinate(double v) const {
  const double c = std::floor(v / cell_);
  return static_cast<std::int64_t>(std::clamp(c, -double(kBias - 2), double(kBias - 2)));
}

void SpatialHash::build(std::span<const Vec3> points, double cell) {
  if (!(cell > 0)) throw InternalError("spatial hash: cell size must be > 0");
  cell_ = cell;
  const std::size_t n = points.size();
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i)
    key[i] =
        key_of(coordinate(points[i].x()), coordinate(points[i].y()), coordinate(points[i].z()));
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] != key[b] ? key[a] < key[b] : a < b;
  });
  cell_keys_.clear();
  cell_start_.clear();
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint64_t kk = key[order_[k]];
    if (cell_keys_.empty() || cell_keys_.back() != kk) {
      cell_keys_.push_back(kk);
      cell_start_.push_back(static_cast<std::uint32_t>(k));
    }
  }
  cell_start_.push_back(static_cast<std::uint32_t>(n));
}

std::pair<std::uint32_t, std::uint32_t> SpatialHash::cell_range(std::uint64_t key) const {
  const auto it = std::lower_bound(cell_keys_.begin(), cell_keys_.end(), key);
  if (it == cell_keys_.end() || *it != key) return {0, 0};
  const std::size_t c = static_cast<std::size_t>(it - cell_keys_.begin());
  return {cell_start_[c], cell_start_[c + 1]};
}

}  // namespace pba
