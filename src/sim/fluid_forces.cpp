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
  pressure_term_.resize(n);
  fluid_volume_.resize(n);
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
  // Each pair's terms are the same bits from either end (the squared distance, H_ij, phi_ij,
  // m_i m_j, p_i / rho_i^2 + p_j / rho_j^2 and V_i V_j are symmetric, x_ij and v_ij change sign
  // exactly), so they are computed once, by the row of the lower index, and written to both
  // rows' edges (nb.mirror()); each row then sums its own edges in its own order, as before.
  const std::vector<std::uint32_t>& mirror = nb.mirror();
  const std::size_t edges = l.edge_count();
  weight_.resize(edges);
  dist2_.resize(edges);
  pair_p_.resize(edges);
  pair_v_.resize(edges);
  near_.resize(edges);
  if (constants_of_ != nb.rebuilds()) {  // H_ij and the kernels' constants, per pair of a build
    constants_of_ = nb.rebuilds();
    pair_h_.resize(edges);
    pair_poly6_.resize(edges);
    pair_spiky_.resize(edges);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
      for (std::uint32_t e = l.offset[i]; e < l.offset[i + 1]; ++e) {
        const double h = nb.pair_support(i, l.index[e]);
        pair_h_[e] = h;
        pair_poly6_[e] = poly6_constant(h);
        pair_spiky_[e] = kernel_factor(h);
      }
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i)
    for (std::uint32_t e = nb.upper(i); e < l.offset[i + 1]; ++e) {
      const std::size_t j = l.index[e];
      if (!(wet_[i] || wet_[j])) continue;
      const double r2 = (p.position[j] - p.position[i]).squaredNorm();
      dist2_[e] = r2;
      weight_[e] = weight_[mirror[e]] = poly6_kernel(r2, pair_h_[e], pair_poly6_[e]);
    }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!wet_[i]) continue;
    double rho = p.mass[i] * poly6_kernel(0.0, nb.support(i));
    for (std::uint32_t e = l.offset[i]; e < l.offset[i + 1]; ++e)
      rho += p.mass[l.index[e]] * weight_[e];
    density_[i] = rho;
    pressure_[i] = bulk_[i] * std::max(0.0, density_[i] / rest_density_[i] - 1.0);
    pressure_term_[i] = pressure_[i] / (density_[i] * density_[i]);
    fluid_volume_[i] = p.mass[i] / density_[i];
  }
  // A pair with liquid (phi_ij > 0) has both ends wet, so their densities and pressures are
  // current.
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    for (std::uint32_t e = nb.upper(i); e < l.offset[i + 1]; ++e) {
      const std::size_t j = l.index[e];
      if (!(wet_[i] || wet_[j])) continue;
      near_[e] = near_[mirror[e]] = false;
      const double phi = 0.5 * (p.liquid_fraction[i] + p.liquid_fraction[j]);
      if (phi <= 0) continue;
      const double r = std::sqrt(dist2_[e]);
      if (r <= 0) continue;
      const double h = pair_h_[e];
      if (r >= h) continue;  // the lists hold a skin beyond the support
      const double c = pair_spiky_[e], t = h - r;
      const double mm = p.mass[i] * p.mass[j];
      pair_p_[e] = pair_p_[mirror[e]] =
          phi * mm * (pressure_term_[i] + pressure_term_[j]) * (c * t * t) / r;
      const double mu = 0.5 * (viscosity_[i] + viscosity_[j]);
      const double vv = fluid_volume_[i] * fluid_volume_[j];
      pair_v_[e] = pair_v_[mirror[e]] = phi * mu * vv * (c * t);
      near_[e] = near_[mirror[e]] = true;
    }
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!wet_[i]) continue;
    Vec3 f = Vec3::Zero();
    for (std::uint32_t e = l.offset[i]; e < l.offset[i + 1]; ++e) {
      if (!near_[e]) continue;
      const std::size_t j = l.index[e];
      f += pair_p_[e] * Vec3(p.position[i] - p.position[j]);
      f += pair_v_[e] * Vec3(p.velocity[j] - p.velocity[i]);
    }
    force[i] += f;
  }
}

}  // namespace pba
