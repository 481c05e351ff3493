#include "sim/reference_update.h"

#include "sim/continuum.h"

namespace pba {

ReferenceUpdate::ReferenceUpdate(const Phyxels& p, const std::vector<MaterialParams>& materials,
                                 const std::vector<std::size_t>& body_begin)
    : materials_(materials),
      body_begin_(body_begin),
      origin_(p.rest),
      origin_gradient_(p.size(), Mat3::Identity()) {}

std::vector<std::uint8_t> ReferenceUpdate::due(const Phyxels& p) const {
  std::vector<std::uint8_t> flags;
  if (p.plastic_strain.empty()) return flags;
  bool any = false;
  std::vector<std::uint8_t> f(body_begin_.size() - 1, 0);
  for (std::size_t b = 0; b < f.size(); ++b) {
    const double flow = materials_[b].plasticity.flow;
    if (flow <= 0) continue;
    const double flow2 = flow * flow;
    const std::ptrdiff_t first = body_begin_[b], last = body_begin_[b + 1];
    int hit = 0;
#pragma omp parallel for schedule(static) reduction(max : hit)
    for (std::ptrdiff_t i = first; i < last; ++i) {
      const Mat3 grown =
          baseline_.empty() ? p.plastic_strain[i] : p.plastic_strain[i] - baseline_[i];
      if (grown.squaredNorm() > flow2) hit = 1;
    }
    f[b] = static_cast<std::uint8_t>(hit);
    any |= hit != 0;
  }
  if (any) flags = std::move(f);
  return flags;
}

void ReferenceUpdate::rebase(Phyxels& p, Neighborhoods& nb, const std::vector<std::uint8_t>& bodies,
                             const std::vector<Mat3>& f, const std::vector<int>& body_k,
                             const RestStateSettings& s) {
  if (p.plastic_strain.empty()) p.plastic_strain.assign(p.size(), Mat3::Zero());
  if (baseline_.empty()) baseline_.assign(p.size(), Mat3::Zero());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (!bodies[b]) continue;
    const std::ptrdiff_t first = body_begin_[b], last = body_begin_[b + 1];
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = first; i < last; ++i) {
      const Mat3& fi = f[i];
      const double det = fi.determinant();
      // The stress-free shape C_free = I + 2 eps_p (old frame) seen from the current one:
      // F^-T C_free F^-1 (for eps_p = 0 this is the Euler-Almansi strain, with F's rotation).
      Mat3 carried = p.plastic_strain[i];
      if (det > 1e-6) {
        const Mat3 inv = fi.inverse();
        const Mat3 c_free = Mat3::Identity() + 2.0 * p.plastic_strain[i];
        carried = 0.5 * (inv.transpose() * c_free * inv - Mat3::Identity());
        p.volume[i] *= det;
      }
      p.plastic_strain[i] = carried;
      baseline_[i] = carried;
      origin_gradient_[i] = fi * origin_gradient_[i];
      p.rest[i] = p.position[i];
    }
    ++rebases_;
    rebuilt_ += last - first;
  }
  rebuild_rest_state(p, nb, body_begin_, body_k, s, bodies);
}

std::vector<Mat3> ReferenceUpdate::origin_gradients(const std::vector<Mat3>& f) const {
  std::vector<Mat3> out(f.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(f.size()); ++i)
    out[i] = f[i] * origin_gradient_[i];
  return out;
}

}  // namespace pba
