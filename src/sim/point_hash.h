// The one uniform-grid spatial hash, for point sets that move (current phyxel positions for
// heat, liquid and contact neighbours; surfel centres and phyxels for the surfaces). Points of
// a cell are stored in ascending index order and cells are visited in a fixed order, so every
// query reports its neighbours in an order that does not depend on threads or on insertion
// history (docs/design.md, Determinism); the neighbour lists are sorted besides.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <omp.h>

#include "sim/phyxels.h"

namespace pba {

// Pairs within reach in compressed rows: the neighbours of i are index[offset[i] .. offset[i+1]),
// ascending, i itself excluded. The relation is symmetric when the reach is (reach(i, j) ==
// reach(j, i)).
struct NeighborList {
  std::vector<std::uint32_t> offset;  // size n + 1
  std::vector<std::uint32_t> index;
  std::size_t size() const { return offset.empty() ? 0 : offset.size() - 1; }
  std::size_t edge_count() const { return index.size(); }
  template <class A>
  void state(A& a) {  // sim/state_archive.h
    a(offset, index);
  }
};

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
  bool any_within(const Vec3& p, double radius) const {
    return visit_within(p, radius, [](std::uint32_t, double) { return true; });
  }
  // Index of the nearest point within `radius` (ties: lowest index), or -1.
  std::ptrdiff_t nearest(const Vec3& p, double radius) const;

  // Rows of the points j != i with |x_i - x_j| < support(i, j), ascending, for every point of
  // the last build(); support(i, j) must not exceed the cell size.
  template <typename Support>
  void neighbor_lists(Support&& support, NeighborList& out) const;
  // Rows of the points j != i within one cell size of point i for which keep(i, j) holds,
  // ascending.
  template <typename Keep>
  void pair_lists(Keep&& keep, NeighborList& out) const;

  const Vec3& point(std::size_t i) const { return points_[i]; }
  std::size_t size() const { return points_.size(); }
  double cell() const { return cell_; }
  // Its state (sim/state_archive.h): the points and the cell; read back, it is built again.
  template <class A>
  void state(A& a) {
    a(points_, cell_);
    if constexpr (A::reading) {
      const std::vector<Vec3> points = points_;
      build(points, cell_);
    }
  }

 private:
  // Calls visit(index, squared distance) for the points strictly within `radius` of p, in cell
  // order, until it returns true; returns whether it did.
  template <typename Visit>
  bool visit_within(const Vec3& p, double radius, Visit&& visit) const;
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto m = [](std::int64_t v) {
      return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF;
    };
    return m(x) | (m(y) << 21) | (m(z) << 42);
  }
  // Clamped so a far-flung point cannot wrap into another cell's key.
  std::int64_t coord(double v) const {
    constexpr double kLimit = (1 << 20) - 2;
    return static_cast<std::int64_t>(std::clamp(std::floor(v * inv_cell_), -kLimit, kLimit));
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

template <typename Visit>
bool PointHash::visit_within(const Vec3& p, double radius, Visit&& visit) const {
  if (points_.empty()) return false;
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
          if (d2 < r2 && visit(i, d2)) return true;
        }
      }
  return false;
}

template <typename F>
void PointHash::for_each_within(const Vec3& p, double radius, F&& f) const {
  visit_within(p, radius, [&](std::uint32_t i, double d2) {
    f(i, d2);
    return false;
  });
}

template <typename Support>
void PointHash::neighbor_lists(Support&& support, NeighborList& out) const {
  pair_lists(
      [&](std::size_t i, std::size_t j) {
        const double h = support(i, j);
        return (points_[j] - points_[i]).squaredNorm() < h * h;
      },
      out);
}

template <typename Keep>
void PointHash::pair_lists(Keep&& keep, NeighborList& out) const {
  using Index = std::ptrdiff_t;
  const Index n = static_cast<Index>(points_.size());
  out.offset.assign(n + 1, 0);
  // One pass: each thread writes the rows of its (static, contiguous) share of the points to a
  // buffer of its own, then the buffers are copied into place in point order.
  std::vector<std::vector<std::uint32_t>> buffers;
#pragma omp parallel
  {
#pragma omp single
    buffers.resize(omp_get_num_threads());
    std::vector<std::uint32_t>& buffer = buffers[omp_get_thread_num()];
    Index first = n;
#pragma omp for schedule(static) nowait
    for (Index i = 0; i < n; ++i) {
      first = std::min(first, i);
      const std::size_t start = buffer.size();
      for_each_within(points_[i], cell_, [&](std::uint32_t j, double) {
        if (static_cast<Index>(j) != i && keep(static_cast<std::size_t>(i), std::size_t{j}))
          buffer.push_back(j);
      });
      std::sort(buffer.begin() + start, buffer.end());
      out.offset[i + 1] = static_cast<std::uint32_t>(buffer.size() - start);
    }
#pragma omp barrier
#pragma omp single
    {
      for (Index i = 0; i < n; ++i) out.offset[i + 1] += out.offset[i];
      out.index.resize(out.offset[n]);
    }
    if (first < n) std::copy(buffer.begin(), buffer.end(), out.index.begin() + out.offset[first]);
  }
}

}  // namespace pba
