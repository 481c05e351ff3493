// Small phyxel bodies for the simulator tests, independent of the geometry module.
#pragma once

#include <random>

#include "sim/simulation_setup.h"

namespace pba::test {

// Total linear and angular momentum (about the origin) of the phyxels.
inline Vec3 momentum(const Phyxels& p) {
  Vec3 s = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) s += p.mass[i] * p.velocity[i];
  return s;
}
inline Vec3 angular_momentum(const Phyxels& p) {
  Vec3 s = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) s += p.mass[i] * p.position[i].cross(p.velocity[i]);
  return s;
}

// A jittered cubic lattice filling [0, nx*a] x [0, ny*a] x [0, nz*a] (cell centres).
inline BodySetup lattice_box(int nx, int ny, int nz, double a, double jitter, unsigned seed = 1) {
  BodySetup b;
  b.name = "box";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter * a, jitter * a);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        b.rest.emplace_back((i + 0.5) * a + u(rng), (j + 0.5) * a + u(rng), (k + 0.5) * a + u(rng));
  b.solid_volume = nx * ny * nz * a * a * a;
  b.material.density = 1000;
  b.material.young = 1e5;
  b.material.poisson = 0.3;
  b.material.damping = 0;  // undamped unless the test sets damping
  return b;
}

inline SimulationSetup single_body(BodySetup b, Vec3 gravity = Vec3::Zero()) {
  SimulationSetup s;
  s.bodies.push_back(std::move(b));
  s.gravity = gravity;
  return s;
}

}  // namespace pba::test
