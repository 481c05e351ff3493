#include "sim/internal_forces.h"

#include "sim/continuum.h"
#include "sim/deterministic_sum.h"

namespace pba {

namespace {
using Index = std::ptrdiff_t;

// Hourglass (zero-energy mode) penalty on edge e of phyxel i: the bond's deviation from the
// affine prediction, e_ij = x_ij - F_i X_ij, weighted by w_ij / |X_ij|^2. Returns the direct
// gradient coefficient c = k v_i w_hat / |X|^2 (so dU/dx_j = c e_ij) and e_ij.
struct HourglassEdge {
  Vec3 error;
  double coeff;
};
inline HourglassEdge hourglass_edge(const Phyxels& p, const Neighborhoods& nb, const Mat3& f,
                                    double k, std::size_t i, std::size_t e) {
  const std::size_t j = nb.index[e];
  const Vec3 rest = p.rest[j] - p.rest[i];
  const Vec3 cur = p.position[j] - p.position[i];
  return {cur - f * rest, k * p.volume[i] * nb.weight[e] / rest.squaredNorm()};
}
}  // namespace

InternalForces::InternalForces(const Phyxels& p, const Neighborhoods& nb,
                               std::vector<MaterialParams> materials)
    : nb_(nb), materials_(std::move(materials)) {
  for (const MaterialParams& m : materials_) {
    has_volume_ |= m.volume_stiffness > 0;
    has_hourglass_ |= m.hourglass > 0;
    has_damping_ |= m.damping > 0;
  }
  f_.assign(p.size(), Mat3::Identity());
  pv_.assign(p.size(), Mat3::Zero());
  self_.assign(p.size(), Vec3::Zero());
}

// F_i = I + sum_j (u_j - u_i) d_ij^T (displacement form: stays I in directions a regularised
// A^-1 cannot resolve).
Mat3 InternalForces::gradient(const Phyxels& p, std::size_t i) const {
  Mat3 f = Mat3::Identity();
  const Vec3 ui = p.position[i] - p.rest[i];
  for (std::uint32_t e = nb_.offset[i]; e < nb_.offset[i + 1]; ++e) {
    const std::size_t j = nb_.index[e];
    f.noalias() += (p.position[j] - p.rest[j] - ui) * nb_.d[e].transpose();
  }
  return f;
}

Mat3 InternalForces::rate(const Phyxels& p, std::span<const Vec3> v, std::size_t i) const {
  Mat3 fdot = Mat3::Zero();
  for (std::uint32_t e = nb_.offset[i]; e < nb_.offset[i + 1]; ++e)
    fdot.noalias() += (v[nb_.index[e]] - v[i]) * nb_.d[e].transpose();
  (void)p;
  return fdot;
}

void InternalForces::compute(const Phyxels& p, std::span<Vec3> force) {
  const Index n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const MaterialParams& m = materials_[p.body[i]];
    const Mat3 f = gradient(p, i);
    const Mat3 strain = green_strain(f);
    Mat3 piola = f * hooke_stress(strain, m.lambda(), m.mu());
    if (m.volume_stiffness > 0) piola += m.volume_stiffness * (f.determinant() - 1.0) * cofactor(f);
    Mat3 pv = p.volume[i] * piola;
    Vec3 self = Vec3::Zero();
    if (m.hourglass > 0) {
      const double k = m.hourglass * m.young;
      Mat3 q = Mat3::Zero();
      for (std::uint32_t e = nb_.offset[i]; e < nb_.offset[i + 1]; ++e) {
        const HourglassEdge h = hourglass_edge(p, nb_, f, k, i, e);
        const Vec3 g = h.coeff * h.error;
        q.noalias() -= g * (p.rest[nb_.index[e]] - p.rest[i]).transpose();
        self += g;
      }
      pv += q;
    }
    for (std::uint32_t e = nb_.offset[i]; e < nb_.offset[i + 1]; ++e) self += pv * nb_.d[e];
    f_[i] = f;
    pv_[i] = pv;
    self_[i] = self;
  }
  gather(p, force, has_hourglass_);
}

void InternalForces::viscous(const Phyxels& p, std::span<const Vec3> v, std::span<Vec3> force) {
  const Index n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const MaterialParams& m = materials_[p.body[i]];
    const Mat3& f = f_[i];
    const Mat3 fdot = rate(p, v, i);
    const Mat3 strain_rate = 0.5 * (f.transpose() * fdot + fdot.transpose() * f);
    const Mat3 pv = p.volume[i] * m.damping * (f * hooke_stress(strain_rate, m.lambda(), m.mu()));
    Vec3 self = Vec3::Zero();
    for (std::uint32_t e = nb_.offset[i]; e < nb_.offset[i + 1]; ++e) self += pv * nb_.d[e];
    pv_[i] = pv;
    self_[i] = self;
  }
  gather(p, force, false);
}

// force_j = self_j - sum over edges (i -> j) of [Pv_i d_ij + hourglass direct term], where
// self_i = sum_j [Pv_i d_ij + direct term] (d_ii = -sum_j d_ij), so sum_j force_j = 0 exactly.
void InternalForces::gather(const Phyxels& p, std::span<Vec3> force, bool with_hourglass) const {
  const Index n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index j = 0; j < n; ++j) {
    Vec3 f = self_[j];
    for (std::uint32_t r = nb_.reverse_offset[j]; r < nb_.reverse_offset[j + 1]; ++r) {
      const std::uint32_t e = nb_.reverse_edge[r];
      const std::size_t i = nb_.source[e];
      f -= pv_[i] * nb_.d[e];
      if (with_hourglass) {
        const MaterialParams& m = materials_[p.body[i]];
        if (m.hourglass > 0) {
          const HourglassEdge h = hourglass_edge(p, nb_, f_[i], m.hourglass * m.young, i, e);
          f -= h.coeff * h.error;
        }
      }
    }
    force[j] = f;
  }
}

EnergyParts InternalForces::energy(const Phyxels& p) const {
  return deterministic_sum<EnergyParts>(p.size(), [&](std::size_t i) {
    const MaterialParams& m = materials_[p.body[i]];
    const Mat3 f = gradient(p, i);
    const Mat3 strain = green_strain(f);
    EnergyParts u;
    u.elastic =
        p.volume[i] * strain_energy_density(strain, hooke_stress(strain, m.lambda(), m.mu()));
    if (m.volume_stiffness > 0) {
      const double dj = f.determinant() - 1.0;
      u.volume = p.volume[i] * 0.5 * m.volume_stiffness * dj * dj;
    }
    if (m.hourglass > 0) {
      const double k = m.hourglass * m.young;
      for (std::uint32_t e = nb_.offset[i]; e < nb_.offset[i + 1]; ++e) {
        const HourglassEdge h = hourglass_edge(p, nb_, f, k, i, e);
        u.hourglass += 0.5 * h.coeff * h.error.squaredNorm();
      }
    }
    return u;
  });
}

std::vector<Mat3> InternalForces::deformation_gradients(const Phyxels& p) const {
  std::vector<Mat3> out(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < static_cast<Index>(p.size()); ++i) out[i] = gradient(p, i);
  return out;
}

}  // namespace pba
