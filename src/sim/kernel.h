// Smoothing kernel of MKN04: w(r, h) = 315 / (64 pi h^9) (h^2 - r^2)^3 for r < h.
#pragma once

#include <numbers>

namespace pba {

// The constant factor 315 / (64 pi h^9).
inline double poly6_constant(double h) {
  const double h2 = h * h;
  return 315.0 / (64.0 * std::numbers::pi * (h2 * h2 * h2 * h2 * h));
}

inline double poly6_kernel(double r2, double h) {
  const double h2 = h * h;
  if (r2 >= h2) return 0.0;
  const double t = h2 - r2;
  return poly6_constant(h) * (t * t * t);
}

}  // namespace pba
