#include "sim/clamp_mirror.h"

#include <Eigen/Eigenvalues>

#include "sim/kernel.h"
#include "util/point_index.h"

namespace pba {

namespace {
using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;

// Linear MLS interpolation weights at y from the free phyxels within radius h: phi_k =
// w_k p_k^T M^-1 e_0 with p = (1, (x_k - y) / h), w = (1 - r^2/h^2)^3, M = sum w p p^T, so
// sum phi_k = 1 and sum phi_k x_k = y. False if M is (nearly) singular.
bool interpolation_weights(std::span<const Vec3> rest, const std::vector<std::uint32_t>& near,
                           const Vec3& y, double h, std::vector<double>& phi) {
  Mat4 m = Mat4::Zero();
  std::vector<Vec4> p(near.size());
  std::vector<double> w(near.size());
  for (std::size_t k = 0; k < near.size(); ++k) {
    const Vec3 s = (rest[near[k]] - y) / h;
    const double t = 1 - s.squaredNorm();
    w[k] = poly6_falloff(t);
    p[k] << 1, s.x(), s.y(), s.z();
    m += w[k] * p[k] * p[k].transpose();
  }
  Eigen::SelfAdjointEigenSolver<Mat4> eig(m);
  if (!(eig.eigenvalues()[0] > 1e-6 * eig.eigenvalues()[3])) return false;
  const Vec4 a = m.inverse().col(0);
  phi.resize(near.size());
  for (std::size_t k = 0; k < near.size(); ++k) phi[k] = w[k] * p[k].dot(a);
  return true;
}
}  // namespace

ClampGhosts clamp_ghosts(std::span<const Vec3> rest, std::span<const std::uint8_t> pinned,
                         const Vec3& point, const Vec3& normal, double spacing) {
  ClampGhosts out;
  PointIndex index(rest);
  std::vector<std::uint32_t> near, free;
  std::vector<double> phi;
  for (std::size_t g = 0; g < rest.size(); ++g) {
    if (!pinned[g]) continue;
    const double d = (rest[g] - point).dot(normal);
    if (d >= 0) continue;
    const Vec3 image = rest[g] - 2 * d * normal;
    index.within(image, 1e-6 * spacing, g, near);
    free.clear();
    for (std::uint32_t j : near)
      if (!pinned[j]) free.push_back(j);
    if (!free.empty()) {  // the image is a phyxel
      out.ghost.push_back(static_cast<std::uint32_t>(g));
      out.source.push_back(free.front());
      out.weight.push_back(1.0);
      out.offset.push_back(static_cast<std::uint32_t>(out.source.size()));
      continue;
    }
    double h = 1.6 * spacing;
    for (int attempt = 0; attempt < 4; ++attempt, h *= 1.3) {
      index.within(image, h, g, near);
      free.clear();
      for (std::uint32_t j : near)
        if (!pinned[j]) free.push_back(j);
      if (free.size() >= 4 && interpolation_weights(rest, free, image, h, phi)) {
        out.ghost.push_back(static_cast<std::uint32_t>(g));
        for (std::size_t k = 0; k < free.size(); ++k)
          if (phi[k] != 0) out.source.push_back(free[k]), out.weight.push_back(phi[k]);
        out.offset.push_back(static_cast<std::uint32_t>(out.source.size()));
        break;
      }
    }
  }
  return out;
}

}  // namespace pba
