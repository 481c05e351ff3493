// k-nearest and radius queries over a fixed point set (nanoflann kd-tree): the rest-state
// neighbourhoods, the surfels' phyxels, a mesh's faces near a point. Results are sorted by
// index, so they never depend on tree order.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace pba {

class PointIndex {
 public:
  using Vec3 = Eigen::Vector3d;
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  explicit PointIndex(std::span<const Vec3> points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  // Distances to the k nearest points other than `self`, ascending.
  std::vector<double> nearest_distances(const Vec3& p, int k, std::size_t self) const;
  // Indices of the points strictly within `radius` of p, other than `self` (kNone: no point
  // left out), ascending.
  void within(const Vec3& p, double radius, std::size_t self,
              std::vector<std::uint32_t>& out) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace pba
