#include "sim/stable_step.h"

#include <cmath>

#include "sim/deterministic_sum.h"

namespace pba {

namespace {
// Deterministic pseudo-random start vector (SplitMix64 of the index).
double hash_unit(std::uint64_t i) {
  std::uint64_t x = i * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}

// At the rest state without pre-stress (no plastic strain, no carried volume change) the
// stress is zero, so K has no geometric part and is positive semi-definite.
bool unstressed(const Phyxels& p) {
  if (p.position != p.rest) return false;
  for (const Mat3& e : p.plastic_strain)
    if (!e.isZero(0)) return false;
  for (double j : p.rest_jacobian)
    if (j != 1) return false;
  return true;
}
}  // namespace

double max_stiffness_eigenvalue(InternalForces& forces, Phyxels& p, std::vector<Vec3>& x,
                                int iterations) {
  const std::size_t n = p.size();
  const std::vector<Vec3> saved = p.position;
  double spacing = 0;
  for (double r : p.mean_spacing) spacing = std::max(spacing, r);
  // Two work vectors, not four: the forces at the current positions go into p.force (which
  // the next substep's elastic stage overwrites before anything reads it), and K x into the
  // perturbed forces (a 1M-phyxel set-up peaks here).
  std::vector<Vec3>& f0 = p.force;
  f0.resize(n);
  std::vector<Vec3> kx(n);
  if (x.size() != n) {
    x.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      x[i] = p.pinned[i] ? Vec3::Zero()
                         : Vec3(hash_unit(3 * i), hash_unit(3 * i + 1), hash_unit(3 * i + 2));
  }
  // K x by forward differences from the forces at the current positions: one force evaluation
  // per iteration. The step of 1e-7 of the spacing leaves a relative error of about 1e-7 (the
  // next Taylor term), far under what the CFL factor leaves free.
  forces.compute(p, f0);
  // With K >= 0 the iteration runs on M^-1 K - c I, c = kShift lambda_k <= kShift lambda_max:
  // its dominant eigenvalue is still lambda_max - c (|0 - c| < lambda_max - c), and the gaps to
  // the next ones, relative to it, are about twice as large, so it converges in about half the
  // iterations (StableStep.*: 24 shifted land closer to omega_max than 40 unshifted did).
  // A deformed state can have negative eigenvalues, which a shift would bring forward.
  constexpr double kShift = 0.45;
  const bool shifted = unstressed(p);
  double lambda = 0;
  for (int it = 0; it < iterations; ++it) {
    // Normalise in the mass norm, then K x.
    const double norm = std::sqrt(deterministic_sum<double>(
        n, [&](std::size_t i) { return p.mass[i] * x[i].squaredNorm(); }));
    if (!(norm > 0)) return 0.0;
    double xmax = 0;
    for (std::size_t i = 0; i < n; ++i) x[i] /= norm, xmax = std::max(xmax, x[i].norm());
    const double eps = 1e-7 * spacing / xmax;
    for (std::size_t i = 0; i < n; ++i) p.position[i] = saved[i] + eps * x[i];
    forces.compute(p, kx);
    for (std::size_t i = 0; i < n; ++i)
      kx[i] = p.pinned[i] ? Vec3::Zero() : Vec3(-(kx[i] - f0[i]) / eps);
    lambda = deterministic_sum<double>(n, [&](std::size_t i) { return x[i].dot(kx[i]); });
    const double c = shifted ? kShift * lambda : 0.0;
    for (std::size_t i = 0; i < n; ++i) x[i] = kx[i] / p.mass[i] - c * x[i];
  }
  p.position = saved;
  return lambda;
}

}  // namespace pba
