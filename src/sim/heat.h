// Heat: per-phyxel temperature, SPH heat diffusion, exchange with hot or cold colliders and the
// ambient air, and the melting state that follows the temperature (docs/method.md "Heat and
// melting"). Constructed only when a body has thermal parameters.
//
// Diffusion, in the conservative pairwise form of Cleary & Monaghan (1999):
//   C_i dT_i/dt = sum_j K_ij (T_j - T_i),   C_i = m_i c_i,
//   K_ij = V_i V_j 2 k_ij (-w'(r)/r),  k_ij = 2 k_i k_j / (k_i + k_j),  w = poly6 with H_ij,
// so K_ij = K_ji and the heat i gains from j is exactly what j loses: an insulated body keeps
// sum_i C_i T_i to round-off. Explicit steps are stable (and keep the maximum principle) for
// dt <= C_i / sum_j K_ij, which is the dt <= C rho c h^2 / k limit of the brief in SPH form; the
// stage substeps itself to half that bound, so it never limits the mechanical step.
//
// Exchange (operator split, integrated exactly, so unconditionally stable):
//   collider: C_i dT_i/dt = H_c a_i (T_c - T_i) for phyxels touching it, a_i = V_i^(2/3);
//   air:      C_i dT_i/dt = H_air a_i (T_air - T_i), a_i = V_i |sum_j V_j grad w_ij| (the SPH
//             colour-field gradient: ~0 inside, the phyxel's share of the surface area at it).
//
// Heat changes over ~0.1-1 s, the mechanics over a substep ~1e4 times shorter, so one step()
// may cover many substeps (the simulator lumps them, up to max_interval()). Only the exchange
// with colliders runs every substep (touch_colliders): whether a phyxel touches one can change
// from one substep to the next, and sampling it once per step would heat a bouncing phyxel for
// a whole step or not at all.
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include "sim/simulation_setup.h"
#include "sim/sph_neighbors.h"

namespace pba {

class Heat {
 public:
  // Fills p.temperature, p.liquid_fraction and p.stiffness_scale. `contact_radius` is each
  // phyxel's radius against colliders: within 1.5 of it a phyxel touches the collider.
  // `rest` are the elastic (rest-state) neighbourhoods the stiffness scale is averaged over.
  Heat(Phyxels& p, const Neighborhoods& rest, const SimulationSetup& setup,
       std::span<const double> contact_radius);

  // Diffusion and the exchange with the air over dt, then liquid fraction and stiffness scale.
  void step(Phyxels& p, const SphNeighbors& nb, double dt);
  // The exchange with hot or cold colliders over one substep dt.
  void touch_colliders(Phyxels& p, double dt);
  // A phyxel warmed or cooled by a collider since the last step() would have its liquid
  // fraction moved by more than the step limit below: step now.
  bool phase_due() const { return phase_lag_ > kLiquidFractionPerStep; }
  static constexpr double kLiquidFractionPerStep = 0.05;
  // The longest dt the next step() should cover, from the last one: a quarter of the time
  // constant of the fastest diffusion and air exchange (the explicit diffusion bound is
  // C_i / sum_j K_ij), and for a melting body the time in which the fastest-changing phyxel's
  // liquid fraction moves by kLiquidFractionPerStep (the stiffness follows it in steps that
  // small). 0 before the first step.
  double max_interval() const { return max_interval_; }
  // Liquid fraction phi_i from T_i (reversible: see heat.cpp); stiffness scale s_i = sigma_i
  // * mean_j sigma_j over i's elastic neighbours, sigma = liquid_stiffness + (1 - liquid_stiffness)
  // (1 - phi)^3. The mean matters: a phyxel's elastic energy ties it to its rest-state neighbours,
  // so a solid phyxel whose neighbours have melted must lose its stiffness too, or it holds them
  // (and itself) in the old shape, hovering above the puddle.
  void update_phase(Phyxels& p);

  // Diffusion only (no exchange), over dt, with substeps: the conservative core. Returns the
  // largest sum_j K_ij / C_i (1/s).
  double diffuse(Phyxels& p, const SphNeighbors& nb, double dt);
  // sum_i m_i c_i T_i (J, relative to 0 K) over phyxels with thermal parameters.
  double heat_energy(const Phyxels& p) const;
  bool melts() const { return melts_; }
  // Changes the temperature of the k-th heat-exchanging collider (SimulationSetup::collider_heat
  // order), e.g. a plate switched off.
  void set_collider_temperature(std::size_t k, double t) { collider_heat_.at(k).temperature = t; }
  std::size_t diffusion_substeps() const { return substeps_; }
  std::size_t steps() const { return steps_; }  // calls of step()

  // Its evolving state (sim/state_archive.h).
  template <class A>
  void state(A& a) {
    a(conductivity_, capacity_, touch_radius_, own_scale_, edge_k_, flux_, substeps_, steps_,
      max_interval_, phase_lag_);
  }

 private:
  // Returns the largest H_air a_i / C_i (1/s).
  double exchange_air(Phyxels& p, const SphNeighbors& nb, double dt);

  std::vector<Collider> colliders_;          // those that exchange heat
  std::vector<ColliderHeat> collider_heat_;  // matching colliders_
  double air_temperature_ = 0, air_heat_transfer_ = 0;
  std::vector<double> conductivity_;  // k_i, 0 for bodies without heat
  std::vector<double> capacity_;      // C_i = m_i c_i, 0 = not thermal (temperature fixed)
  std::vector<std::optional<MeltingParams>> melting_;  // per body
  std::vector<double> touch_radius_;
  const Neighborhoods& rest_;
  std::vector<double> own_scale_;  // sigma_i
  bool melts_ = false;
  std::vector<double> edge_k_;  // K_ij per edge of the current neighbour list
  std::vector<double> flux_;    // sum_j K_ij (T_j - T_i) per phyxel
  std::size_t substeps_ = 0, steps_ = 0;
  double max_interval_ = 0;
  double phase_lag_ = 0;  // largest |phi(T_i) - phi_i| of the phyxels touch_colliders changed
  std::vector<double> liquid_before_;  // liquid fractions before a step's update_phase
};

}  // namespace pba
