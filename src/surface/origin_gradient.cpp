#include "surface/origin_gradient.h"

#include "sim/mls.h"
#include "util/error.h"

namespace pba {

OriginGradient::OriginGradient(const Phyxels& p, const Neighborhoods& nb)
    : origin_(p.rest),
      offset_(nb.offset),
      index_(nb.index),
      weight_(nb.index.size()),
      self_weight_(p.size()),
      d_(nb.index.size()) {
  PBA_CHECK_EQ(offset_.size(), p.size() + 1);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(p.size()); ++i)
    for (std::uint32_t e = offset_[i]; e < offset_[i + 1]; ++e) {
      // The simulator's rows, second-order ones included (one-sided at the surface, where a
      // linear fit of a bend is biased by h times the curvature).
      d_[e] = nb.mls_vector(p.rest, p.support, i, index_[e]);
      const double h2 = p.support[i] * p.support[i];
      weight_[e] = Neighborhoods::kernel_shape((p.rest[index_[e]] - p.rest[i]).squaredNorm(), h2);
      self_weight_[i] = Neighborhoods::kernel_shape(0, h2);
      if (nb.quadratic_row[i] != Neighborhoods::kNoQuadratic) {
        const Vec3 x = p.rest[index_[e]] - p.rest[i];
        const double w = Neighborhoods::kernel_shape(x.squaredNorm(), p.support[i] * p.support[i]);
        d_[e] += nb.quadratic[nb.quadratic_row[i]] * (w * quadratic_monomials(x));
      }
    }
}

void OriginGradient::compute(const Phyxels& p, const std::vector<std::uint8_t>& bodies,
                             const std::vector<Mat3>& fallback, std::vector<Mat3>& out) {
  PBA_CHECK_EQ(p.size(), origin_.size());
  PBA_CHECK_EQ(fallback.size(), origin_.size());
  std::vector<Mat3>& raw = scratch_;
  raw.resize(origin_.size());
  out.resize(origin_.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(origin_.size()); ++i) {
    const std::size_t b = p.body[i];
    if (b >= bodies.size() || !bodies[b]) {
      raw[i] = fallback[i];
      continue;
    }
    const Vec3 ui = p.position[i] - origin_[i];
    Mat3 g = Mat3::Identity();
    for (std::uint32_t e = offset_[i]; e < offset_[i + 1]; ++e) {
      const std::size_t j = index_[e];
      g.noalias() += (p.position[j] - origin_[j] - ui) * d_[e].transpose();
    }
    raw[i] = g;
  }
  // One smoothing pass over the same rows: the particle noise of F, which the first-order
  // surfel term turns into jagged edges, averages out; a constant F is kept.
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(origin_.size()); ++i) {
    const std::size_t b = p.body[i];
    if (b >= bodies.size() || !bodies[b]) {
      out[i] = raw[i];
      continue;
    }
    Mat3 sum = self_weight_[i] * raw[i];
    double w = self_weight_[i];
    for (std::uint32_t e = offset_[i]; e < offset_[i + 1]; ++e)
      sum += weight_[e] * raw[index_[e]], w += weight_[e];
    out[i] = sum / w;
  }
}

}  // namespace pba
