#include "geometry/inside_grid.h"

#include <algorithm>
#include <cmath>

namespace pba {

InsideGrid::InsideGrid(const TriangleMesh& mesh, const WindingNumber& winding) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double pad = 1e-9 * (hi - lo).norm();
  const double longest = std::max((hi - lo).maxCoeff(), 1e-300);
  const int n = std::clamp(
      static_cast<int>(2.0 * std::sqrt(static_cast<double>(mesh.triangles.size()))), 16, 128);
  cell_ = longest / n;
  origin_ = lo;
  for (int a = 0; a < 3; ++a)
    dims_[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / cell_)));
  cells_.assign(static_cast<std::size_t>(dims_.prod()), kOutside);

  // Mark cells overlapped by a (padded) triangle bounding box.
  auto clamp_cell = [&](double x, int a) {
    return std::clamp(static_cast<int>(std::floor((x - origin_[a]) / cell_)), 0, dims_[a] - 1);
  };
  for (const Eigen::Vector3i& t : mesh.triangles) {
    Eigen::Vector3d tlo =
        mesh.vertices[t[0]].cwiseMin(mesh.vertices[t[1]]).cwiseMin(mesh.vertices[t[2]]);
    Eigen::Vector3d thi =
        mesh.vertices[t[0]].cwiseMax(mesh.vertices[t[1]]).cwiseMax(mesh.vertices[t[2]]);
    tlo.array() -= pad;
    thi.array() += pad;
    Eigen::Vector3i c0, c1;
    for (int a = 0; a < 3; ++a) {
      c0[a] = clamp_cell(tlo[a], a);
      c1[a] = clamp_cell(thi[a], a);
      // A box touching a cell face from below also touches the next cell (closed cells).
      if (c0[a] > 0 && tlo[a] <= origin_[a] + c0[a] * cell_) --c0[a];
    }
    for (int k = c0.z(); k <= c1.z(); ++k)
      for (int j = c0.y(); j <= c1.y(); ++j)
        for (int i = c0.x(); i <= c1.x(); ++i) cells_[index(i, j, k)] = kSurface;
  }

  // Flood fill the untouched cells, one winding number per component.
  constexpr std::uint8_t kUnvisited = 0, kVisited = 1;
  std::vector<std::uint8_t> visited(cells_.size(), kUnvisited);
  std::vector<Eigen::Vector3i> stack;
  for (int k = 0; k < dims_.z(); ++k)
    for (int j = 0; j < dims_.y(); ++j)
      for (int i = 0; i < dims_.x(); ++i) {
        if (cells_[index(i, j, k)] == kSurface || visited[index(i, j, k)] == kVisited) continue;
        const Eigen::Vector3d centre = origin_ + cell_ * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        const State state = winding(centre) > 0.5 ? kInside : kOutside;
        stack.assign(1, Eigen::Vector3i(i, j, k));
        visited[index(i, j, k)] = kVisited;
        while (!stack.empty()) {
          const Eigen::Vector3i c = stack.back();
          stack.pop_back();
          cells_[index(c.x(), c.y(), c.z())] = state;
          for (int a = 0; a < 3; ++a)
            for (int step : {-1, 1}) {
              Eigen::Vector3i d = c;
              d[a] += step;
              if (d[a] < 0 || d[a] >= dims_[a]) continue;
              const std::int64_t id = index(d.x(), d.y(), d.z());
              if (cells_[id] == kSurface || visited[id] == kVisited) continue;
              visited[id] = kVisited;
              stack.push_back(d);
            }
        }
      }
}

InsideGrid::State InsideGrid::classify(const Eigen::Vector3d& p) const {
  int c[3];
  for (int a = 0; a < 3; ++a) {
    const double x = std::floor((p[a] - origin_[a]) / cell_);
    if (!(x >= 0.0 && x < dims_[a])) {
      // On the far face of the grid (p at the bounds' maximum) the last cell applies.
      if (x == dims_[a] && p[a] <= origin_[a] + dims_[a] * cell_) {
        c[a] = dims_[a] - 1;
        continue;
      }
      return kOutside;
    }
    c[a] = static_cast<int>(x);
  }
  return cells_[index(c[0], c[1], c[2])];
}

double InsideGrid::surface_fraction() const {
  if (cells_.empty()) return 0.0;
  return static_cast<double>(std::count(cells_.begin(), cells_.end(), kSurface)) /
         static_cast<double>(cells_.size());
}

}  // namespace pba
