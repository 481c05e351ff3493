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

// Candidates: pairs closer than r_i + r_j + skin that may touch (symmetric in i and j). The
// distance is tested before the (costlier) rest-neighbour test.
void BodyContact::rebuild(const Phyxels& p) {
  double rmax = 0;
  for (double r : radius_) rmax = std::max(rmax, r);
  hash_.build(p.position, 2 * rmax + skin_);
  hash_.pair_lists(
      [&](std::size_t i, std::size_t j) {
        if (p.body[i] == p.body[j] && self_contact_.empty()) return false;
        const double reach = radius_[i] + radius_[j] + skin_;
        if ((p.position[j] - p.position[i]).squaredNorm() >= reach * reach) return false;
        return p.body[i] != p.body[j] || !skip_same_body(p, i, j);
      },
      candidates_);
  built_at_ = p.position;
  stale_ = false;
  ++rebuilds_;
}

void BodyContact::add_forces(const Phyxels& p, double dt, std::span<Vec3> force) {
  const Index n = static_cast<Index>(p.size());
  if (!stale_) {
    double moved2 = 0;
#pragma omp parallel for schedule(static) reduction(max : moved2)
    for (Index i = 0; i < n; ++i)
      moved2 = std::max(moved2, (p.position[i] - built_at_[i]).squaredNorm());
    stale_ = 4 * moved2 >= skin_ * skin_;
  }
  if (stale_) rebuild(p);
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
