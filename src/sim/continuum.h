// Pointwise continuum mechanics (docs/method.md "Strain, stress, forces"): Green-Saint-Venant
// strain, isotropic Hooke stress (St. Venant-Kirchhoff), the volume term, all per unit rest
// volume.
#pragma once

#include "sim/phyxels.h"

namespace pba {

// E = 1/2 (F^T F - I)
inline Mat3 green_strain(const Mat3& f) {
  return 0.5 * (f.transpose() * f - Mat3::Identity());
}

// Second Piola-Kirchhoff stress S = lambda tr(E) I + 2 mu E (tensor shear: S_xy = 2 mu E_xy).
inline Mat3 hooke_stress(const Mat3& e, double lambda, double mu) {
  return lambda * e.trace() * Mat3::Identity() + 2.0 * mu * e;
}

// Strain energy density 1/2 E:S.
inline double strain_energy_density(const Mat3& e, const Mat3& s) {
  return 0.5 * (e.array() * s.array()).sum();
}

// d det(F) / dF = cof(F): columns f1 x f2, f2 x f0, f0 x f1 (not its transpose: see the
// pitfalls in docs/method.md).
inline Mat3 cofactor(const Mat3& f) {
  Mat3 c;
  c.col(0) = f.col(1).cross(f.col(2));
  c.col(1) = f.col(2).cross(f.col(0));
  c.col(2) = f.col(0).cross(f.col(1));
  return c;
}

}  // namespace pba
