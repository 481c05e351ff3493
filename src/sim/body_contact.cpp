#include "sim/body_contact.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pba {

namespace {
using Index = std::ptrdiff_t;
}  // namespace

BodyContact::BodyContact(const Phyxels& p, const Neighborhoods& nb, double friction,
                         std::vector<std::uint8_t> self_contact)
    : nb_(nb), self_contact_(std::move(self_contact)), friction_(friction) {
  update_radii(p);
}

void BodyContact::update_radii(const Phyxels& p) {
  std::vector<double> r(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) r[i] = contact_radius(p, i);
  update_radii(r);
}

void BodyContact::update_radii(std::span<const double> radius) {
  radius_.assign(radius.begin(), radius.end());
  double rmax = 0;
  for (double r : radius_) rmax = std::max(rmax, r);
  skin_ = kSkin * 2 * rmax;
  stale_ = true;  // also called after a reference update: new rest neighbours
}

bool BodyContact::skip_same_body(const Phyxels& p, std::size_t i, std::size_t j) const {
  const std::size_t b = p.body[i];
  if (b >= self_contact_.size() || !self_contact_[b]) return true;
  const auto holds = [&](std::size_t a, std::size_t c) {
    const auto first = nb_.index.begin() + nb_.offset[a],
               last = nb_.index.begin() + nb_.offset[a + 1];
    return std::binary_search(first, last, static_cast<std::uint32_t>(c));
  };
  return holds(i, j) || holds(j, i);
}

// Which phyxels can be in a pair: every phyxel of a body with self-contact, and those of the
// other bodies within `margin` of another body's bounding box (a phyxel farther than that is
// farther than `margin` from each phyxel of the other bodies, and no same-body pair of it counts).
std::vector<std::uint32_t> BodyContact::participants(const Phyxels& p, double margin) const {
  const std::size_t n = p.size();
  std::size_t bodies = 0;
  for (std::uint16_t b : p.body) bodies = std::max<std::size_t>(bodies, b + 1u);
  std::vector<Vec3> lo(bodies, Vec3::Constant(INFINITY)), hi(bodies, Vec3::Constant(-INFINITY));
  for (std::size_t i = 0; i < n; ++i) {
    lo[p.body[i]] = lo[p.body[i]].cwiseMin(p.position[i]);
    hi[p.body[i]] = hi[p.body[i]].cwiseMax(p.position[i]);
  }
  for (std::size_t b = 0; b < bodies; ++b) lo[b].array() -= margin, hi[b].array() += margin;
  const auto reaches = [&](std::size_t i) {
    const std::size_t a = p.body[i];
    if (a < self_contact_.size() && self_contact_[a]) return true;
    for (std::size_t b = 0; b < bodies; ++b)
      if (b != a && (p.position[i].array() >= lo[b].array()).all() &&
          (p.position[i].array() <= hi[b].array()).all())
        return true;
    return false;
  };
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < n; ++i)
    if (reaches(i)) ids.push_back(static_cast<std::uint32_t>(i));
  return ids;
}

// Candidates: pairs closer than r_i + r_j + skin that may touch (symmetric in i and j). The
// distance is tested before the (costlier) rest-neighbour test. The hash holds only the
// phyxels that can be in a pair; their rows keep ascending order (ids ascend).
void BodyContact::rebuild(const Phyxels& p) {
  double rmax = 0;
  for (double r : radius_) rmax = std::max(rmax, r);
  const double cell = 2 * rmax + skin_;
  const std::vector<std::uint32_t> ids = participants(p, cell + skin_);
  std::vector<Vec3> points(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) points[k] = p.position[ids[k]];
  hash_.build(points, cell);
  NeighborList local;
  hash_.pair_lists(
      [&](std::size_t a, std::size_t b) {
        const std::size_t i = ids[a], j = ids[b];
        if (p.body[i] == p.body[j] && self_contact_.empty()) return false;
        const double reach = radius_[i] + radius_[j] + skin_;
        if ((p.position[j] - p.position[i]).squaredNorm() >= reach * reach) return false;
        return p.body[i] != p.body[j] || !skip_same_body(p, i, j);
      },
      local);
  const std::size_t n = p.size();
  candidates_.offset.assign(n + 1, 0);
  for (std::size_t k = 0; k < ids.size(); ++k)
    candidates_.offset[ids[k] + 1] = local.offset[k + 1] - local.offset[k];
  for (std::size_t i = 0; i < n; ++i) candidates_.offset[i + 1] += candidates_.offset[i];
  candidates_.index.resize(local.index.size());
  for (std::size_t e = 0; e < local.index.size(); ++e) candidates_.index[e] = ids[local.index[e]];
  built_at_ = p.position;
  stale_ = false;
  ++rebuilds_;
}

// Whether a pair may have come within reach since the last build without being listed: its
// distance changed by at most |u_i - u_j| <= 2 max_k |u_k - t| for the displacements u since the
// build and any common t, here 0 and the middle of the displacements' box (so phyxels that
// move together, as falling bodies do, keep their lists).
bool BodyContact::moved_half_skin(const Phyxels& p) const {
  const Index n = static_cast<Index>(p.size());
  double lx = INFINITY, ly = INFINITY, lz = INFINITY, hx = -INFINITY, hy = -INFINITY,
         hz = -INFINITY, moved2 = 0;
#pragma omp parallel for schedule(static) reduction(min                         \
                                                    : lx, ly, lz) reduction(max \
                                                                            : hx, hy, hz, moved2)
  for (Index i = 0; i < n; ++i) {
    const Vec3 u = p.position[i] - built_at_[i];
    lx = std::min(lx, u.x()), ly = std::min(ly, u.y()), lz = std::min(lz, u.z());
    hx = std::max(hx, u.x()), hy = std::max(hy, u.y()), hz = std::max(hz, u.z());
    moved2 = std::max(moved2, u.squaredNorm());
  }
  if (4 * moved2 < skin_ * skin_) return false;

  const Vec3 t(0.5 * (lx + hx), 0.5 * (ly + hy), 0.5 * (lz + hz));
  double spread2 = 0;
#pragma omp parallel for schedule(static) reduction(max : spread2)
  for (Index i = 0; i < n; ++i)
    spread2 = std::max(spread2, (p.position[i] - built_at_[i] - t).squaredNorm());
  return 4 * spread2 >= skin_ * skin_;
}

void BodyContact::add_forces(const Phyxels& p, double dt, std::span<Vec3> force) {
  const Index n = static_cast<Index>(p.size());
  if (stale_ || moved_half_skin(p)) rebuild(p);
  const NeighborList& c = candidates_;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    Vec3 f = Vec3::Zero();
    for (std::uint32_t e = c.offset[i]; e < c.offset[i + 1]; ++e) {
      const std::size_t j = c.index[e];
      const Vec3 d = p.position[i] - p.position[j];
      const double reach = radius_[i] + radius_[j];
      const double dist2 = d.squaredNorm();
      if (dist2 >= reach * reach || dist2 == 0) continue;
      const double dist = std::sqrt(dist2);
      const Vec3 nrm = d / dist;
      // Symmetric in i and j, so f_ij = -f_ji exactly.
      const double m = std::min(p.mass[i], p.mass[j]);
      const double k = m * 0.25 / (dt * dt);
      const double c_damp = 0.5 * std::sqrt(k * m);
      const Vec3 dv = p.velocity[i] - p.velocity[j];
      const double vn = dv.dot(nrm);
      const double fn = std::max(0.0, k * (reach - dist) - c_damp * vn);
      const Vec3 vt = dv - vn * nrm;
      const double vt_len = vt.norm();
      Vec3 ft = Vec3::Zero();
      if (vt_len > 0) ft = -std::min(friction_ * fn, c_damp * vt_len) * (vt / vt_len);
      f += fn * nrm + ft;
    }
    force[i] += f;
  }
}

}  // namespace pba
