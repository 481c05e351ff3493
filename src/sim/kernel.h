// Smoothing kernel of MKN04: w(r, h) = 315 / (64 pi h^9) (h^2 - r^2)^3 for r < h.
#pragma once

#include <numbers>

namespace pba {

// The kernel's falloff without its constant, from t = h^2 - r^2 (unnormalised: the simulator's
// w~, w = poly6_constant(h) w~) or t = 1 - r^2 / h^2 (normalised to 1 at the centre: the surface
// code); 0 outside the support (t <= 0). The one place the cube is written.
inline double poly6_falloff(double t) {
  return t > 0 ? t * t * t : 0.0;
}

// The constant factor 315 / (64 pi h^9).
inline double poly6_constant(double h) {
  const double h2 = h * h;
  return 315.0 / (64.0 * std::numbers::pi * (h2 * h2 * h2 * h2 * h));
}

// With the constant poly6_constant(h) computed once by the caller (the same bits).
inline double poly6_kernel(double r2, double h, double constant) {
  const double h2 = h * h;
  if (r2 >= h2) return 0.0;
  return constant * poly6_falloff(h2 - r2);
}

inline double poly6_kernel(double r2, double h) {
  return poly6_kernel(r2, h, poly6_constant(h));
}

}  // namespace pba
