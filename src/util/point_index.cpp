#include "util/point_index.h"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>

namespace pba {

namespace {
using Vec3 = PointIndex::Vec3;

struct Cloud {
  std::span<const Vec3> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                                   Cloud, 3, std::uint32_t>;
}  // namespace

struct PointIndex::Tree {
  Cloud cloud;
  KdTree kd;
  explicit Tree(std::span<const Vec3> p)
      : cloud{p}, kd(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    kd.buildIndex();
  }
};

PointIndex::PointIndex(std::span<const Vec3> points) : tree_(std::make_unique<Tree>(points)) {}
PointIndex::~PointIndex() = default;

std::vector<double> PointIndex::nearest_distances(const Vec3& p, int k, std::size_t self) const {
  const std::size_t want = std::min<std::size_t>(k + 1, tree_->cloud.pts.size());
  std::vector<std::uint32_t> idx(want);
  std::vector<double> d2(want);
  const std::size_t found = tree_->kd.knnSearch(p.data(), want, idx.data(), d2.data());
  std::vector<double> out;
  out.reserve(found);
  for (std::size_t n = 0; n < found; ++n)
    if (idx[n] != self) out.push_back(std::sqrt(d2[n]));
  if (static_cast<int>(out.size()) > k) out.resize(k);
  std::sort(out.begin(), out.end());
  return out;
}

void PointIndex::within(const Vec3& p, double radius, std::size_t self,
                        std::vector<std::uint32_t>& out) const {
  std::vector<std::pair<std::uint32_t, double>> hits;
  tree_->kd.radiusSearch(p.data(), radius * radius, hits, nanoflann::SearchParams(32, 0, false));
  out.clear();
  for (const auto& [j, d2] : hits)
    if (j != self && d2 < radius * radius) out.push_back(j);
  std::sort(out.begin(), out.end());
}

}  // namespace pba
