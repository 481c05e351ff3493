#include "sim/body_contact.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pba {

namespace {
using Index = std::ptrdiff_t;
constexpr std::int64_t kBias = 1 << 20;  // cell coordinates fit 21 bits each

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x + kBias) << 42) |
         (static_cast<std::uint64_t>(y + kBias) << 21) | static_cast<std::uint64_t>(z + kBias);
}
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
  cell_ = 2 * rmax;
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

void BodyContact::build_hash(const Phyxels& p) {
  const std::size_t n = p.size();
  key_.resize(n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < static_cast<Index>(n); ++i) {
    const Vec3 c = (p.position[i] / cell_).array().floor();
    key_[i] = pack(static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()),
                   static_cast<std::int64_t>(c.z()));
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key_[a] != key_[b] ? key_[a] < key_[b] : a < b;
  });
  sorted_keys_.resize(n);
  for (std::size_t k = 0; k < n; ++k) sorted_keys_[k] = key_[order_[k]];
}

void BodyContact::add_forces(const Phyxels& p, double dt, std::span<Vec3> force) {
  build_hash(p);
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < static_cast<Index>(n); ++i) {
    const Vec3 c = (p.position[i] / cell_).array().floor();
    Vec3 f = Vec3::Zero();
    // z is the lowest field of the key, so the cells dz = -1, 0, 1 of one (dx, dy) column are
    // one contiguous run of the sorted keys: one search per column, same visiting order.
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const std::int64_t cx = static_cast<std::int64_t>(c.x()) + dx;
        const std::int64_t cy = static_cast<std::int64_t>(c.y()) + dy;
        const std::int64_t cz = static_cast<std::int64_t>(c.z());
        const std::uint64_t first = pack(cx, cy, cz - 1), last = pack(cx, cy, cz + 1);
        auto lo = std::lower_bound(sorted_keys_.begin(), sorted_keys_.end(), first);
        for (auto it = lo; it != sorted_keys_.end() && *it <= last; ++it) {
          const std::size_t j = order_[it - sorted_keys_.begin()];
          if (p.body[j] == p.body[i] && self_contact_.empty()) continue;
          const Vec3 d = p.position[i] - p.position[j];
          const double reach = radius_[i] + radius_[j];
          const double dist2 = d.squaredNorm();
          if (dist2 >= reach * reach || dist2 == 0) continue;
          if (p.body[j] == p.body[i] && skip_same_body(p, i, j)) continue;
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
      }
    force[i] += f;
  }
}

}  // namespace pba
