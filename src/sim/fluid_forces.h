// Forces of the liquid phase (Keiser et al. 2005, "A Unified Lagrangian Approach to
// Solid-Fluid Animation", with the SPH kernels of Mueller et al. 2003): weakly compressible
// pressure and viscosity between phyxel pairs of the current SPH neighbourhoods, weighted by
// the pair's liquid fraction phi_ij = (phi_i + phi_j) / 2. Constructed only when a body melts.
//
//   rho_i = m_i w(0) + sum_j m_j w(r_ij)                        (poly6, H_ij)
//   p_i   = K_i max(0, rho_i / rho0_i - 1)                       (rho0_i: rho_i at the start)
//   f_i  += phi_ij m_i m_j (p_i / rho_i^2 + p_j / rho_j^2) s(r) x_ij / r        (spiky)
//   f_i  += phi_ij mu_ij V_i V_j (v_j - v_i) l(r),  V = m / rho              (viscosity)
// Every pair term is antisymmetric bit for bit, so linear momentum is conserved. The rest
// density comes from the phyxel masses in the initial configuration, so the start is at
// equilibrium; pressure is clamped at zero (no tensile instability, no artificial cohesion).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "sim/simulation_setup.h"
#include "sim/sph_neighbors.h"

namespace pba {

class FluidForces {
 public:
  FluidForces(const Phyxels& p, const SphNeighbors& nb, const SimulationSetup& setup);

  // Adds the liquid forces to `force` (reads p.liquid_fraction).
  void add_forces(const Phyxels& p, const SphNeighbors& nb, std::span<Vec3> force);

  // Largest stable step: 0.4 H / c_s for pressure waves (c_s = sqrt(K / rho0)) and
  // 0.125 rho0 H^2 / mu for viscosity, over the melting bodies.
  double stable_step() const { return stable_step_; }
  const std::vector<double>& rest_density() const { return rest_density_; }

  // Energy stored in the compressed liquid for the densities of the last add_forces: per unit
  // mass, the integral of p / rho^2 d rho, sum_i phi_i m_i K_i / rho0_i (ln(rho/rho0) + rho0/rho
  // - 1) over the phyxels above their rest density (the pressure is clamped at zero below it).
  double pressure_energy(const Phyxels& p) const;

  // rho_i for the current positions (SPH sum over nb's lists).
  static void compute_density(const Phyxels& p, const SphNeighbors& nb, std::vector<double>& out);
  static double row_density(const Phyxels& p, const SphNeighbors& nb, std::size_t i);

  // Its evolving state (sim/state_archive.h).
  template <class A>
  void state(A& a) {
    a(rest_density_, density_, pressure_, stable_step_);
  }

 private:
  std::vector<double> bulk_;       // K_i, Pa (0 for bodies that never melt)
  std::vector<double> viscosity_;  // mu_i, Pa s
  // density_ and pressure_ are of the last add_forces where the phyxel or a neighbour was liquid.
  std::vector<double> rest_density_, density_, pressure_;
  std::vector<std::uint8_t> wet_;  // phyxel or a neighbour liquid, at the last add_forces
  // Scratch of add_forces: p_i / rho_i^2 and m_i / rho_i per phyxel; per edge the pair's kernel
  // weight, squared distance, pressure and viscosity factors, and whether it has a force.
  std::vector<double> pressure_term_, fluid_volume_;
  std::vector<double> weight_, dist2_, pair_p_, pair_v_;
  std::vector<std::uint8_t> near_;
  // Per edge of the lists' build number constants_of_: H_ij, poly6_constant(H_ij) and the
  // spiky/viscosity factor 45 / (pi H_ij^6), which would otherwise cost two divisions per pair.
  std::vector<double> pair_h_, pair_poly6_, pair_spiky_;
  std::size_t constants_of_ = SIZE_MAX;
  double stable_step_ = 0;
};

}  // namespace pba
