// Finite-difference check of InternalForces: forces must be minus the energy's gradient.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>

#include "sim/internal_forces.h"

namespace pba::test {

// Largest |f_ic + dU/dx_ic| (central differences of InternalForces::energy, step eps) over the
// phyxels i that `checked(i)` selects, relative to the largest force in f.
template <typename Checked>
double worst_force_error(Phyxels& p, const InternalForces& forces, std::span<const Vec3> f,
                         Checked checked, double eps = 1e-6) {
  double fscale = 0;
  for (const Vec3& v : f) fscale = std::max(fscale, v.norm());
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!checked(i)) continue;
    for (int c = 0; c < 3; ++c) {
      const double x0 = p.position[i][c];
      p.position[i][c] = x0 + eps;
      const double up = forces.energy(p).total();
      p.position[i][c] = x0 - eps;
      const double down = forces.energy(p).total();
      p.position[i][c] = x0;
      worst = std::max(worst, std::abs(-(up - down) / (2 * eps) - f[i][c]) / fscale);
    }
  }
  return worst;
}

}  // namespace pba::test
