#include "sim/internal_forces.h"

#include "sim/capacity.h"
#include "sim/continuum.h"
#include "sim/deterministic_sum.h"
#include "sim/mls.h"

namespace pba {

namespace {
using Index = std::ptrdiff_t;

// Hourglass (zero-energy mode) penalty on the bond i -> j: the bond's deviation from the
// affine prediction, e_ij = x_ij - F_i X_ij, weighted by w_ij / sum_j w_ij / |X_ij|^2. Returns
// the direct gradient coefficient c = k v_i w_hat / |X|^2 (so dU/dx_j = c e_ij) and e_ij.
struct HourglassEdge {
  Vec3 error;
  double coeff;
};
constexpr double kMinHourglassBond = 0.3;
// `field` is the positions (elastic term) or the velocities with f = dF/dt (its viscous
// counterpart: the error is linear in the displacements, so its rate has the same form).
// `shape` is w~_ij when the caller has it (the gather), else negative.
inline HourglassEdge hourglass_edge(const Phyxels& p, const Neighborhoods& nb, const Mat3& f,
                                    double k, std::size_t i, std::size_t j,
                                    std::span<const Vec3> field, double shape = -1) {
  const Vec3 rest = p.rest[j] - p.rest[i];
  const Vec3 cur = field[j] - field[i];
  const double r2 = rest.squaredNorm();
  if (shape < 0) shape = Neighborhoods::kernel_shape(r2, p.support[i] * p.support[i]);
  const double w = shape * nb.weight_scale[i];
  // Bonds shorter than kMinHourglassBond r_bar weigh as if that long: after reference updates
  // two phyxels can come to rest almost on top of each other, and 1 / |X|^2 made that bond
  // stiffer without bound (omega_max 45x in plastic_bar). Never binds on the initial lattices
  // (jitter <= 0.3 keeps every pair >= 0.4 spacings = 0.32 r_bar apart).
  const double floor =
      kMinHourglassBond * kMinHourglassBond * p.mean_spacing[i] * p.mean_spacing[i];
  return {cur - f * rest, k * p.volume[i] * w / std::max(r2, floor)};
}

// The hourglass terms of row i: the direct forces sum_j c e_ij on i and their moment
// M = -sum_j c e_ij X_ij^T, through which the penalty depends on F_i (and so on the d_ij).
struct HourglassRow {
  Vec3 sum = Vec3::Zero();
  Mat3 moment = Mat3::Zero();
};
inline HourglassRow hourglass_row(const Phyxels& p, const Neighborhoods& nb, const Mat3& f,
                                  double k, std::size_t i, std::span<const Vec3> field) {
  HourglassRow row;
  for (std::uint32_t e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
    const std::size_t j = nb.index[e];
    const HourglassEdge h = hourglass_edge(p, nb, f, k, i, j, field, nb.weight[e]);
    const Vec3 g = h.coeff * h.error;
    row.moment.noalias() -= g * (p.rest[j] - p.rest[i]).transpose();
    row.sum += g;
  }
  return row;
}

// J_r of the volume term after reference updates (Phyxels::rest_jacobian); 1 before any.
inline double rest_jacobian(const Phyxels& p, std::size_t i) {
  return p.rest_jacobian.empty() ? 1.0 : p.rest_jacobian[i];
}

// Per-phyxel factor on E from melting (sim/heat.h); 1 without heat, which multiplies exactly.
inline double stiffness_scale(const Phyxels& p, std::size_t i) {
  return p.stiffness_scale.empty() ? 1.0 : p.stiffness_scale[i];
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
  q_.assign(p.size(), Mat3::Zero());
  self_.assign(p.size(), Vec3::Zero());
  r_.assign(nb.quadratic.size(), Mat36::Zero());
  if (!p.ghosts.empty()) {
    is_ghost_.assign(p.size(), 0);
    for (std::uint32_t g : p.ghosts.ghost) is_ghost_[g] = 1;
  }
}

std::span<const Vec3> InternalForces::with_ghosts(const Phyxels& p, std::span<const Vec3> field,
                                                  bool positions, std::vector<Vec3>& out) const {
  const ClampGhosts& c = p.ghosts;
  if (c.empty()) return field;
  out.assign(field.begin(), field.end());
  for (std::size_t k = 0; k < c.ghost.size(); ++k) {
    Vec3 image = Vec3::Zero();  // displacement (or velocity) at the mirror image
    for (std::uint32_t e = c.offset[k]; e < c.offset[k + 1]; ++e) {
      const std::size_t s = c.source[e];
      image += c.weight[e] * (positions ? Vec3(field[s] - p.rest[s]) : field[s]);
    }
    const std::size_t g = c.ghost[k];
    out[g] = positions ? Vec3(p.rest[g] - image) : Vec3(-image);
  }
  return out;
}

void InternalForces::fold_ghost_forces(const Phyxels& p, std::span<Vec3> force) const {
  const ClampGhosts& c = p.ghosts;
  for (std::size_t k = 0; k < c.ghost.size(); ++k) {
    const Vec3 f = force[c.ghost[k]];
    for (std::uint32_t e = c.offset[k]; e < c.offset[k + 1]; ++e)
      force[c.source[e]] -= c.weight[e] * f;
    force[c.ghost[k]].setZero();
  }
}

// sum_j (a_j - a_i) d_ij^T = [sum_j w~_ij (a_j - a_i) x_ij^T] M_i: one 3x3 product per phyxel
// instead of one per edge; second-order rows add [sum_j w~_ij (a_j - a_i) q_ij^T] N_i^T.
template <typename Field>
Mat3 InternalForces::mls_gradient(const Phyxels& p, std::size_t i, Field&& a, Vec3* wx,
                                  Vec6* wq) const {
  const Vec3 xi = p.rest[i];
  const Vec3 ai = a(i);
  const std::uint32_t quad = nb_.quadratic_row[i];
  Mat3 g = Mat3::Zero();
  Vec3 s = Vec3::Zero();
  if (quad == Neighborhoods::kNoQuadratic) {
    for (std::uint32_t e = nb_.offset[i]; e < nb_.offset[i + 1]; ++e) {
      const std::size_t j = nb_.index[e];
      const Vec3 x = p.rest[j] - xi;
      const double w = nb_.weight[e];
      g.noalias() += (w * (a(j) - ai)) * x.transpose();
      s += w * x;
    }
    if (wx) *wx = s;
    if (wq) wq->setZero();
    return g * nb_.moment_inverse[i];
  }
  Mat36 g2 = Mat36::Zero();
  Vec6 s2 = Vec6::Zero();
  for (std::uint32_t e = nb_.offset[i]; e < nb_.offset[i + 1]; ++e) {
    const std::size_t j = nb_.index[e];
    const Vec3 x = p.rest[j] - xi;
    const double w = nb_.weight[e];
    const Vec3 da = w * (a(j) - ai);
    const Vec6 q = quadratic_monomials(x);
    g.noalias() += da * x.transpose();
    g2.noalias() += da * q.transpose();
    s += w * x;
    s2 += w * q;
  }
  if (wx) *wx = s;
  if (wq) *wq = s2;
  return g * nb_.moment_inverse[i] + g2 * nb_.quadratic[quad].transpose();
}

// F_i = I + sum_j (u_j - u_i) d_ij^T (displacement form: stays I in directions a regularised
// A^-1 cannot resolve).
Mat3 InternalForces::gradient(const Phyxels& p, std::span<const Vec3> position,
                              std::size_t i) const {
  const auto u = [&](std::size_t j) { return Vec3(position[j] - p.rest[j]); };
  return Mat3::Identity() + mls_gradient(p, i, u, nullptr, nullptr);
}

void InternalForces::compute(const Phyxels& p, std::span<Vec3> force) {
  const Index n = static_cast<Index>(p.size());
  // A reference update (sim/reference_update.h) may change the number of second-order rows.
  if (r_.size() != nb_.quadratic.size()) r_.resize(nb_.quadratic.size());
  const std::span<const Vec3> position = with_ghosts(p, p.position, true, mirrored_);
  // u_j once per phyxel, not once per edge (the same subtraction, so the same bits).
  displacement_.resize(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) displacement_[i] = position[i] - p.rest[i];
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const MaterialParams& m = materials_[p.body[i]];
    if (!is_ghost_.empty() && is_ghost_[i]) {
      skip_row(i);
      continue;
    }
    const auto u = [&](std::size_t j) { return displacement_[j]; };
    Vec3 wx;
    Vec6 wq;
    const Mat3 f = Mat3::Identity() + mls_gradient(p, i, u, &wx, &wq);
    Mat3 strain = green_strain(f);
    if (!p.plastic_strain.empty()) strain -= p.plastic_strain[i];  // elastic part (plasticity.h)
    Mat3 piola = f * hooke_stress(strain, m.lambda(), m.mu());
    if (m.volume_stiffness > 0)
      piola += m.volume_stiffness * (f.determinant() * rest_jacobian(p, i) - 1.0) * cofactor(f);
    if (!p.stiffness_scale.empty()) piola *= p.stiffness_scale[i];  // melting (sim/heat.h)
    const Mat3 q = (p.volume[i] * piola) * nb_.moment_inverse[i];
    // Own force sum_j Pv d_ij = Q_i sum_j w~_ij x_ij (d_ii = -sum_j d_ij).
    Vec3 self = q * wx;
    if (m.hourglass > 0) {
      const double k = m.hourglass * m.young * stiffness_scale(p, i);
      const HourglassRow row = hourglass_row(p, nb_, f, k, i, position);
      const Mat3& hq = row.moment;
      self += row.sum;
      // The hourglass term's dependence on F enters through d_ij like the elastic one.
      const Mat3 hqm = hq * nb_.moment_inverse[i];
      self += hqm * wx;
      f_[i] = f;
      q_[i] = q + hqm;
      piola = p.volume[i] * piola + hq;  // all of dU_i/dF_i, for the second-order part
    } else {
      f_[i] = f;
      q_[i] = q;
      piola *= p.volume[i];
    }
    // Second-order rows: d_ij also has N_i q_ij w~_ij, so Pv d_ij gains R_i q_ij w~_ij.
    if (const std::uint32_t quad = nb_.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic) {
      r_[quad] = piola * nb_.quadratic[quad];
      self += r_[quad] * wq;
    }
    self_[i] = self;
  }
  gather(p, force, has_hourglass_ ? position : std::span<const Vec3>(), f_, false);
  fold_ghost_forces(p, force);
}

// Kelvin-Voigt: the stress of the strain rate, times the retardation time. Hourglass modes have
// no MLS strain, so the hourglass penalty gets the same viscous counterpart (the rate of its
// bond error), or zig-zag motion excited by contacts would ring undamped.
void InternalForces::viscous(const Phyxels& p, std::span<const Vec3> velocity,
                             std::span<Vec3> force) {
  const Index n = static_cast<Index>(p.size());
  if (r_.size() != nb_.quadratic.size()) r_.resize(nb_.quadratic.size());
  if (has_hourglass_) fdot_.resize(p.size());
  const std::span<const Vec3> v = with_ghosts(p, velocity, false, mirrored_);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const MaterialParams& m = materials_[p.body[i]];
    if (!is_ghost_.empty() && is_ghost_[i]) {
      skip_row(i);
      continue;
    }
    const Mat3& f = f_[i];
    Vec3 wx;
    Vec6 wq;
    const Mat3 fdot = mls_gradient(
        p, i, [&](std::size_t j) { return v[j]; }, &wx, &wq);
    const Mat3 strain_rate = 0.5 * (f.transpose() * fdot + fdot.transpose() * f);
    Mat3 pv = p.volume[i] * m.damping * (f * hooke_stress(strain_rate, m.lambda(), m.mu()));
    if (!p.stiffness_scale.empty()) pv *= p.stiffness_scale[i];
    Mat3 q = pv * nb_.moment_inverse[i];
    Vec3 self = q * wx;
    Mat3 dudf = pv;  // all of dU_i/dF_i (viscous), for the second-order part
    if (m.hourglass > 0) {
      const double k = m.damping * m.hourglass * m.young * stiffness_scale(p, i);
      const HourglassRow row = hourglass_row(p, nb_, fdot, k, i, v);
      const Mat3& hq = row.moment;
      self += row.sum;
      const Mat3 hqm = hq * nb_.moment_inverse[i];
      self += hqm * wx;
      q += hqm;
      dudf += hq;
      fdot_[i] = fdot;
    }
    if (const std::uint32_t quad = nb_.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic) {
      r_[quad] = dudf * nb_.quadratic[quad];
      self += r_[quad] * wq;
    }
    q_[i] = q;
    self_[i] = self;
  }
  gather(p, force, has_hourglass_ ? v : std::span<const Vec3>(), fdot_, true);
  fold_ghost_forces(p, force);
}

// force_j = self_j - sum over i with j in N_i of [Pv_i d_ij + hourglass direct term], where
// self_i = sum_j [Pv_i d_ij + direct term] (d_ii = -sum_j d_ij), so sum_j force_j = 0 up to
// round-off.
void InternalForces::gather(const Phyxels& p, std::span<Vec3> force,
                            std::span<const Vec3> hourglass_field,
                            const std::vector<Mat3>& hourglass_f, bool viscous) const {
  const Index n = static_cast<Index>(p.size());
  // One loop per case, so the common one (no hourglass term) has no per-entry tests left.
  const auto run = [&]<bool kHourglass>() {
#pragma omp parallel for schedule(static)
    for (Index j = 0; j < n; ++j) {
      Vec3 f = self_[j];
      const Vec3 xj = p.rest[j];
      for (std::uint32_t r = nb_.reverse_offset[j]; r < nb_.reverse_offset[j + 1]; ++r) {
        const std::size_t i = nb_.reverse_source[r];
        const Vec3 x = xj - p.rest[i];
        const double w = nb_.weight[nb_.reverse_edge[r]];
        f -= q_[i] * (w * x);
        if (const std::uint32_t quad = nb_.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic)
          f -= r_[quad] * (w * quadratic_monomials(x));
        if constexpr (kHourglass) {
          if (is_ghost_.empty() || !is_ghost_[i]) {
            const MaterialParams& m = materials_[p.body[i]];
            if (m.hourglass > 0) {
              const double k =
                  (viscous ? m.damping : 1.0) * m.hourglass * m.young * stiffness_scale(p, i);
              const HourglassEdge h =
                  hourglass_edge(p, nb_, hourglass_f[i], k, i, j, hourglass_field, w);
              f -= h.coeff * h.error;
            }
          }
        }
      }
      force[j] = f;
    }
  };
  if (hourglass_field.empty())
    run.template operator()<false>();
  else
    run.template operator()<true>();
}

EnergyParts InternalForces::energy(const Phyxels& p) const {
  std::vector<Vec3> scratch;
  const std::span<const Vec3> position = with_ghosts(p, p.position, true, scratch);
  return deterministic_sum<EnergyParts>(p.size(), [&](std::size_t i) {
    const MaterialParams& m = materials_[p.body[i]];
    if (!is_ghost_.empty() && is_ghost_[i]) return EnergyParts{};
    const Mat3 f = gradient(p, position, i);
    Mat3 strain = green_strain(f);
    if (!p.plastic_strain.empty()) strain -= p.plastic_strain[i];
    EnergyParts u;
    u.elastic =
        p.volume[i] * strain_energy_density(strain, hooke_stress(strain, m.lambda(), m.mu()));
    if (m.volume_stiffness > 0) {
      // Per volume of the stress-free state v_i / J_r: U = v/J_r k_v/2 (J J_r - 1)^2.
      const double jr = rest_jacobian(p, i);
      const double dj = f.determinant() * jr - 1.0;
      u.volume = p.volume[i] / jr * 0.5 * m.volume_stiffness * dj * dj;
    }
    if (!p.stiffness_scale.empty()) {
      u.elastic *= p.stiffness_scale[i];
      u.volume *= p.stiffness_scale[i];
    }
    if (m.hourglass > 0) {
      const double k = m.hourglass * m.young * stiffness_scale(p, i);
      for (std::uint32_t e = nb_.offset[i]; e < nb_.offset[i + 1]; ++e) {
        const HourglassEdge h =
            hourglass_edge(p, nb_, f, k, i, nb_.index[e], position, nb_.weight[e]);
        u.hourglass += 0.5 * h.coeff * h.error.squaredNorm();
      }
    }
    return u;
  });
}

std::vector<Mat3> InternalForces::deformation_gradients(const Phyxels& p) const {
  std::vector<Mat3> out(p.size());
  std::vector<Vec3> scratch;
  const std::span<const Vec3> position = with_ghosts(p, p.position, true, scratch);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < static_cast<Index>(p.size()); ++i) out[i] = gradient(p, position, i);
  return out;
}

std::size_t InternalForces::state_bytes() const {
  return capacity_bytes(f_, q_, self_, r_) + capacity_bytes(is_ghost_, mirrored_, displacement_);
}

}  // namespace pba
