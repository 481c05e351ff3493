#include "sim/reference_update.h"

#include <algorithm>
#include <cmath>

#include "sim/continuum.h"
#include "sim/deterministic_sum.h"

namespace pba {

ReferenceUpdate::ReferenceUpdate(const Phyxels& p, const MaterialTable& materials,
                                 const std::vector<std::size_t>& body_begin,
                                 std::vector<std::uint8_t> melts)
    : materials_(materials),
      body_begin_(body_begin),
      melts_(std::move(melts)),
      origin_(p.rest),
      origin_gradient_(p.size(), Mat3::Identity()),
      volume0_(p.volume),
      last_rebase_(body_begin.size() - 1, -INFINITY) {}

double ReferenceUpdate::min_interval(std::size_t body) const {
  const std::optional<PlasticityParams>& m = materials_[body].plasticity;
  return m ? 1.0 / m->creep : melts(body) ? kMeltInterval : 0.0;
}

std::vector<std::uint8_t> ReferenceUpdate::due(const Phyxels& p, const std::vector<Mat3>& f,
                                               double time) const {
  std::vector<std::uint8_t> flags;
  const bool plastic = !p.plastic_strain.empty(), liquid = !p.liquid_fraction.empty();
  if (!plastic && !liquid) return flags;
  bool any = false;
  std::vector<std::uint8_t> hits(body_begin_.size() - 1, 0);
  for (std::size_t b = 0; b < hits.size(); ++b) {
    const std::optional<PlasticityParams>& m = materials_[b].plasticity;
    const double flow = plastic && m ? m->flow : 0.0;
    const bool melting = liquid && melts(b);
    if (flow <= 0 && !melting) continue;
    if (time < last_rebase_[b] + min_interval(b)) continue;
    const double flow2 = flow * flow, melt2 = kMeltFlow * kMeltFlow;
    const std::ptrdiff_t first = body_begin_[b], last = body_begin_[b + 1];
    int hit = 0;
#pragma omp parallel for schedule(static) reduction(max : hit)
    for (std::ptrdiff_t i = first; i < last; ++i) {
      if (flow > 0) {
        const Mat3 grown =
            baseline_.empty() ? p.plastic_strain[i] : p.plastic_strain[i] - baseline_[i];
        if (grown.squaredNorm() > flow2) hit = 1;
      }
      // Melted phyxels have (almost) no elastic stiffness and flow freely: their strain
      // against the rest shape, weighted by the liquid fraction, is what a cooled liquid would
      // spring back by.
      if (melting && p.liquid_fraction[i] > 0) {
        Mat3 e = green_strain(f[i]);
        if (plastic) e -= p.plastic_strain[i];
        const double phi = p.liquid_fraction[i];
        if (phi * phi * e.squaredNorm() > melt2) hit = 1;
      }
    }
    hits[b] = static_cast<std::uint8_t>(hit);
    any |= hit != 0;
  }
  if (any) flags = std::move(hits);
  return flags;
}

// StVK energy density of the elastic strain e: mu |e|^2 + lambda/2 tr(e)^2.
static double stvk_density(const Mat3& e, const MaterialParams& m) {
  return strain_energy_density(e, hooke_stress(e, m.lambda(), m.mu()));
}

void ReferenceUpdate::rebase(Phyxels& p, Neighborhoods& nb, const std::vector<std::uint8_t>& bodies,
                             const std::vector<Mat3>& f, const std::vector<int>& body_k,
                             const RestStateSettings& s, double time) {
  if (p.plastic_strain.empty()) p.plastic_strain.assign(p.size(), Mat3::Zero());
  if (baseline_.empty()) baseline_.assign(p.size(), Mat3::Zero());
  if (p.rest_jacobian.empty()) p.rest_jacobian.assign(p.size(), 1.0);
  if (drift_.empty()) drift_.assign(p.size(), 0.0);
  const std::size_t first_record = records_.size();
  const std::vector<std::uint8_t> rows = rows_to_rebuild(p, nb, bodies, s.rebase_keep);
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (bodies[b]) rebase_body(p, b, f, time);
  rebuild_rest_state(p, nb, body_begin_, body_k, s, rows);
  measure_rebuilt(p, nb, first_record, rows);
}

// The rows of the flagged bodies whose neighbours may have moved relative to them by more than
// keep * h_i since the row was built; called before the rebase, while rest and position still
// differ. Bounded by the sum over rebases of max_j |u_j - u_i| (a rigid rotation counts as
// motion: a kept A_i^-1 would not turn with it). A kept row's d_ij are those of its exact
// rebuild with its neighbours' rest positions off by at most that, and its own support.
std::vector<std::uint8_t> ReferenceUpdate::rows_to_rebuild(const Phyxels& p,
                                                           const Neighborhoods& nb,
                                                           const std::vector<std::uint8_t>& bodies,
                                                           double keep) {
  std::vector<std::uint8_t> rows(p.size(), 0);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (!bodies[b]) continue;
    const std::ptrdiff_t first = body_begin_[b], last = body_begin_[b + 1];
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = first; i < last; ++i) {
      const Vec3 ui = p.position[i] - p.rest[i];
      double moved = 0;
      for (std::uint32_t e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
        const std::uint32_t j = nb.index[e];
        moved = std::max(moved, (p.position[j] - p.rest[j] - ui).squaredNorm());
      }
      drift_[i] += std::sqrt(moved);
      if (keep > 0 && drift_[i] <= keep * p.support[i]) continue;
      rows[i] = 1;
      drift_[i] = 0;
    }
  }
  return rows;
}

// Body b's phyxels: the elastic strain carried into the new frame (bounded in energy), the
// volume and J_r, the surfels' gradient, and the current positions as the rest state; then
// its record.
void ReferenceUpdate::rebase_body(Phyxels& p, std::size_t b, const std::vector<Mat3>& f,
                                  double time) {
  const MaterialParams& m = materials_[b];
  const std::ptrdiff_t first = body_begin_[b], last = body_begin_[b + 1];
  double elastic_before = 0, carried_max = 0, det_min = INFINITY, det_max = -INFINITY;
  std::size_t bounded = 0;
  std::vector<double> energy_before(last - first), energy_after(last - first);
#pragma omp parallel for schedule(static) reduction(max : elastic_before, carried_max, det_max) \
  reduction(min : det_min) reduction(+ : bounded)
  for (std::ptrdiff_t i = first; i < last; ++i) {
    const Mat3& fi = f[i];
    const double det = fi.determinant();
    const Mat3 elastic = green_strain(fi) - p.plastic_strain[i];
    elastic_before = std::max(elastic_before, elastic.norm());
    // The stress-free shape C_free = I + 2 eps_p (old frame) seen from the current one:
    // F^-T C_free F^-1 (for eps_p = 0 this is the Euler-Almansi strain, with F's rotation),
    // i.e. the elastic strain pushed forward, -F^-T eps_e F^-1.
    Mat3 carried = -elastic;
    double volume = p.volume[i];
    // A liquid keeps no shape: its current state becomes stress-free in proportion to its
    // liquid fraction (strain and volume memory). A phyxel that has begun to melt keeps its
    // volume m / rho: det F of a flowing liquid is noise, and summed over the ~100 rebases of
    // a melt it grew the volumes by 5 %.
    const double solid = p.liquid_fraction.empty() ? 1.0 : 1.0 - p.liquid_fraction[i];
    if (det > 1e-6) {
      const Mat3 inv = fi.inverse();
      carried = -(inv.transpose() * elastic * inv);
      const double jr = p.rest_jacobian[i] * det;  // the volume term remembers compression
      if (solid == 1.0) {
        volume *= det;
        p.rest_jacobian[i] = jr;
      } else {
        p.rest_jacobian[i] = std::pow(jr, solid);
      }
    }
    if (solid != 1.0) carried *= solid;
    // The push-forward is exact for the body's relaxed shape, but in compression, and where F
    // is noisy and near singular, it amplifies the strain (by F^-1 twice): the elastic energy
    // would grow through the rebase and the next rebase would amplify it again. Bound it by
    // the energy before, v_new psi(eps_p') <= v psi(eps_e).
    const double before = p.volume[i] * stvk_density(elastic, m);
    const double after = volume * stvk_density(carried, m);
    if (after > before) {
      carried *= after > 0 ? std::sqrt(before / after) : 0.0;
      ++bounded;
    }
    energy_before[i - first] = before;
    energy_after[i - first] = volume * stvk_density(carried, m);
    p.volume[i] = volume;
    p.plastic_strain[i] = carried;
    baseline_[i] = carried;
    // The surfels' gradient: melted phyxels carry them by displacement alone (as the frame
    // builder does with F), so G follows the solid part of F only.
    origin_gradient_[i] = (solid == 1.0 ? fi : Mat3(solid * fi + (1 - solid) * Mat3::Identity())) *
                          origin_gradient_[i];
    p.rest[i] = p.position[i];
    carried_max = std::max(carried_max, carried.norm());
    det_min = std::min(det_min, det), det_max = std::max(det_max, det);
  }
  RebaseRecord r;
  r.time = time;
  r.body = b;
  r.elastic_before = elastic_before;
  r.carried = carried_max;
  r.bounded = bounded;
  r.energy_before = deterministic_sum<double>(energy_before.size(),
                                              [&](std::size_t k) { return energy_before[k]; });
  r.energy_after = deterministic_sum<double>(energy_after.size(),
                                             [&](std::size_t k) { return energy_after[k]; });
  r.det_min = det_min, r.det_max = det_max;
  records_.push_back(r);
  last_rebase_[b] = time;
  ++rebases_;
}

// The rest state's side of the records from `first_record` on: rows rebuilt, supports,
// neighbour counts, nearest rest distance and the volume change since the start.
void ReferenceUpdate::measure_rebuilt(const Phyxels& p, const Neighborhoods& nb,
                                      std::size_t first_record,
                                      const std::vector<std::uint8_t>& rows) {
  for (std::size_t k = first_record; k < records_.size(); ++k) {
    RebaseRecord& r = records_[k];
    const std::size_t first = body_begin_[r.body], last = body_begin_[r.body + 1];
    r.support_min = *std::min_element(p.support.begin() + first, p.support.begin() + last);
    r.support_max = *std::max_element(p.support.begin() + first, p.support.begin() + last);
    r.neighbors_min = SIZE_MAX;
    double nearest = INFINITY, vmin = INFINITY, vmax = 0;
    for (std::size_t i = first; i < last; ++i) {
      r.rows_rebuilt += rows[i];
      const std::size_t count = nb.offset[i + 1] - nb.offset[i];
      r.neighbors_min = std::min(r.neighbors_min, count);
      r.neighbors_max = std::max(r.neighbors_max, count);
      for (std::uint32_t e = nb.offset[i]; e < nb.offset[i + 1]; ++e)
        nearest = std::min(nearest, (p.rest[nb.index[e]] - p.rest[i]).norm());
      vmin = std::min(vmin, p.volume[i] / volume0_[i]),
      vmax = std::max(vmax, p.volume[i] / volume0_[i]);
    }
    r.nearest_min = nearest, r.volume_min = vmin, r.volume_max = vmax;
    rebuilt_ += r.rows_rebuilt;
  }
}

std::vector<Mat3> ReferenceUpdate::origin_gradients(const std::vector<Mat3>& f) const {
  std::vector<Mat3> out(f.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(f.size()); ++i)
    out[i] = f[i] * origin_gradient_[i];
  return out;
}

}  // namespace pba
