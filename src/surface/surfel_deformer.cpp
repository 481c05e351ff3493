#include "surface/surfel_deformer.h"

#include <algorithm>
#include <span>

#include "sim/kernel.h"
#include "sim/point_index.h"
#include "util/error.h"

namespace pba {

SurfelDeformer::SurfelDeformer(const Phyxels& p, const std::vector<std::size_t>& body_begin,
                               const Surfels& surfels, int neighbors) {
  const std::size_t n = surfels.size();
  std::vector<std::vector<std::pair<std::uint32_t, double>>> rows(n);
  for (std::size_t b = 0; b + 1 < body_begin.size(); ++b) {
    const std::size_t first = body_begin[b], last = body_begin[b + 1];
    std::span<const Vec3> pts(p.rest.data() + first, last - first);
    PointIndex index(pts);
    // Largest support of the body bounds the search radius.
    double hmax = 0;
    for (std::size_t j = first; j < last; ++j) hmax = std::max(hmax, p.support[j]);
#pragma omp parallel for schedule(dynamic, 256)
    for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s) {
      if (surfels.body[s] != b) continue;
      std::vector<std::uint32_t> near;
      index.within(surfels.center[s], hmax, SIZE_MAX, near);
      auto& row = rows[s];
      for (std::uint32_t lj : near) {
        const std::size_t j = first + lj;
        const double w = poly6_kernel((surfels.center[s] - p.rest[j]).squaredNorm(), p.support[j]);
        if (w > 0) row.emplace_back(static_cast<std::uint32_t>(j), w);
      }
      // Keep the strongest `neighbors` weights, in index order (deterministic).
      if (static_cast<int>(row.size()) > neighbors) {
        std::nth_element(row.begin(), row.begin() + neighbors, row.end(), [](auto& a, auto& c) {
          return a.second > c.second || (a.second == c.second && a.first < c.first);
        });
        row.resize(neighbors);
      }
      if (row.empty()) {  // outside every support (thin mesh feature): follow the nearest phyxel
        std::uint32_t best = 0;
        double bd = INFINITY;
        for (std::size_t j = first; j < last; ++j) {
          const double d = (surfels.center[s] - p.rest[j]).squaredNorm();
          if (d < bd) bd = d, best = static_cast<std::uint32_t>(j);
        }
        row.emplace_back(best, 1.0);
      }
      std::sort(row.begin(), row.end());
    }
  }
  offset_.assign(n + 1, 0);
  for (std::size_t s = 0; s < n; ++s) offset_[s + 1] = offset_[s] + rows[s].size();
  phyxel_.resize(offset_[n]);
  weight_.resize(offset_[n]);
  for (std::size_t s = 0; s < n; ++s) {
    double sum = 0;
    for (const auto& [j, w] : rows[s]) sum += w;
    for (std::size_t k = 0; k < rows[s].size(); ++k) {
      phyxel_[offset_[s] + k] = rows[s][k].first;
      weight_[offset_[s] + k] = rows[s][k].second / sum;
    }
  }
}

void SurfelDeformer::deform(const Phyxels& p, const std::vector<Mat3>& gradients,
                            const Surfels& surfels, DeformedSurfels& out) const {
  deform(p, p.rest, gradients, surfels, out);
}

void SurfelDeformer::deform(const Phyxels& p, const std::vector<Vec3>& rest,
                            const std::vector<Mat3>& gradients, const Surfels& surfels,
                            DeformedSurfels& out) const {
  const std::size_t n = surfels.size();
  PBA_CHECK_EQ(gradients.size(), p.size());
  out.center.resize(n);
  out.axis_u.resize(n);
  out.axis_v.resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < static_cast<std::ptrdiff_t>(n); ++s) {
    Vec3 u = Vec3::Zero();
    Mat3 f = Mat3::Zero();
    for (std::uint32_t k = offset_[s]; k < offset_[s + 1]; ++k) {
      const std::size_t j = phyxel_[k];
      const Mat3& fj = gradients[j];
      const Vec3 uj = p.position[j] - rest[j];
      // First order: u_j + (F_j - I)(m_s - x_j), exact for affine motion.
      u += weight_[k] * (uj + (fj - Mat3::Identity()) * (surfels.center[s] - rest[j]));
      f += weight_[k] * fj;
    }
    out.center[s] = surfels.center[s] + u;
    out.axis_u[s] = f * surfels.axis_u[s];
    out.axis_v[s] = f * surfels.axis_v[s];
  }
}

}  // namespace pba
