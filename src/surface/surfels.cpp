#include "surface/surfels.h"

#include <cmath>

#include "sim/point_index.h"

namespace pba {

void tangent_axes(const Vec3& n, double r, Vec3* u, Vec3* v) {
  // Pick the world axis least aligned with n to build a stable frame.
  const Vec3 helper = std::abs(n.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 t = n.cross(helper).normalized();
  *u = r * t;
  *v = r * n.cross(t);  // u x v = r^2 (t x (n x t)) = r^2 n
}

Eigen::Vector3f clip_line(const Vec3& c, const Vec3& u, const Vec3& v, const Vec3& m, double h) {
  return Eigen::Vector3d(m.dot(u), m.dot(v), h - m.dot(c)).cast<float>();
}

std::vector<double> coverage_radii(const std::vector<Vec3>& centers, int rank, double factor) {
  std::vector<double> r(centers.size(), 0.0);
  if (centers.size() < 2) return r;
  PointIndex index(centers);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(centers.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < n; ++s) {
    const std::vector<double> d = index.nearest_distances(centers[s], rank, s);
    r[s] = factor * d.back();
  }
  return r;
}

}  // namespace pba
