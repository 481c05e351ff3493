// The static cantilever under gravity, shared by tests/sim/cantilever_test.cpp and
// bench/accuracy_bench.cpp: relaxation to equilibrium and the beam-theory reference.
#pragma once

#include <cmath>
#include <vector>

#include "sim/clamp_mirror.h"
#include "sim/simulator.h"

namespace pba::beam {

// How the root is held: pinned phyxels at rest behind the wall face x = 0, or the same phyxels
// as clamp ghosts mirroring the beam through that face (sim/clamp_mirror.h, docs/physics.md).
enum class Clamp { Pinned, Mirrored };

// Cubic lattice of cell centres, spacing a: `free_layers` layers along x in front of the wall
// face x = 0 and `clamp_layers` pinned ones behind it, n_h x n_h through the section (y and z
// from `y0`). Lattice volumes; material left to the caller.
inline BodySetup clamped_beam(int free_layers, int clamp_layers, int n_h, double a, Clamp clamp,
                              double y0 = 0) {
  BodySetup b;
  b.name = "beam";
  b.material.damping = 0;  // undamped unless the caller sets damping
  const int nx = free_layers + clamp_layers;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < n_h; ++j)
      for (int k = 0; k < n_h; ++k)
        b.rest.emplace_back((i + 0.5 - clamp_layers) * a, y0 + (j + 0.5) * a, y0 + (k + 0.5) * a);
  b.solid_volume = nx * n_h * n_h * a * a * a;
  for (const Vec3& x : b.rest) b.pinned.push_back(x.x() < 0);
  if (clamp == Clamp::Mirrored)
    b.ghosts = clamp_ghosts(b.rest, b.pinned, Vec3::Zero(), Vec3::UnitX(), a);
  return b;
}

struct StaticTip {
  double deflection = 0;  // m, downwards, mean over the last layer of phyxels
  double x = 0;           // mean rest x of that layer (theory is evaluated there)
  int quarters = 0;       // quarter periods until settled; 0 = did not settle
};

// The phyxels within one spacing of the free end (beam along x), and their mean displacement
// along `direction` (unit; default up): the tip probe of the static and the vibration studies.
struct TipProbe {
  TipProbe(const Phyxels& p, double length, double spacing, const Vec3& direction = Vec3::UnitY())
      : direction_(direction), p_(p) {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.rest[i].x() > length - spacing) index.push_back(i);
  }
  double displacement() const {
    double u = 0;
    for (std::size_t i : index) u += direction_.dot(p_.position[i] - p_.rest[i]);
    return u / index.size();
  }
  std::vector<std::size_t> index;

 private:
  Vec3 direction_;
  const Phyxels& p_;
};

// Dynamic relaxation of a beam of free length `length` along x, square `side` x `side`
// section, root at x = 0: mass-proportional velocity damping v *= exp(-c dt), c = 1.6 omega_1 of
// beam theory, about critical (c = 2 omega) for the somewhat softer discrete beam; it changes
// only the path, not the static equilibrium. Runs until the tip moves less than 1e-4 of its
// deflection over a quarter period (at least 6 quarters). The deflection is measured along
// `down` (unit: the direction of the load).
inline StaticTip relax_to_static_tip(Simulator& sim, const MaterialParams& m, double side,
                                     double length, double spacing, int max_quarters,
                                     const Vec3& down = -Vec3::UnitY()) {
  const double inertia = std::pow(side, 4) / 12, area = side * side;
  const double omega1 =
      1.8751 * 1.8751 / (length * length) * std::sqrt(m.young * inertia / (m.density * area));
  const double dt = sim.time_step();
  const double keep = std::exp(-1.6 * omega1 * dt);
  const long chunk = static_cast<long>(std::ceil(0.5 * M_PI / omega1 / dt));
  const Phyxels& p = sim.phyxels();
  const TipProbe tip(p, length, spacing, down);
  StaticTip r;
  for (int c = 1; c <= max_quarters; ++c) {
    for (long k = 0; k < chunk; ++k) {
      sim.step(dt);
      for (Vec3& v : sim.mutable_phyxels().velocity) v *= keep;
    }
    const double now = tip.displacement();
    const bool settled = c >= 6 && std::abs(now - r.deflection) < 1e-4 * std::abs(now);
    r.deflection = now;
    if (settled) {
      r.quarters = c;
      break;
    }
  }
  for (std::size_t i : tip.index) r.x += p.rest[i].x() / tip.index.size();
  return r;
}

// Small-deflection deflection at x of a cantilever of length l under its own weight (load
// rho g A per length): Euler-Bernoulli bending, plus Timoshenko's shear part when `shear`.
inline double cantilever_deflection(const MaterialParams& m, double side, double g, double x,
                                    double l, bool shear = true) {
  const double area = side * side, inertia = std::pow(side, 4) / 12, q = m.density * g * area;
  const double kappa = 10 * (1 + m.poisson) / (12 + 11 * m.poisson);  // Cowper, square section
  const double bending = q * x * x * (6 * l * l - 4 * l * x + x * x) / (24 * m.young * inertia);
  return shear ? bending + q * (l * x - 0.5 * x * x) / (kappa * m.mu() * area) : bending;
}

}  // namespace pba::beam
