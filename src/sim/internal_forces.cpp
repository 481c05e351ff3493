#include "sim/internal_forces.h"

#include <algorithm>
#include <cstring>

#include "sim/capacity.h"
#include "sim/continuum.h"
#include "sim/deterministic_sum.h"
#include "sim/mls.h"

namespace pba {

namespace {
using Index = std::ptrdiff_t;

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
// a[0], a[1] (unaligned).
inline Pair load_pair(const double* a) {
  Pair v;
  std::memcpy(&v, a, sizeof v);
  return v;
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

// The sums over row i's edges that its gradient needs: on a linear row g = sum_j w~_ij
// (a_j - a_i) x_ij^T, on a second-order row h = sum_j (a_j - a_i) d_ij^T with the stored d_ij
// (Neighborhoods::quadratic_mls; as g M_i + g2 N_i^T with g2 = sum_j w~_ij (a_j - a_i) q(x_ij)^T,
// but 9 accumulators instead of 27) and g only for the hourglass term; kHourglass adds
// d = sum_j w~_ij (a_j - a_i). kDisplacement: `a` holds positions and the difference is that of
// the displacements, (a_j - a_i) - x_ij (which does not cancel against the rest positions when a
// body has moved far from them); else `a` is a velocity field.
struct RowSums {
  Mat3 g, h;
  Vec3 d = Vec3::Zero();
};
template <bool kSecondOrder, bool kDisplacement, bool kHourglass>
RowSums row_sums(const Neighborhoods& nb, std::span<const Vec3> rest, std::span<const Vec3> a,
                 std::size_t i) {
  constexpr bool kG = !kSecondOrder || kHourglass;  // g needed
  Pair g[3][3] = {}, h[3][3] = {}, dsum[3] = {};
  const double* mls = nullptr;  // the row's d_ij, 3 pairs per pair of edges
  if constexpr (kSecondOrder)
    mls = nb.quadratic_mls.data() + nb.quadratic_mls_offset[nb.quadratic_row[i]];
  const auto edge_pair = [&](std::size_t j0, std::size_t j1, Pair w) {
    Pair x[3], d[3];
    for (int c = 0; c < 3; ++c) {
      x[c] = lanes(rest, j0, j1, c) - rest[i][c];
      d[c] = lanes(a, j0, j1, c) - a[i][c];
      if constexpr (kDisplacement) d[c] -= x[c];
    }
    if constexpr (kSecondOrder) {
      for (int c = 0; c < 3; ++c) {
        const Pair dc = load_pair(mls + 2 * c);
        for (int r = 0; r < 3; ++r) h[r][c] += d[r] * dc;
      }
      mls += 6;
    }
    for (int c = 0; c < 3; ++c) {
      if constexpr (kG) d[c] *= w;
      if constexpr (kHourglass) dsum[c] += d[c];
    }
    if constexpr (kG)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) g[r][c] += d[r] * x[c];
  };
  for_each_edge_pair(nb, i, edge_pair);
  RowSums out;
  if constexpr (kG)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out.g(r, c) = lane_sum(g[r][c]);
  if constexpr (kSecondOrder)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out.h(r, c) = lane_sum(h[r][c]);
  if constexpr (kHourglass)
    for (int c = 0; c < 3; ++c) out.d[c] = lane_sum(dsum[c]);
  return out;
}

// The MLS gradient H = sum_j (a_j - a_i) d_ij^T (g M_i on a linear row: one 3x3 product per
// phyxel instead of one per edge) of `field` at row i, and with kHourglass the sums g and d.
// F_i = I + H in the displacement form (it stays I in directions a regularised A^-1 cannot
// resolve); dF_i/dt = H of the velocities.
struct RowGradient {
  Mat3 h, g;
  Vec3 d;
};
template <bool kSecondOrder, bool kDisplacement, bool kHourglass>
RowGradient row_gradient(const Phyxels& p, const Neighborhoods& nb, std::size_t i,
                         std::span<const Vec3> field) {
  const RowSums s = row_sums<kSecondOrder, kDisplacement, kHourglass>(nb, p.rest, field, i);
  RowGradient out;
  if constexpr (kSecondOrder)
    out.h = s.h;
  else
    out.h = s.g * nb.moment_inverse[i];
  if constexpr (kHourglass) out.g = s.g, out.d = s.d;
  return out;
}
template <bool kHourglass>
RowGradient row_gradient(const Phyxels& p, const Neighborhoods& nb, std::size_t i,
                         std::span<const Vec3> field, bool displacement) {
  if (nb.quadratic_row[i] == Neighborhoods::kNoQuadratic)
    return displacement ? row_gradient<false, true, kHourglass>(p, nb, i, field)
                        : row_gradient<false, false, kHourglass>(p, nb, i, field);
  return displacement ? row_gradient<true, true, kHourglass>(p, nb, i, field)
                      : row_gradient<true, false, kHourglass>(p, nb, i, field);
}
inline Mat3 mls_gradient(const Phyxels& p, const Neighborhoods& nb, std::size_t i,
                         std::span<const Vec3> field, bool displacement) {
  return row_gradient<false>(p, nb, i, field, displacement).h;
}

// Hourglass (zero-energy mode) control of row i (docs/physics.md): U_i = 1/2 sum_j c_ij |e_ij|^2
// with e_ij = (a_j - a_i) - F_i x_ij the bond's deviation from the affine prediction and one
// weight per row, c_ij = beta_i w~_ij (beta_i = k v_i hourglass_scale_i, independent of the
// positions). So the row's terms are sums the gradient pass makes anyway: the direct forces
// sum_j c_ij e_ij = beta_i (d - H S_i) on i and their moment -sum_j c_ij e_ij x_ij^T =
// -beta_i (g - H A_i), through which U_i depends on F_i (and so on the d_ij), with
// S_i = sum_j w~_ij x_ij and A_i = sum_j w~_ij x_ij x_ij^T (Neighborhoods::rest_sum,
// rest_moment). In the displacement form e_ij = (u_j - u_i) - H x_ij, as in the sums; the
// viscous counterpart takes the velocities and H = dF/dt. (On a linear row with an
// unregularised A_i the moment is 0 up to round-off: F_i is then the w~-weighted least-squares
// fit that minimises U_i.)
struct HourglassRow {
  Vec3 sum;
  Mat3 moment;
};
[[gnu::always_inline]] inline HourglassRow hourglass_row(const Neighborhoods& nb, std::size_t i,
                                                         const RowGradient& r, double beta) {
  const Vec6& q = nb.rest_moment[i];  // (xx, yy, zz, xy, xz, yz)
  Mat3 a;
  a << q[0], q[3], q[4], q[3], q[1], q[5], q[4], q[5], q[2];
  return {beta * (r.d - r.h * nb.rest_sum[i]), -beta * (r.g - r.h * a)};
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

// beta_i = k E v_i s_i of row i (hourglass_row), times `factor` (the damping time in the viscous
// pass); the melting scale softens it like E.
inline double hourglass_beta(const Phyxels& p, const Neighborhoods& nb, const MaterialParams& m,
                             std::size_t i, double factor = 1) {
  return factor * m.hourglass * m.young * stiffness_scale(p, i) * p.volume[i] *
         nb.hourglass_scale[i];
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
  if (has_damping_) f_.assign(p.size(), Mat3::Identity()), source_.assign(p.size(), Vec3::Zero());
  for (std::size_t i = p.size(); i-- > 0;) {  // each body's first phyxel
    if (p.body[i] >= body_origin_.size()) body_origin_.resize(p.body[i] + 1u, 0);
    body_origin_[p.body[i]] = static_cast<std::uint32_t>(i);
  }
  q_.assign(p.size(), Mat3::Zero());
  r_.assign(nb.quadratic.size(), Mat36::Zero());
  quadratic_source_.assign(nb.quadratic.size(), Vec3::Zero());
  if (has_hourglass_) hourglass_beta_.assign(p.size(), 0.0);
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

Mat3 InternalForces::gradient(const Phyxels& p, std::span<const Vec3> position,
                              std::size_t i) const {
  return Mat3::Identity() + mls_gradient(p, nb_, i, position, true);
}

void InternalForces::compute(const Phyxels& p, std::span<Vec3> force) {
  const Index n = static_cast<Index>(p.size());
  // A reference update (sim/reference_update.h) may change the number of second-order rows.
  if (r_.size() != nb_.quadratic.size()) r_.resize(nb_.quadratic.size());
  if (quadratic_source_.size() != r_.size()) quadratic_source_.resize(r_.size());
  const std::span<const Vec3> position = with_ghosts(p, p.position, true, mirrored_);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const MaterialParams& m = materials_[p.body[i]];
    if (!is_ghost_.empty() && is_ghost_[i]) {
      skip_row(i, force);
      continue;
    }
    const RowGradient fit = m.hourglass > 0 ? row_gradient<true>(p, nb_, i, position, true)
                                            : row_gradient<false>(p, nb_, i, position, true);
    const Mat3 f = Mat3::Identity() + fit.h;
    Mat3 piola = elastic_piola(p, m, i, f);
    if (m.volume_stiffness > 0)
      piola += m.volume_stiffness * (f.determinant() * rest_jacobian(p, i) - 1.0) * cofactor(f);
    if (!p.stiffness_scale.empty()) piola *= p.stiffness_scale[i];  // melting (sim/heat.h)
    Mat3 dudf = p.volume[i] * piola;                                // all of dU_i/dF_i
    Vec3 self = Vec3::Zero();
    double beta = 0;
    if (m.hourglass > 0) {
      beta = hourglass_beta(p, nb_, m, i);
      hourglass_beta_[i] = beta;
      const HourglassRow row = hourglass_row(nb_, i, fit, beta);
      self = row.sum;
      dudf += row.moment;  // the hourglass term depends on F too, through the d_ij
    } else if (has_hourglass_) {
      hourglass_beta_[i] = 0;
    }
    if (!f_.empty()) f_[i] = f;
    set_row(i, dudf, self, force);
    if (beta != 0) q_[i] -= beta * f;  // see set_row
    // The gather folds second-order sources (fold_source): positions relative to the body's
    // first phyxel, as the gather takes them.
    if (const std::uint32_t quad = nb_.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic)
      quadratic_source_[quad] =
          fold_source(p, i, beta * (position[i] - position[body_origin_[p.body[i]]]));
  }
  gather(p, force, has_hourglass_ ? position : std::span<const Vec3>());
  fold_ghost_forces(p, force);
}

// Pv_i d_ij = w~_ij (Q_i x_ij + R_i q(x_ij)) with Q_i = dU_i/dF_i M_i and, on second-order rows,
// R_i = dU_i/dF_i N_i; the own force is Pv_i d_ii = -dU_i/dF_i sum_j d_ij (plus `direct`, the
// hourglass terms that do not go through F). With hourglass control the caller then subtracts
// beta_i F_i (dF_i/dt in the viscous pass) from Q_i: the part -c_ij F_i x_ij of each bond's
// direct term c_ij e_ij on j has the form of Q_i x_ij w~_ij, so the gather gets it for free.
void InternalForces::set_row(std::size_t i, const Mat3& dudf, const Vec3& direct,
                             std::span<Vec3> force) {
  q_[i] = dudf * nb_.moment_inverse[i];
  if (const std::uint32_t quad = nb_.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic)
    r_[quad] = dudf * nb_.quadratic[quad];
  force[i] = dudf * nb_.mls_sum[i] + direct;  // the gather adds the neighbours' terms
}

// Row i's term on a target j, w~_ij (Q_i x_ij + R_i q(x_ij) + beta_i (a_j - a_i)), with x_ij =
// y_j - y_i in coordinates y = x - o centred on a point o of the body and a the hourglass field
// (velocities, or positions relative to the body's first phyxel), is linear in y_j and q(y_j):
// w~_ij (G_i y_j + R_i q(y_j) + beta_i a_j + c_i). q(y_j - y_i) = q(y_j) + L_i y_j + q(y_i) per
// monomial ((a - b)^2 = a^2 - 2ab + b^2, (a - b)(c - d) = ac - ad - bc + bd), so G_i = Q_i +
// R_i L(y_i) (into q_) and c_i = -Q_i y_i + R_i q(y_i) - beta_i a_i (returned; beta_a = beta_i
// a_i), for the gathers. The origin keeps the cancellation between |q(y_j)| and |q(x_ij)| at
// the body's extent over its spacing, squared (~1e-13 relative of the terms).
Vec3 InternalForces::fold_source(const Phyxels& p, std::size_t i, const Vec3& beta_a) {
  const Vec3 y = p.rest[i] - p.rest[body_origin_[p.body[i]]];
  Vec3 c = -(q_[i] * y + beta_a);
  if (const std::uint32_t quad = nb_.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic) {
    const Mat36& r = r_[quad];  // columns: x^2, y^2, z^2, xy, xz, yz
    q_[i].col(0) -= 2 * y.x() * r.col(0) + y.y() * r.col(3) + y.z() * r.col(4);
    q_[i].col(1) -= 2 * y.y() * r.col(1) + y.x() * r.col(3) + y.z() * r.col(5);
    q_[i].col(2) -= 2 * y.z() * r.col(2) + y.x() * r.col(4) + y.y() * r.col(5);
    c += r * quadratic_monomials(y);
  }
  return c;
}

// Kelvin-Voigt: the stress of the strain rate, times the retardation time. Hourglass modes have
// no MLS strain, so the hourglass penalty gets the same viscous counterpart (the rate of its
// bond error), or zig-zag motion excited by contacts would ring undamped.
void InternalForces::viscous(const Phyxels& p, std::span<const Vec3> velocity,
                             std::span<Vec3> force) {
  const Index n = static_cast<Index>(p.size());
  if (r_.size() != nb_.quadratic.size()) r_.resize(nb_.quadratic.size());
  const std::span<const Vec3> v = with_ghosts(p, velocity, false, mirrored_);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const MaterialParams& m = materials_[p.body[i]];
    if (!is_ghost_.empty() && is_ghost_[i]) {
      skip_row(i, force);
      continue;
    }
    const Mat3& f = f_[i];
    const RowGradient fit = m.hourglass > 0 ? row_gradient<true>(p, nb_, i, v, false)
                                            : row_gradient<false>(p, nb_, i, v, false);
    const Mat3& fdot = fit.h;
    const Mat3 ftf = f.transpose() * fdot;  // (fdot^T f = ftf^T, bit for bit)
    const Mat3 strain_rate = 0.5 * (ftf + ftf.transpose());
    Mat3 dudf = p.volume[i] * m.damping * (f * hooke_stress(strain_rate, m.lambda(), m.mu()));
    if (!p.stiffness_scale.empty()) dudf *= p.stiffness_scale[i];
    Vec3 self = Vec3::Zero();
    double beta = 0;
    if (m.hourglass > 0) {
      beta = hourglass_beta(p, nb_, m, i, m.damping);
      hourglass_beta_[i] = beta;
      const HourglassRow row = hourglass_row(nb_, i, fit, beta);
      self = row.sum;
      dudf += row.moment;
    } else if (has_hourglass_) {
      hourglass_beta_[i] = 0;
    }
    set_row(i, dudf, self, force);
    if (beta != 0) q_[i] -= beta * fdot;
    source_[i] = fold_source(p, i, beta * v[i]);
  }
  if (has_hourglass_)
    gather_viscous<true>(p, force, v);
  else
    gather_viscous<false>(p, force, v);
  fold_ghost_forces(p, force);
}

namespace {
// Adds to f the terms Pv_i d_ij (+ the hourglass direct term, beta_i = `beta`, non-empty with
// kHourglass) of target j's reverse entries [begin, end), all linear sources, two per
// instruction: the gather's entry-wise form, with q_of = Q_i.
template <bool kHourglass>
inline void add_entries(const Phyxels& p, const Neighborhoods& nb, std::span<const Mat3> q_of,
                        std::span<const double> beta, std::size_t j, std::uint32_t begin,
                        std::uint32_t end, std::span<const Vec3> field, Pair f[3]) {
  const auto entry_pair = [&](std::size_t i0, std::size_t i1, Pair w) {
    Pair x[3], wx[3];
    for (int c = 0; c < 3; ++c) {
      x[c] = p.rest[j][c] - lanes(p.rest, i0, i1, c);
      wx[c] = w * x[c];
    }
    const Mat3 &q0 = q_of[i0], &q1 = q_of[i1];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) f[r] += Pair{q0(r, c), q1(r, c)} * wx[c];
    if constexpr (kHourglass) {
      // The rest of bond i -> j's direct term on j, beta_i w~_ij (a_j - a_i), in the sign of
      // Pv_i d_ij (its -beta_i w~_ij F_i x_ij is in Q_i; beta_i = 0: no term).
      const Pair bw = w * Pair{beta[i0], beta[i1]};
      for (int c = 0; c < 3; ++c) f[c] += bw * (field[j][c] - lanes(field, i0, i1, c));
    }
  };
  for_each_pair(
      begin, end, [&](std::uint32_t r) { return std::size_t{nb.reverse_source[r]}; },
      [&](std::uint32_t r) { return nb.weight[nb.reverse_edge[r]]; }, entry_pair);
}

// A target's sums over folded sources (InternalForces::fold_source): sum_i w~_ij G_i, w~_ij c_i,
// w~_ij beta_i and, over the second-order ones, w~_ij R_i, one entry at a time: the 9 entries of
// G_i (column-major) as 4 pairs and one scalar, the 18 of R_i as 9 pairs (a Mat3 or Mat36 is
// contiguous, so each pair is one load).
struct FoldedSums {
  Pair sq[4] = {}, sc = {}, sr[9] = {};
  double sq8 = 0, sc2 = 0, sb = 0;
  bool second_order = false;

  template <bool kHourglass>
  Pair add(double w, const Mat3& g, const Vec3& c, double beta) {
    const Pair ww = {w, w};
    const double* q = g.data();
    for (int m = 0; m < 4; ++m) sq[m] += ww * load_pair(q + 2 * m);
    sq8 += w * q[8];
    sc += ww * load_pair(c.data());
    sc2 += w * c[2];
    if constexpr (kHourglass) sb += w * beta;
    return ww;
  }
  void add_quadratic(Pair ww, const Mat36& r) {
    for (int m = 0; m < 9; ++m) sr[m] += ww * load_pair(r.data() + 2 * m);
    second_order = true;
  }
  // Subtracts the sources' terms, (sum G) y + sum c + (sum beta) a (+ (sum R) q(y)), from `out`,
  // with y the target's rest position and a its hourglass field, both relative to the body's
  // first phyxel (a: as fold_source's beta_a took it).
  template <bool kHourglass>
  void subtract_from(Vec3& out, const Vec3& y, const Vec3& a) const {
    const double sum_q[9] = {sq[0][0], sq[0][1], sq[1][0], sq[1][1], sq[2][0],
                             sq[2][1], sq[3][0], sq[3][1], sq8};
    const double sum_c[3] = {sc[0], sc[1], sc2};
    for (int r = 0; r < 3; ++r) {
      double t = sum_c[r];
      for (int c = 0; c < 3; ++c) t += sum_q[3 * c + r] * y[c];
      if constexpr (kHourglass) t += sb * a[r];
      out[r] -= t;
    }
    if (second_order) {
      const Vec6 qy = quadratic_monomials(y);
      double sum_r[18];  // column-major 3 x 6, as R_i
      std::memcpy(sum_r, sr, sizeof sum_r);
      for (int r = 0; r < 3; ++r) {
        double t = 0;
        for (int m = 0; m < 6; ++m) t += sum_r[3 * m + r] * qy[m];
        out[r] -= t;
      }
    }
  }
};
}  // namespace

// force_j = self_j - sum over i with j in N_i of [Pv_i d_ij + hourglass direct term], where
// self_i = sum_j [Pv_i d_ij + direct term] (d_ii = -sum_j d_ij) is what set_row left in
// force_j (no separate array: 24 B per phyxel less), so sum_j force_j = 0 up to round-off.
// Linear sources (first in each target's list) in the entry-wise form, Pv_i d_ij = w~_ij Q_i
// x_ij, two reverse entries per instruction; second-order sources folded (fold_source), which
// spares the six monomials of x_ij and the 18 products of R_i per entry.
void InternalForces::gather(const Phyxels& p, std::span<Vec3> force,
                            std::span<const Vec3> hourglass_field) const {
  const Index n = static_cast<Index>(p.size());
  // One loop per case, so the common one (no hourglass term) carries none of its work.
  const auto run = [&]<bool kHourglass>() {
#pragma omp parallel for schedule(static)
    for (Index j = 0; j < n; ++j) {
      // Raw pointers: GCC reloads the vectors' data pointers at every entry otherwise.
      const std::uint32_t *source = nb_.reverse_source.data(), *edge = nb_.reverse_edge.data(),
                          *quadratic = nb_.quadratic_row.data();
      const std::uint32_t begin = nb_.reverse_offset[j], end = nb_.reverse_offset[j + 1];
      const std::uint32_t mid = static_cast<std::uint32_t>(
          std::partition_point(
              source + begin, source + end,
              [&](std::uint32_t i) { return quadratic[i] == Neighborhoods::kNoQuadratic; }) -
          source);
      Pair f[3] = {};
      add_entries<kHourglass>(p, nb_, q_, hourglass_beta_, j, begin, mid, hourglass_field, f);
      Vec3 out = force[j];
      for (int c = 0; c < 3; ++c) out[c] -= lane_sum(f[c]);
      if (mid < end) {
        const double *w_of = nb_.weight.data(), *beta = hourglass_beta_.data();
        const Mat3* q_of = q_.data();
        const Mat36* r_of = r_.data();
        const Vec3* c_of = quadratic_source_.data();
        FoldedSums s;
        for (std::uint32_t k = mid; k < end; ++k) {
          const std::size_t i = source[k], quad = quadratic[i];
          s.add_quadratic(
              s.add<kHourglass>(w_of[edge[k]], q_of[i], c_of[quad], kHourglass ? beta[i] : 0.0),
              r_of[quad]);
        }
        const std::size_t o = body_origin_[p.body[j]];
        const Vec3 a = kHourglass ? Vec3(hourglass_field[j] - hourglass_field[o]) : Vec3::Zero();
        s.subtract_from<kHourglass>(out, p.rest[j] - p.rest[o], a);
      }
      force[j] = out;
    }
  };
  if (hourglass_field.empty())
    run.template operator()<false>();
  else
    run.template operator()<true>();
}

// The gather of the viscous pass (same terms as gather's), every source folded (fold_source):
// target j sums (sum_i w~_ij G_i) y_j + (sum_i w~_ij beta_i) v_j + sum_i w~_ij c_i, and over the
// second-order sources (last in each target's list) (sum_i w~_ij R_i) q(y_j): per reverse entry
// 9 + 3 + 1 (+ 18) products and no x_ij or v_i. (The folded sums cancel between |y_j| and
// |x_ij|, and between |v| and |v_j - v_i|: a relative error ~1e-16 of the larger, squared
// ratios for the quadratic part, which stays far under CG's tolerance.)
template <bool kHourglass>
void InternalForces::gather_viscous(const Phyxels& p, std::span<Vec3> force,
                                    std::span<const Vec3> v) const {
  const Index n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index j = 0; j < n; ++j) {
    const std::uint32_t begin = nb_.reverse_offset[j], end = nb_.reverse_offset[j + 1];
    // Raw pointers: GCC reloads the vectors' data pointers at every entry otherwise.
    const std::uint32_t *source = nb_.reverse_source.data(), *edge = nb_.reverse_edge.data(),
                        *quadratic = nb_.quadratic_row.data();
    const double *w_of = nb_.weight.data(), *beta = hourglass_beta_.data();
    const Mat3* q_of = q_.data();
    const Mat36* r_of = r_.data();
    const Vec3* c_of = source_.data();
    FoldedSums s;
    const auto add = [&](std::size_t i, double w) {
      return s.add<kHourglass>(w, q_of[i], c_of[i], kHourglass ? beta[i] : 0.0);
    };
    std::uint32_t k = begin;
    for (; k < end; ++k) {
      const std::size_t i = source[k];
      if (quadratic[i] != Neighborhoods::kNoQuadratic) break;
      add(i, w_of[edge[k]]);
    }
    for (; k < end; ++k) {
      const std::size_t i = source[k];
      s.add_quadratic(add(i, w_of[edge[k]]), r_of[quadratic[i]]);
    }
    Vec3 out = force[j];
    s.subtract_from<kHourglass>(out, p.rest[j] - p.rest[body_origin_[p.body[j]]], v[j]);
    force[j] = out;
  }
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
    if (m.hourglass > 0) {  // 1/2 beta_i sum_j w~_ij |e_ij|^2 (hourglass_row)
      double sum = 0;
      for (std::uint32_t e = nb_.offset[i]; e < nb_.offset[i + 1]; ++e) {
        const std::size_t j = nb_.index[e];
        const Vec3 error = (position[j] - position[i]) - f * (p.rest[j] - p.rest[i]);
        sum += nb_.weight[e] * error.squaredNorm();
      }
      u.hourglass = hourglass_beta(p, nb_, m, i, 0.5) * sum;
    }
    if (!weight.empty()) u.elastic *= weight[i], u.volume *= weight[i], u.hourglass *= weight[i];
    return u;
  });
}

template <class T, class Of>
std::vector<T> InternalForces::at_current_positions(const Phyxels& p, Of of) const {
  std::vector<T> out(p.size());
  std::vector<Vec3> scratch;
  const std::span<const Vec3> position = with_ghosts(p, p.position, true, scratch);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < static_cast<Index>(p.size()); ++i) out[i] = of(gradient(p, position, i));
  return out;
}

std::vector<Mat3> InternalForces::deformation_gradients(const Phyxels& p) const {
  return at_current_positions<Mat3>(p, [](const Mat3& f) { return f; });
}

std::vector<double> InternalForces::gradient_determinants(const Phyxels& p) const {
  return at_current_positions<double>(p, [](const Mat3& f) { return f.determinant(); });
}

void InternalForces::keep_gradients() {
  if (f_.empty()) f_.assign(q_.size(), Mat3::Identity());
}

std::size_t InternalForces::state_bytes() const {
  return capacity_bytes(f_, q_, r_, source_, quadratic_source_) +
         capacity_bytes(hourglass_beta_, is_ghost_, mirrored_);
}

}  // namespace pba
