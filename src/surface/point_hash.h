// Uniform-grid spatial hash over a point set that changes every frame (current phyxel
// positions, surfel centres). Points of a cell are stored in ascending index order and cells
// are visited in a fixed order, so every query reports its neighbours in an order that does
// not depend on threads or on insertion history (DESIGN.md rule 2).
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/phyxels.h"

namespace pba {

class PointHash {
 public:
  PointHash() = default;
  // `cell` is the cell edge (m); queries are fastest with radius <= cell.
  PointHash(std::span<const Vec3> points, double cell) { build(points, cell); }
  void build(std::span<const Vec3> points, double cell);

  // Calls f(index, squared distance) for every point strictly within `radius` of p.
  template <typename F>
  void for_each_within(const Vec3& p, double radius, F&& f) const;
  // Whether any point lies strictly within `radius` of p (stops at the first).
  bool any_within(const Vec3& p, double radius) const;
  // Index of the nearest point within `radius` (ties: lowest index), or -1.
  std::ptrdiff_t nearest(const Vec3& p, double radius) const;

  const Vec3& point(std::size_t i) const { return points_[i]; }
  std::size_t size() const { return points_.size(); }
  double cell() const { return cell_; }

 private:
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto m = [](std::int64_t v) {
      return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF;
    };
    return m(x) | (m(y) << 21) | (m(z) << 42);
  }
  std::int64_t coord(double v) const {
    return static_cast<std::int64_t>(std::floor(v * inv_cell_));
  }
  // Range [begin, end) of `order_` for a cell key, empty if the cell holds no point.
  std::pair<std::uint32_t, std::uint32_t> cell_range(std::uint64_t k) const;

  std::vector<Vec3> points_;
  double cell_ = 1, inv_cell_ = 1;
  std::vector<std::uint32_t> order_;  // point indices sorted by (cell key, index)
  // Open-addressing table: cell key -> range in order_.
  std::vector<std::uint64_t> slot_key_;
  std::vector<std::uint32_t> slot_begin_, slot_end_;
  std::uint64_t mask_ = 0;
};

template <typename F>
void PointHash::for_each_within(const Vec3& p, double radius, F&& f) const {
  if (points_.empty()) return;
  const double r2 = radius * radius;
  const std::int64_t x0 = coord(p.x() - radius), x1 = coord(p.x() + radius);
  const std::int64_t y0 = coord(p.y() - radius), y1 = coord(p.y() + radius);
  const std::int64_t z0 = coord(p.z() - radius), z1 = coord(p.z() + radius);
  for (std::int64_t z = z0; z <= z1; ++z)
    for (std::int64_t y = y0; y <= y1; ++y)
      for (std::int64_t x = x0; x <= x1; ++x) {
        const auto [b, e] = cell_range(key(x, y, z));
        for (std::uint32_t k = b; k < e; ++k) {
          const std::uint32_t i = order_[k];
          const double d2 = (points_[i] - p).squaredNorm();
          if (d2 < r2) f(i, d2);
        }
      }
}

}  // namespace pba
