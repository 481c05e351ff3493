// k-nearest and radius queries over a fixed point set (nanoflann kd-tree), used to build the
// rest-state neighbourhoods. Results are sorted by index, so they never depend on tree order.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "sim/phyxels.h"

namespace pba {

class PointIndex {
 public:
  explicit PointIndex(std::span<const Vec3> points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  // Distances to the k nearest points other than `self`, ascending.
  std::vector<double> nearest_distances(const Vec3& p, int k, std::size_t self) const;
  // Indices of the points strictly within `radius` of p, other than `self`, ascending.
  void within(const Vec3& p, double radius, std::size_t self,
              std::vector<std::uint32_t>& out) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace pba
