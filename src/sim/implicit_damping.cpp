#include "sim/implicit_damping.h"

#include <cmath>

#include "sim/capacity.h"
#include "sim/deterministic_sum.h"

namespace pba {

namespace {
using Index = std::ptrdiff_t;
double dot(const Phyxels& p, std::span<const Vec3> a, std::span<const Vec3> b) {
  return deterministic_sum<double>(p.size(), [&](std::size_t i) { return a[i].dot(b[i]); });
}
}  // namespace

ImplicitDamping::ImplicitDamping(const Phyxels& p, double tolerance, int max_iterations)
    : tolerance_(tolerance),
      total_mass_(deterministic_sum<double>(p.size(), [&](std::size_t i) { return p.mass[i]; })),
      max_iterations_(max_iterations),
      r_(p.size()),
      z_(p.size()),
      d_(p.size()),
      ad_(p.size()),
      tmp_(p.size()) {}

// out = (M + dt K_v) x, zero at pinned phyxels (their velocity is prescribed).
void ImplicitDamping::apply_operator(InternalForces& forces, const Phyxels& p, double dt,
                                     std::span<const Vec3> x, std::span<Vec3> out) {
  forces.viscous(p, x, tmp_);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < static_cast<Index>(p.size()); ++i)
    out[i] = p.pinned[i] ? Vec3::Zero() : Vec3(p.mass[i] * x[i] - dt * tmp_[i]);
}

DampingSolve ImplicitDamping::apply(InternalForces& forces, const Phyxels& p, double dt,
                                    std::span<Vec3> v) {
  const Index n = static_cast<Index>(p.size());
  // r = b - A v* = dt f_visc(v*)
  forces.viscous(p, v, tmp_);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    r_[i] = p.pinned[i] ? Vec3::Zero() : Vec3(dt * tmp_[i]);
    z_[i] = r_[i] / p.mass[i];
    d_[i] = z_[i];
  }
  double rz = dot(p, r_, z_);
  // Converge the damping correction (v - v*) to `tolerance` of its first estimate, with a floor
  // of 1e-6 m/s so a body at rest does not chase round-off. CG keeps sum m v and sum x x m v
  // unchanged at every iteration (the residual carries no net force or torque), so stopping
  // early never breaks momentum conservation.
  const double r0 = std::sqrt(std::max(rz, 0.0));
  DampingSolve out;
  const double goal = std::max(tolerance_ * r0, 1e-6 * std::sqrt(total_mass_));
  while (std::sqrt(std::max(rz, 0.0)) > goal && out.iterations < max_iterations_) {
    apply_operator(forces, p, dt, d_, ad_);
    const double dad = dot(p, d_, ad_);
    if (!(dad > 0)) break;
    const double alpha = rz / dad;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      v[i] += alpha * d_[i];
      r_[i] -= alpha * ad_[i];
      z_[i] = r_[i] / p.mass[i];
    }
    const double rz_new = dot(p, r_, z_);
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) d_[i] = z_[i] + beta * d_[i];
    ++out.iterations;
  }
  return out;
}

std::size_t ImplicitDamping::state_bytes() const {
  return capacity_bytes(r_, z_, d_, ad_, tmp_);
}

}  // namespace pba
