#include "sim/fluid_forces.h"

#include <cmath>
#include <numbers>

#include "sim/deterministic_sum.h"
#include "sim/kernel.h"
#include "util/error.h"

namespace pba {

namespace {
using Index = std::ptrdiff_t;

// Mueller et al. 2003: spiky gradient magnitude 45 / (pi h^6) (h - r)^2 and viscosity
// Laplacian 45 / (pi h^6) (h - r).
// Both share the factor 45 / (pi h^6) (no std::pow: this runs per pair and step).
double kernel_factor(double h) {
  const double h2 = h * h;
  return 45.0 / (std::numbers::pi * (h2 * h2 * h2));
}
}  // namespace

FluidForces::FluidForces(const Phyxels& p, const SphNeighbors& nb, const SimulationSetup& setup) {
  const std::size_t n = p.size();
  bulk_.assign(n, 0.0);
  viscosity_.assign(n, 0.0);
  compute_density(p, nb, rest_density_);
  stable_step_ = INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const BodySetup& b = setup.bodies[p.body[i]];
    if (!b.melting) continue;
    const MaterialParams& m = b.material;
    bulk_[i] = b.melting->bulk_modulus > 0 ? b.melting->bulk_modulus : m.lambda() + 2 * m.mu() / 3;
    viscosity_[i] = b.melting->viscosity;
    const double h = nb.support(i), rho = rest_density_[i];
    stable_step_ = std::min(stable_step_, 0.4 * h / std::sqrt(bulk_[i] / rho));
    if (viscosity_[i] > 0)
      stable_step_ = std::min(stable_step_, 0.125 * rho * h * h / viscosity_[i]);
  }
  density_ = rest_density_;
  pressure_.assign(n, 0.0);
}

double FluidForces::row_density(const Phyxels& p, const SphNeighbors& nb, std::size_t i) {
  const NeighborList& l = nb.list();
  double rho = p.mass[i] * poly6_kernel(0.0, nb.support(i));
  for (std::uint32_t e = l.offset[i]; e < l.offset[i + 1]; ++e) {
    const std::size_t j = l.index[e];
    rho += p.mass[j] *
           poly6_kernel((p.position[j] - p.position[i]).squaredNorm(), nb.pair_support(i, j));
  }
  return rho;
}

void FluidForces::compute_density(const Phyxels& p, const SphNeighbors& nb,
                                  std::vector<double>& out) {
  const Index n = static_cast<Index>(p.size());
  out.resize(n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) out[i] = row_density(p, nb, i);
}

double FluidForces::pressure_energy(const Phyxels& p) const {
  return deterministic_sum<double>(p.size(), [&](std::size_t i) {
    const double ratio = density_[i] / rest_density_[i];
    if (!(ratio > 1.0) || bulk_[i] == 0) return 0.0;
    const double per_mass = bulk_[i] / rest_density_[i] * (std::log(ratio) + 1.0 / ratio - 1.0);
    return p.liquid_fraction[i] * p.mass[i] * per_mass;
  });
}

void FluidForces::add_forces(const Phyxels& p, const SphNeighbors& nb, std::span<Vec3> force) {
  const NeighborList& l = nb.list();
  const Index n = static_cast<Index>(p.size());
  // Only a pair with some liquid has a force (phi_ij > 0), so only a phyxel that is liquid or
  // has a liquid neighbour needs its density and pressure; the others keep their last ones.
  wet_.resize(n);
  std::size_t wet = 0;
#pragma omp parallel for schedule(static) reduction(+ : wet)
  for (Index i = 0; i < n; ++i) {
    bool w = p.liquid_fraction[i] > 0;
    for (std::uint32_t e = l.offset[i]; !w && e < l.offset[i + 1]; ++e)
      w = p.liquid_fraction[l.index[e]] > 0;
    wet_[i] = w;
    wet += w;
  }
  if (wet == 0) return;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!wet_[i]) continue;
    density_[i] = row_density(p, nb, i);
    pressure_[i] = bulk_[i] * std::max(0.0, density_[i] / rest_density_[i] - 1.0);
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!wet_[i]) continue;
    Vec3 f = Vec3::Zero();
    const double pi_term = pressure_[i] / (density_[i] * density_[i]);
    const double vi = p.mass[i] / density_[i];
    for (std::uint32_t e = l.offset[i]; e < l.offset[i + 1]; ++e) {
      const std::size_t j = l.index[e];
      const double phi = 0.5 * (p.liquid_fraction[i] + p.liquid_fraction[j]);
      if (phi <= 0) continue;
      const Vec3 d = p.position[i] - p.position[j];
      const double r = d.norm();
      if (r <= 0) continue;
      const double h = nb.pair_support(i, j);
      if (r >= h) continue;  // the lists hold a skin beyond the support
      const double c = kernel_factor(h), t = h - r;
      const double pj_term = pressure_[j] / (density_[j] * density_[j]);
      const double mm = p.mass[i] * p.mass[j];
      f += (phi * mm * (pi_term + pj_term) * (c * t * t) / r) * d;
      const double mu = 0.5 * (viscosity_[i] + viscosity_[j]);
      const double vv = vi * (p.mass[j] / density_[j]);
      f += (phi * mu * vv * (c * t)) * Vec3(p.velocity[j] - p.velocity[i]);
    }
    force[i] += f;
  }
}

}  // namespace pba
