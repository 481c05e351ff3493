// Uniform-grid spatial hash over CURRENT positions, for dynamic neighbour queries (heat
// diffusion, fluid forces). Cells are keyed by their integer coordinates and kept sorted, so a
// query visits the 27 cells around a point by binary search; every result is returned in
// ascending phyxel index, so nothing downstream depends on thread scheduling (DESIGN.md rule 2).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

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
};

class SpatialHash {
 public:
  // Sorts the points into cells of edge `cell` (> 0).
  void build(std::span<const Vec3> points, double cell);

  // Calls visit(j) for every point j in the 27 cells around x, in a fixed order (cell by
  // cell, ascending index within a cell). Candidates only: the caller tests the distance.
  template <typename Visit>
  void for_each_candidate(const Vec3& x, Visit&& visit) const;

  // Indices j != i with |x_i - x_j| < support(i, j), ascending; support(i, j) must not exceed
  // the cell size of the last build().
  template <typename Support>
  void neighbor_lists(std::span<const Vec3> points, Support&& support, NeighborList& out) const;

  // Indices j != i among the candidates of points[i] for which keep(i, j) holds, ascending.
  // Two passes (count, then fill) so each point writes only its own row.
  template <typename Keep>
  void pair_lists(std::span<const Vec3> points, Keep&& keep, NeighborList& out) const;

  double cell() const { return cell_; }

 private:
  static std::uint64_t key_of(std::int64_t x, std::int64_t y, std::int64_t z);
  std::int64_t coordinate(double v) const;
  // Range [begin, end) into order_ of the cell with `key` (empty if absent).
  std::pair<std::uint32_t, std::uint32_t> cell_range(std::uint64_t key) const;

  double cell_ = 1;
  std::vector<std::uint32_t> order_;       // point indices sorted by (cell key, index)
  std::vector<std::uint64_t> cell_keys_;   // distinct keys, ascending
  std::vector<std::uint32_t> cell_start_;  // into order_, size cell_keys_ + 1
};

// === Implementation of the templates

template <typename Visit>
void SpatialHash::for_each_candidate(const Vec3& x, Visit&& visit) const {
  const std::int64_t cx = coordinate(x.x()), cy = coordinate(x.y()), cz = coordinate(x.z());
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dz = -1; dz <= 1; ++dz) {
        const auto [b, e] = cell_range(key_of(cx + dx, cy + dy, cz + dz));
        for (std::uint32_t k = b; k < e; ++k) visit(static_cast<std::size_t>(order_[k]));
      }
}

template <typename Support>
void SpatialHash::neighbor_lists(std::span<const Vec3> points, Support&& support,
                                 NeighborList& out) const {
  pair_lists(
      points,
      [&](std::size_t i, std::size_t j) {
        const double h = support(i, j);
        return (points[j] - points[i]).squaredNorm() < h * h;
      },
      out);
}

template <typename Keep>
void SpatialHash::pair_lists(std::span<const Vec3> points, Keep&& keep, NeighborList& out) const {
  using Index = std::ptrdiff_t;
  const Index n = static_cast<Index>(points.size());
  std::vector<std::uint32_t> count(n);
  auto rows = [&](bool fill) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      std::uint32_t c = 0;
      std::uint32_t* row = fill ? out.index.data() + out.offset[i] : nullptr;
      for_each_candidate(points[i], [&](std::size_t j) {
        if (static_cast<Index>(j) == i || !keep(static_cast<std::size_t>(i), j)) return;
        if (fill) row[c] = static_cast<std::uint32_t>(j);
        ++c;
      });
      if (fill)
        std::sort(row, row + c);
      else
        count[i] = c;
    }
  };
  rows(false);
  out.offset.assign(n + 1, 0);
  for (Index i = 0; i < n; ++i) out.offset[i + 1] = out.offset[i] + count[i];
  out.index.resize(out.offset[n]);
  rows(true);
}

}  // namespace pba
