// Moving-least-squares moment matrix of one phyxel (docs/method.md, MLS gradient):
// A_i = sum_j x_ij x_ij^T w_ij, inverted once in the rest state; and the second-order
// correction of the gradient where the neighbourhood is one-sided (docs/physics.md).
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

// Quadratic monomials of x: (x^2, y^2, z^2, xy, xz, yz).
inline Vec6 quadratic_monomials(const Vec3& x) {
  Vec6 q;
  q << x.x() * x.x(), x.y() * x.y(), x.z() * x.z(), x.x() * x.y(), x.x() * x.z(), x.y() * x.z();
  return q;
}

// Second-order MLS stencil: d_ij = w~_ij (linear x_ij + quadratic q(x_ij)), the gradient
// coefficients of a weighted least-squares fit of u_j - u_i by a linear plus quadratic
// polynomial. The linear fit alone returns, at a one-sided (surface) phyxel, the gradient of a
// point inside the body for curved fields (its bias is the third moment C = A^-1 sum w x q^T);
// the quadratic terms remove that bias. Quadratic directions the neighbourhood cannot tell
// from linear ones (y^2 = -a y on a face two layers deep) are left out through a truncated
// pseudo-inverse of the Schur complement S = sum w q~ q~^T, q~ = q - C^T x, so affine fields
// stay exact whatever is truncated. A row whose stiffness sum_j |d_ij|^2 would grow above
// max_stiffness times the linear row's (it sets the stable step) stays linear. `used` is false
// where the linear fit is already unbiased
// (|C| / h < min_bias, e.g. the interior of a lattice) or A is ill-conditioned.
struct SecondOrderStencil {
  Mat3 linear = Mat3::Zero();  // replaces M_i = (sum_j w~ x x^T)^-1
  Mat36 quadratic = Mat36::Zero();
  double bias = 0;             // |C| / h, the first-order fit's third-moment bias
  int kept = 0;                // quadratic directions kept
  double stiffness_ratio = 0;  // sum_j |d_ij|^2 over the linear row's
  bool used = false;
};
SecondOrderStencil second_order_stencil(const Vec3& xi, std::span<const std::uint32_t> neighbors,
                                        std::span<const Vec3> rest, double h, double min_bias,
                                        double min_eigen_ratio, double max_stiffness);

}  // namespace pba
