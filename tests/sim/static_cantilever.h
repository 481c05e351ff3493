// The static cantilever under gravity, shared by tests/sim/cantilever_test.cpp and
// bench/accuracy_bench.cpp: relaxation to equilibrium and the beam-theory reference.
#pragma once

#include <cmath>
#include <vector>

#include "sim/simulator.h"

namespace pba::beam {

struct StaticTip {
  double deflection = 0;  // m, downwards, mean over the last layer of phyxels
  double x = 0;           // mean rest x of that layer (theory is evaluated there)
  int quarters = 0;       // quarter periods until settled; 0 = did not settle
};

// Dynamic relaxation of a beam of free length `length` along x, square `side` x `side`
// section, root at x = 0: mass-proportional velocity damping v *= exp(-c dt), c = 1.6 omega_1 of
// beam theory, about critical (c = 2 omega) for the somewhat softer discrete beam; it changes
// only the path, not the static equilibrium. Runs until the tip moves less than 1e-4 of its
// deflection over a quarter period (at least 6 quarters).
inline StaticTip relax_to_static_tip(Simulator& sim, const MaterialParams& m, double side,
                                     double length, double spacing, int max_quarters) {
  const double inertia = std::pow(side, 4) / 12, area = side * side;
  const double omega1 =
      1.8751 * 1.8751 / (length * length) * std::sqrt(m.young * inertia / (m.density * area));
  const double dt = sim.time_step();
  const double keep = std::exp(-1.6 * omega1 * dt);
  const long chunk = static_cast<long>(std::ceil(0.5 * M_PI / omega1 / dt));
  const Phyxels& p = sim.phyxels();
  std::vector<std::size_t> tip;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.rest[i].x() > length - spacing) tip.push_back(i);
  const auto deflection = [&] {
    double u = 0;
    for (std::size_t i : tip) u += p.rest[i].y() - p.position[i].y();
    return u / tip.size();
  };
  StaticTip r;
  for (int c = 1; c <= max_quarters; ++c) {
    for (long k = 0; k < chunk; ++k) {
      sim.step(dt);
      for (Vec3& v : sim.mutable_phyxels().velocity) v *= keep;
    }
    const double now = deflection();
    const bool settled = c >= 6 && std::abs(now - r.deflection) < 1e-4 * std::abs(now);
    r.deflection = now;
    if (settled) {
      r.quarters = c;
      break;
    }
  }
  for (std::size_t i : tip) r.x += p.rest[i].x() / tip.size();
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
