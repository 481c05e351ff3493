// Moving-least-squares moment matrix of one phyxel (PAPER.md "Displacement gradient"):
// A_i = sum_j x_ij x_ij^T w_ij, inverted once in the rest state.
#pragma once

#include <cstdint>
#include <span>

#include "sim/phyxels.h"

namespace pba {

struct MomentInverse {
  Mat3 a_inv = Mat3::Zero();
  double eigen_ratio = 0.0;  // smallest / largest eigenvalue of A (1 = isotropic)
  bool regularized = false;  // small eigenvalues were raised to min_ratio * largest
};

// Inverse of A for phyxel i with the given neighbours and support h. Eigenvalues below
// min_ratio * largest are raised to that floor (a regularised inverse), so a one-layer sheet
// or a rod gets a finite A^-1 whose well-determined directions are exact.
MomentInverse invert_moment_matrix(const Vec3& xi, std::span<const std::uint32_t> neighbors,
                                   std::span<const Vec3> rest, double h, double min_ratio);

}  // namespace pba
