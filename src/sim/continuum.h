// Pointwise continuum mechanics (docs/method.md "Strain, stress, forces"): Green-Saint-Venant
// strain, isotropic Hooke stress (St. Venant-Kirchhoff), stable neo-Hookean, the volume term, all
// per unit rest volume.
#pragma once

#include <algorithm>
#include <cmath>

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

// Stable neo-Hookean (Smith, de Goes and Kim 2018, without the log term) on the elastic part of
// the deformation, with Lame parameters mapped so it linearises to the same Hooke law as StVK:
//   Psi = mu/2 (tr C_e - 3) + l/2 (J_e - a)^2 - mu^2 / (2 l),  l = lambda + mu,  a = 1 + mu / l,
// with tr C_e = tr(F^T F) - 2 tr(eps_p) and J_e = det(F) g, g = det(I + 2 eps_p)^-1/2 the volume
// the plastic strain took (1 without plasticity). The J term is defined for J_e <= 0 too, and its
// force keeps pointing towards J_e = a: an inverted phyxel is pushed back.
struct NeoHookean {
  double mu, l, a;
  NeoHookean(double lambda, double mu_) : mu(mu_), l(lambda + mu_), a(1 + mu_ / (lambda + mu_)) {}
  // dPsi/dF.
  Mat3 piola(const Mat3& f, double g) const {
    return mu * f + l * (f.determinant() * g - a) * g * cofactor(f);
  }
  double energy_density(const Mat3& f, double trace_plastic, double g) const {
    const double dj = f.determinant() * g - a;
    return 0.5 * mu * ((f.transpose() * f).trace() - 2 * trace_plastic - 3) + 0.5 * l * dj * dj -
           mu * mu / (2 * l);
  }
};

// g of NeoHookean for the plastic strain eps_p: det(I + 2 eps_p)^-1/2 (the bound on |eps_p| keeps
// the determinant positive; the floor is a guard, never reached by the plasticity stage).
inline double plastic_volume_factor(const Mat3& plastic_strain) {
  const double det = (Mat3::Identity() + 2.0 * plastic_strain).determinant();
  return 1.0 / std::sqrt(std::max(det, 1e-6));
}

}  // namespace pba
