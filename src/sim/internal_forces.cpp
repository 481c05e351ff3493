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
// Bonds shorter than kMinHourglassBond r_bar weigh as if that long: after reference updates
// two phyxels can come to rest almost on top of each other, and 1 / |X|^2 made that bond
// stiffer without bound (omega_max 45x in plastic_bar). Never binds on the initial lattices
// (jitter <= 0.3 keeps every pair >= 0.4 spacings = 0.32 r_bar apart).
inline double hourglass_floor(const Phyxels& p, std::size_t i) {
  return kMinHourglassBond * kMinHourglassBond * p.mean_spacing[i] * p.mean_spacing[i];
}
// `field` is the positions (elastic term) or the velocities with f = dF/dt (its viscous
// counterpart: the error is linear in the displacements, so its rate has the same form).
// `shape` is w~_ij when the caller has it, else negative. (The energy; the force passes use
// hourglass_pair, the same terms two bonds at a time.)
inline HourglassEdge hourglass_edge(const Phyxels& p, const Neighborhoods& nb, const Mat3& f,
                                    double k, std::size_t i, std::size_t j,
                                    std::span<const Vec3> field, double shape = -1) {
  const Vec3 rest = p.rest[j] - p.rest[i];
  const Vec3 cur = field[j] - field[i];
  const double r2 = rest.squaredNorm();
  if (shape < 0) shape = Neighborhoods::kernel_shape(r2, p.support[i] * p.support[i]);
  const double w = shape * nb.weight_scale[i];
  return {cur - f * rest, k * p.volume[i] * w / std::max(r2, hourglass_floor(p, i))};
}

// The edge loops work on two edges per instruction: lane k of a Pair holds edge k, k + 2, ...
// of a row (or reverse entry k, k + 2, ... of a target), an odd last edge is paired with a
// zero-weight copy of itself, and the two lanes are added once at the end. So the summation order
// is fixed by the rows alone, whatever the thread count. GCC/Clang vector extension: baseline
// x86-64 SSE2 packed doubles, no FMA (no -march), so the same bits on every machine.
using Pair = double __attribute__((vector_size(16)));

// Component c of a[k0] and a[k1].
inline Pair lanes(std::span<const Vec3> a, std::size_t k0, std::size_t k1, int c) {
  return Pair{a[k0][c], a[k1][c]};
}
inline double lane_sum(Pair v) {
  return v[0] + v[1];
}

// Calls f(a, b, Pair{w_a, w_b}) for the entries k, k + 1 of [begin, end) two at a time, with
// a(k) the point and w(k) the weight of entry k; an odd last entry is paired with a
// zero-weight copy of itself.
template <typename Point, typename Weight, typename F>
inline void for_each_pair(std::uint32_t begin, std::uint32_t end, Point a, Weight w, F&& f) {
  std::uint32_t k = begin;
  for (; k + 1 < end; k += 2) f(a(k), a(k + 1), Pair{w(k), w(k + 1)});
  if (k < end) f(a(k), a(k), Pair{w(k), 0.0});
}
// The edges i -> j of row i two at a time: f(j0, j1, Pair{w~_ij0, w~_ij1}).
template <typename F>
inline void for_each_edge_pair(const Neighborhoods& nb, std::size_t i, F&& f) {
  for_each_pair(
      nb.offset[i], nb.offset[i + 1], [&](std::uint32_t e) { return std::size_t{nb.index[e]}; },
      [&](std::uint32_t e) { return nb.weight[e]; }, f);
}

// quadratic_monomials, lane-wise.
inline void monomials(const Pair x[3], Pair q[6]) {
  q[0] = x[0] * x[0], q[1] = x[1] * x[1], q[2] = x[2] * x[2];
  q[3] = x[0] * x[1], q[4] = x[0] * x[2], q[5] = x[1] * x[2];
}

// The sums over row i's edges that its gradient needs: g = sum_j w~_ij (a_j - a_i) x_ij^T and,
// on second-order rows, g2 = sum_j w~_ij (a_j - a_i) q(x_ij)^T. kDisplacement: `a` holds
// positions and the difference is that of the displacements, (a_j - a_i) - x_ij (which does not
// cancel against the rest positions when a body has moved far from them); else `a` is a
// velocity field.
struct RowSums {
  Mat3 g;
  Mat36 g2;
};
template <bool kSecondOrder, bool kDisplacement>
RowSums row_sums(const Neighborhoods& nb, std::span<const Vec3> rest, std::span<const Vec3> a,
                 std::size_t i) {
  Pair g[3][3] = {}, g2[3][6] = {};
  const auto edge_pair = [&](std::size_t j0, std::size_t j1, Pair w) {
    Pair x[3], d[3];
    for (int c = 0; c < 3; ++c) {
      x[c] = lanes(rest, j0, j1, c) - rest[i][c];
      d[c] = lanes(a, j0, j1, c) - a[i][c];
      if constexpr (kDisplacement) d[c] -= x[c];
      d[c] *= w;
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) g[r][c] += d[r] * x[c];
    if constexpr (kSecondOrder) {
      Pair q[6];
      monomials(x, q);
      for (int k = 0; k < 6; ++k)
        for (int r = 0; r < 3; ++r) g2[r][k] += d[r] * q[k];
    }
  };
  for_each_edge_pair(nb, i, edge_pair);
  RowSums out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.g(r, c) = lane_sum(g[r][c]);
  if constexpr (kSecondOrder)
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 6; ++k) out.g2(r, k) = lane_sum(g2[r][k]);
  return out;
}

// The hourglass terms c e_ij of two bonds i -> j (lanes; see hourglass_edge): x = X_ij,
// d = field_j - field_i, f = F_i (or dF_i/dt), kv = k_i v_i, scale = weight_scale_i.
inline void hourglass_pair(const Pair x[3], const Pair d[3], const Pair f[3][3], Pair w, Pair kv,
                           Pair scale, Pair floor, Pair ce[3]) {
  const Pair r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  const Pair c = kv * (w * scale) / (r2 < floor ? floor : r2);
  for (int a = 0; a < 3; ++a)
    ce[a] = c * (d[a] - (f[a][0] * x[0] + f[a][1] * x[1] + f[a][2] * x[2]));
}

// The hourglass terms of row i: the direct forces sum_j c e_ij on i and their moment
// M = -sum_j c e_ij X_ij^T, through which the penalty depends on F_i (and so on the d_ij).
// kv = k v_i.
struct HourglassRow {
  Vec3 sum;
  Mat3 moment;
};
inline HourglassRow hourglass_row(const Phyxels& p, const Neighborhoods& nb, const Mat3& f,
                                  double kv, std::size_t i, std::span<const Vec3> field) {
  Pair fb[3][3], sum[3] = {}, moment[3][3] = {};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) fb[a][b] = Pair{f(a, b), f(a, b)};
  const Pair kvb = {kv, kv}, scale = {nb.weight_scale[i], nb.weight_scale[i]};
  const Pair floor = {hourglass_floor(p, i), hourglass_floor(p, i)};
  const auto edge_pair = [&](std::size_t j0, std::size_t j1, Pair w) {
    Pair x[3], d[3], ce[3];
    for (int c = 0; c < 3; ++c) {
      x[c] = lanes(p.rest, j0, j1, c) - p.rest[i][c];
      d[c] = lanes(field, j0, j1, c) - field[i][c];
    }
    hourglass_pair(x, d, fb, w, kvb, scale, floor, ce);
    for (int a = 0; a < 3; ++a) {
      sum[a] += ce[a];
      for (int b = 0; b < 3; ++b) moment[a][b] -= ce[a] * x[b];
    }
  };
  for_each_edge_pair(nb, i, edge_pair);
  HourglassRow row;
  for (int a = 0; a < 3; ++a) {
    row.sum[a] = lane_sum(sum[a]);
    for (int b = 0; b < 3; ++b) row.moment(a, b) = lane_sum(moment[a][b]);
  }
  return row;
}

// J_r of the volume term after reference updates (Phyxels::rest_jacobian); 1 before any.
inline double rest_jacobian(const Phyxels& p, std::size_t i) {
  return p.rest_jacobian.empty() ? 1.0 : p.rest_jacobian[i];
}

// dPsi/dF and Psi of phyxel i's elastic model at F = f, on the elastic part of the strain
// (plasticity.h): StVK F S(E - eps_p), or neo-Hookean (continuum.h).
inline Mat3 elastic_piola(const Phyxels& p, const MaterialParams& m, std::size_t i, const Mat3& f) {
  const bool plastic = !p.plastic_strain.empty();
  if (m.model == ElasticModel::NeoHookean)
    return NeoHookean(m.lambda(), m.mu())
        .piola(f, plastic ? plastic_volume_factor(p.plastic_strain[i]) : 1.0);
  Mat3 strain = green_strain(f);
  if (plastic) strain -= p.plastic_strain[i];
  return f * hooke_stress(strain, m.lambda(), m.mu());
}
inline double elastic_energy_density(const Phyxels& p, const MaterialParams& m, std::size_t i,
                                     const Mat3& f) {
  const bool plastic = !p.plastic_strain.empty();
  if (m.model == ElasticModel::NeoHookean) {
    if (!plastic) return NeoHookean(m.lambda(), m.mu()).energy_density(f, 0, 1);
    const Mat3& ep = p.plastic_strain[i];
    return NeoHookean(m.lambda(), m.mu()).energy_density(f, ep.trace(), plastic_volume_factor(ep));
  }
  Mat3 strain = green_strain(f);
  if (plastic) strain -= p.plastic_strain[i];
  return strain_energy_density(strain, hooke_stress(strain, m.lambda(), m.mu()));
}

// Per-phyxel factor on E from melting (sim/heat.h); 1 without heat, which multiplies exactly.
inline double stiffness_scale(const Phyxels& p, std::size_t i) {
  return p.stiffness_scale.empty() ? 1.0 : p.stiffness_scale[i];
}
}  // namespace

InternalForces::InternalForces(const Phyxels& p, const Neighborhoods& nb,
                               const MaterialTable& materials)
    : nb_(nb), materials_(materials) {
  for (const MaterialParams& m : materials_) {
    has_volume_ |= m.volume_stiffness > 0;
    has_hourglass_ |= m.hourglass > 0;
    has_damping_ |= m.damping > 0;
  }
  f_.assign(p.size(), Mat3::Identity());
  q_.assign(p.size(), Mat3::Zero());
  r_.assign(nb.quadratic.size(), Mat36::Zero());
  if (has_hourglass_) hourglass_kv_.assign(p.size(), 0.0);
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
Mat3 InternalForces::mls_gradient(const Phyxels& p, std::size_t i, std::span<const Vec3> field,
                                  bool displacement) const {
  const std::uint32_t quad = nb_.quadratic_row[i];
  if (quad == Neighborhoods::kNoQuadratic) {
    const RowSums s = displacement ? row_sums<false, true>(nb_, p.rest, field, i)
                                   : row_sums<false, false>(nb_, p.rest, field, i);
    return s.g * nb_.moment_inverse[i];
  }
  const RowSums s = displacement ? row_sums<true, true>(nb_, p.rest, field, i)
                                 : row_sums<true, false>(nb_, p.rest, field, i);
  return s.g * nb_.moment_inverse[i] + s.g2 * nb_.quadratic[quad].transpose();
}

// F_i = I + sum_j (u_j - u_i) d_ij^T (displacement form: stays I in directions a regularised
// A^-1 cannot resolve).
Mat3 InternalForces::gradient(const Phyxels& p, std::span<const Vec3> position,
                              std::size_t i) const {
  return Mat3::Identity() + mls_gradient(p, i, position, true);
}

void InternalForces::compute(const Phyxels& p, std::span<Vec3> force) {
  const Index n = static_cast<Index>(p.size());
  // A reference update (sim/reference_update.h) may change the number of second-order rows.
  if (r_.size() != nb_.quadratic.size()) r_.resize(nb_.quadratic.size());
  const std::span<const Vec3> position = with_ghosts(p, p.position, true, mirrored_);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const MaterialParams& m = materials_[p.body[i]];
    if (!is_ghost_.empty() && is_ghost_[i]) {
      skip_row(i, force);
      continue;
    }
    const Mat3 f = Mat3::Identity() + mls_gradient(p, i, position, true);
    Mat3 piola = elastic_piola(p, m, i, f);
    if (m.volume_stiffness > 0)
      piola += m.volume_stiffness * (f.determinant() * rest_jacobian(p, i) - 1.0) * cofactor(f);
    if (!p.stiffness_scale.empty()) piola *= p.stiffness_scale[i];  // melting (sim/heat.h)
    Mat3 dudf = p.volume[i] * piola;                                // all of dU_i/dF_i
    Vec3 self = Vec3::Zero();
    if (m.hourglass > 0) {
      const double kv = m.hourglass * m.young * stiffness_scale(p, i) * p.volume[i];
      hourglass_kv_[i] = kv;
      const HourglassRow row = hourglass_row(p, nb_, f, kv, i, position);
      self = row.sum;
      dudf += row.moment;  // the hourglass term depends on F too, through the d_ij
    } else if (has_hourglass_) {
      hourglass_kv_[i] = 0;
    }
    f_[i] = f;
    set_row(i, dudf, self, force);
  }
  gather(p, force, has_hourglass_ ? position : std::span<const Vec3>(), f_);
  fold_ghost_forces(p, force);
}

// Pv_i d_ij = w~_ij (Q_i x_ij + R_i q(x_ij)) with Q_i = dU_i/dF_i M_i and, on second-order rows,
// R_i = dU_i/dF_i N_i; the own force is Pv_i d_ii = -dU_i/dF_i sum_j d_ij (plus `direct`, the
// hourglass terms that do not go through F).
void InternalForces::set_row(std::size_t i, const Mat3& dudf, const Vec3& direct,
                             std::span<Vec3> force) {
  q_[i] = dudf * nb_.moment_inverse[i];
  if (const std::uint32_t quad = nb_.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic)
    r_[quad] = dudf * nb_.quadratic[quad];
  force[i] = dudf * nb_.mls_sum[i] + direct;  // the gather adds the neighbours' terms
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
      skip_row(i, force);
      continue;
    }
    const Mat3& f = f_[i];
    const Mat3 fdot = mls_gradient(p, i, v, false);
    const Mat3 strain_rate = 0.5 * (f.transpose() * fdot + fdot.transpose() * f);
    Mat3 dudf = p.volume[i] * m.damping * (f * hooke_stress(strain_rate, m.lambda(), m.mu()));
    if (!p.stiffness_scale.empty()) dudf *= p.stiffness_scale[i];
    Vec3 self = Vec3::Zero();
    if (m.hourglass > 0) {
      const double kv = m.damping * m.hourglass * m.young * stiffness_scale(p, i) * p.volume[i];
      hourglass_kv_[i] = kv;
      const HourglassRow row = hourglass_row(p, nb_, fdot, kv, i, v);
      self = row.sum;
      dudf += row.moment;
    } else if (has_hourglass_) {
      hourglass_kv_[i] = 0;
    }
    if (has_hourglass_) fdot_[i] = fdot;
    set_row(i, dudf, self, force);
  }
  gather(p, force, has_hourglass_ ? v : std::span<const Vec3>(), fdot_);
  fold_ghost_forces(p, force);
}

// force_j = self_j - sum over i with j in N_i of [Pv_i d_ij + hourglass direct term], where
// self_i = sum_j [Pv_i d_ij + direct term] (d_ii = -sum_j d_ij) is what set_row left in
// force_j (no separate array: 24 B per phyxel less), so sum_j force_j = 0 up to
// round-off. Pv_i d_ij = w~_ij (Q_i x_ij + R_i q(x_ij)), two reverse entries per instruction.
void InternalForces::gather(const Phyxels& p, std::span<Vec3> force,
                            std::span<const Vec3> hourglass_field,
                            const std::vector<Mat3>& hourglass_f) const {
  const Index n = static_cast<Index>(p.size());
  static const Mat36 kNoR = Mat36::Zero();  // R of a linear row
  const auto r_of = [&](std::size_t i) -> const Mat36& {
    const std::uint32_t quad = nb_.quadratic_row[i];
    return quad == Neighborhoods::kNoQuadratic ? kNoR : r_[quad];
  };
  // One loop per case, so the common one (no hourglass term) carries none of its work.
  const auto run = [&]<bool kHourglass>() {
#pragma omp parallel for schedule(static)
    for (Index j = 0; j < n; ++j) {
      Pair f[3] = {};
      const auto entry_pair = [&](std::size_t i0, std::size_t i1, Pair w) {
        Pair x[3], wx[3];
        for (int c = 0; c < 3; ++c) {
          x[c] = p.rest[j][c] - lanes(p.rest, i0, i1, c);
          wx[c] = w * x[c];
        }
        const Mat3 &q0 = q_[i0], &q1 = q_[i1];
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) f[r] += Pair{q0(r, c), q1(r, c)} * wx[c];
        // Second-order sources come last in each group: all pairs but one are of one kind.
        if (nb_.quadratic_row[i0] != Neighborhoods::kNoQuadratic ||
            nb_.quadratic_row[i1] != Neighborhoods::kNoQuadratic) {
          const Mat36 &r0 = r_of(i0), &r1 = r_of(i1);
          Pair q[6];
          monomials(x, q);
          for (int k = 0; k < 6; ++k) {
            q[k] *= w;
            for (int r = 0; r < 3; ++r) f[r] += Pair{r0(r, k), r1(r, k)} * q[k];
          }
        }
        if constexpr (kHourglass) {
          // The direct term on j of bond i -> j, in the sign of Pv_i d_ij (kv_i = 0: no term).
          Pair d[3], hf[3][3], ce[3];
          for (int c = 0; c < 3; ++c)
            d[c] = hourglass_field[j][c] - lanes(hourglass_field, i0, i1, c);
          const Mat3 &f0 = hourglass_f[i0], &f1 = hourglass_f[i1];
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) hf[a][b] = Pair{f0(a, b), f1(a, b)};
          const Pair kv = {hourglass_kv_[i0], hourglass_kv_[i1]};
          const Pair scale = {nb_.weight_scale[i0], nb_.weight_scale[i1]};
          const Pair floor = {hourglass_floor(p, i0), hourglass_floor(p, i1)};
          hourglass_pair(x, d, hf, w, kv, scale, floor, ce);
          for (int a = 0; a < 3; ++a) f[a] += ce[a];
        }
      };
      for_each_pair(
          nb_.reverse_offset[j], nb_.reverse_offset[j + 1],
          [&](std::uint32_t r) { return std::size_t{nb_.reverse_source[r]}; },
          [&](std::uint32_t r) { return nb_.weight[nb_.reverse_edge[r]]; }, entry_pair);
      Vec3 out = force[j];
      for (int c = 0; c < 3; ++c) out[c] -= lane_sum(f[c]);
      force[j] = out;
    }
  };
  if (hourglass_field.empty())
    run.template operator()<false>();
  else
    run.template operator()<true>();
}

EnergyParts InternalForces::energy(const Phyxels& p, std::span<const double> weight) const {
  std::vector<Vec3> scratch;
  const std::span<const Vec3> position = with_ghosts(p, p.position, true, scratch);
  return deterministic_sum<EnergyParts>(p.size(), [&](std::size_t i) {
    const MaterialParams& m = materials_[p.body[i]];
    if (!is_ghost_.empty() && is_ghost_[i]) return EnergyParts{};
    if (!weight.empty() && weight[i] == 0) return EnergyParts{};
    const Mat3 f = gradient(p, position, i);
    EnergyParts u;
    u.elastic = p.volume[i] * elastic_energy_density(p, m, i, f);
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
    if (!weight.empty()) u.elastic *= weight[i], u.volume *= weight[i], u.hourglass *= weight[i];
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
  return capacity_bytes(f_, fdot_, q_, r_) + capacity_bytes(hourglass_kv_, is_ghost_, mirrored_);
}

}  // namespace pba
