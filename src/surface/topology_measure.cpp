#include "surface/topology_measure.h"

#include <Eigen/Eigenvalues>
#include <cstdlib>

#include "sim/kernel.h"

namespace pba {

std::vector<NeighborhoodShape> neighborhood_shapes(const PointHash& hash,
                                                   const std::vector<double>& radius) {
  const std::size_t n = hash.size();
  std::vector<NeighborhoodShape> out(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    const Vec3& x = hash.point(i);
    const double h2 = radius[i] * radius[i];
    double w_sum = 0;
    Vec3 m1 = Vec3::Zero();
    Mat3 m2 = Mat3::Zero();
    // Moments relative to x (well conditioned).
    hash.for_each_within(x, radius[i], [&](std::uint32_t j, double d2) {
      const double t = 1.0 - d2 / h2;
      const double w = poly6_falloff(t);
      const Vec3 r = hash.point(j) - x;
      w_sum += w;
      m1 += w * r;
      m2 += w * r * r.transpose();
    });
    NeighborhoodShape& s = out[i];
    const Vec3 mean = m1 / w_sum;
    const Mat3 cov = m2 / w_sum - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Mat3> eig;
    eig.computeDirect(cov, Eigen::EigenvaluesOnly);
    const Vec3 l = eig.eigenvalues();  // ascending
    s.isotropy = l[2] > 0 ? std::max(0.0, l[0]) / l[2] : 0.0;
    s.planarity = l[2] > 0 ? std::max(0.0, l[1]) / l[2] : 0.0;
    const double len = mean.norm();
    if (len > 0) s.outward = -mean / len;
  }
  return out;
}

}  // namespace pba
