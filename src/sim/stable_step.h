// The explicit step limit measured on the discrete operator: symplectic Euler is stable for
// dt < 2 / omega_max, where omega_max^2 is the largest eigenvalue of M^-1 K (K the stiffness
// at the rest state). The wave-speed CFL formula misses the stiffer boundary phyxels (one-sided
// MLS neighbourhoods have larger d_ij), so the simulator takes the smaller of the two.
#pragma once

#include "sim/internal_forces.h"

namespace pba {

// Largest omega^2 of M^-1 K at the current positions by power iteration with the Rayleigh
// quotient (converges from below; one force evaluation per iteration and one more). `direction`
// carries the iterate between calls (warm start): empty on the first call. At an unstressed
// rest state (the set-up) the iteration is shifted and needs about half the iterations.
// p.force is used as a work vector (left with the forces at the current positions).
double max_stiffness_eigenvalue(InternalForces& forces, Phyxels& p, std::vector<Vec3>& direction,
                                int iterations);

}  // namespace pba
