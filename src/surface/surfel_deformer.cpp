#include "surface/surfel_deformer.h"

#include <algorithm>
#include <span>

#include "sim/kernel.h"
#include "util/error.h"
#include "util/point_index.h"

namespace pba {

SurfelDeformer::SurfelDeformer(const Phyxels& p, const std::vector<std::size_t>& body_begin,
                               const Surfels& surfels) {
  const std::size_t n = surfels.size();
  row_.resize(n);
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
      std::vector<std::pair<std::uint32_t, double>> row;
      for (std::uint32_t lj : near) {
        const std::size_t j = first + lj;
        const double w = poly6_kernel((surfels.center[s] - p.rest[j]).squaredNorm(), p.support[j]);
        if (w > 0) row.emplace_back(static_cast<std::uint32_t>(j), w);
      }
      // Outside every support (thin mesh feature): follow the nearest phyxel.
      row_[s] = make_binding_row(row, [&] {
        std::uint32_t best = 0;
        double bd = INFINITY;
        for (std::size_t j = first; j < last; ++j) {
          const double d = (surfels.center[s] - p.rest[j]).squaredNorm();
          if (d < bd) bd = d, best = static_cast<std::uint32_t>(j);
        }
        return best;
      });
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
    Vec3 u;
    Mat3 f;
    bound_displacement(row_[s], p, rest, gradients, surfels.center[s], &u, &f);
    out.center[s] = surfels.center[s] + u;
    out.axis_u[s] = f * surfels.axis_u[s];
    out.axis_v[s] = f * surfels.axis_v[s];
  }
}

}  // namespace pba
