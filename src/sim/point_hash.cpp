#include "sim/point_hash.h"

#include <algorithm>
#include <bit>

#include "util/error.h"

namespace pba {

namespace {
constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
std::uint64_t mix(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdull;
  k ^= k >> 33;
  return k;
}
}  // namespace

void PointHash::build(std::span<const Vec3> points, double cell) {
  if (!(cell > 0)) throw InternalError("point hash: cell size must be > 0");
  points_.assign(points.begin(), points.end());
  cell_ = cell;
  inv_cell_ = 1.0 / cell;
  const std::size_t n = points_.size();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    const Vec3& q = points_[i];
    keyed[i] = {key(coord(q.x()), coord(q.y()), coord(q.z())), static_cast<std::uint32_t>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) order_[i] = keyed[i].second;
  std::size_t cells = 0;
  for (std::size_t i = 0; i < n; ++i) cells += i == 0 || keyed[i].first != keyed[i - 1].first;
  const std::size_t capacity = std::bit_ceil(std::max<std::size_t>(16, 2 * cells));
  mask_ = capacity - 1;
  slot_key_.assign(capacity, kEmpty);
  slot_begin_.assign(capacity, 0);
  slot_end_.assign(capacity, 0);
  for (std::size_t i = 0; i < n;) {
    std::size_t e = i;
    while (e < n && keyed[e].first == keyed[i].first) ++e;
    std::uint64_t s = mix(keyed[i].first) & mask_;
    while (slot_key_[s] != kEmpty) s = (s + 1) & mask_;
    slot_key_[s] = keyed[i].first;
    slot_begin_[s] = static_cast<std::uint32_t>(i);
    slot_end_[s] = static_cast<std::uint32_t>(e);
    i = e;
  }
}

std::pair<std::uint32_t, std::uint32_t> PointHash::cell_range(std::uint64_t k) const {
  for (std::uint64_t s = mix(k) & mask_;; s = (s + 1) & mask_) {
    if (slot_key_[s] == k) return {slot_begin_[s], slot_end_[s]};
    if (slot_key_[s] == kEmpty) return {0, 0};
  }
}

std::ptrdiff_t PointHash::nearest(const Vec3& p, double radius) const {
  std::ptrdiff_t best = -1;
  double bd = INFINITY;
  for_each_within(p, radius, [&](std::uint32_t i, double d2) {
    if (d2 < bd || (d2 == bd && static_cast<std::ptrdiff_t>(i) < best)) bd = d2, best = i;
  });
  return best;
}

}  // namespace pba
