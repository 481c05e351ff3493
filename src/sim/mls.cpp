#include "sim/mls.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "sim/kernel.h"

namespace pba {

MomentInverse invert_moment_matrix(const Vec3& xi, std::span<const std::uint32_t> neighbors,
                                   std::span<const Vec3> rest, double h, double min_ratio) {
  Mat3 a = Mat3::Zero();
  for (std::uint32_t j : neighbors) {
    const Vec3 x = rest[j] - xi;
    a += poly6_kernel(x.squaredNorm(), h) * x * x.transpose();
  }
  MomentInverse out;
  Eigen::SelfAdjointEigenSolver<Mat3> eig(a);
  Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
  const double largest = lambda[2];
  if (!(largest > 0.0)) return out;  // no neighbours at all: A^-1 = 0, F stays identity
  out.eigen_ratio = lambda[0] / largest;
  if (out.eigen_ratio >= min_ratio) {
    out.a_inv = a.inverse();
    return out;
  }
  out.regularized = true;
  for (int k = 0; k < 3; ++k) lambda[k] = std::max(lambda[k], min_ratio * largest);
  out.a_inv =
      eig.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  return out;
}

}  // namespace pba

namespace pba {

// Worked in the scaled coordinates s = x / h with weight (1 - |s|^2)^3 = w~ / h^6 so the
// matrices are O(1); d for the physical gradient is then w~ (L / h^8 x + N / h^9 q(x)).
SecondOrderStencil second_order_stencil(const Vec3& xi, std::span<const std::uint32_t> neighbors,
                                        std::span<const Vec3> rest, double h, double min_bias,
                                        double min_eigen_ratio, double max_stiffness) {
  SecondOrderStencil out;
  if (!(h > 0)) return out;
  Mat3 a = Mat3::Zero();
  Mat36 xq = Mat36::Zero();
  Mat6 qq = Mat6::Zero();
  for (std::uint32_t j : neighbors) {
    const Vec3 s = (rest[j] - xi) / h;
    const double t = 1.0 - s.squaredNorm();
    if (t <= 0) continue;
    const double w = poly6_falloff(t);
    const Vec6 q = quadratic_monomials(s);
    a += w * s * s.transpose();
    xq += w * s * q.transpose();
    qq += w * q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig_a(a);
  if (!(eig_a.eigenvalues()[2] > 0) || eig_a.eigenvalues()[0] < 1e-3 * eig_a.eigenvalues()[2])
    return out;
  const Mat3 a_inv = a.inverse();
  const Mat36 c = a_inv * xq;  // the linear fit's bias per quadratic monomial
  out.bias = c.norm();
  if (out.bias < min_bias) return out;
  const Mat6 schur = qq - xq.transpose() * c;
  Eigen::SelfAdjointEigenSolver<Mat6> eig(schur);
  const double largest = eig.eigenvalues()[5];
  if (!(largest > 0)) return out;
  // All well-determined quadratic directions, or none if they would raise the row's stiffness
  // sum_j |d_j|^2 above max_stiffness times the linear row's: that sets the stable step, and at
  // edges and corners it can grow several times. (Keeping only the cheaper directions there
  // was tried: it can make the gradient of other quadratic fields worse than the linear fit.)
  Vec6 inv = Vec6::Zero();
  for (int k = 0; k < 6; ++k)
    if (eig.eigenvalues()[k] > min_eigen_ratio * largest)
      inv[k] = 1.0 / eig.eigenvalues()[k], ++out.kept;
  const Mat6 s_pinv = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  const Mat36 n = -c * s_pinv;
  const Mat3 lin = a_inv - n * c.transpose();
  double linear_stiffness = 0, stiffness = 0;
  for (std::uint32_t j : neighbors) {
    const Vec3 s = (rest[j] - xi) / h;
    const double t = 1.0 - s.squaredNorm();
    if (t <= 0) continue;
    const double w = poly6_falloff(t);
    linear_stiffness += (w * (a_inv * s)).squaredNorm();
    stiffness += (w * (lin * s + n * quadratic_monomials(s))).squaredNorm();
  }
  out.stiffness_ratio = linear_stiffness > 0 ? stiffness / linear_stiffness : 0;
  if (out.stiffness_ratio > max_stiffness) out.kept = 0;
  if (out.kept == 0) return out;
  const double h8 = std::pow(h, 8);
  out.linear = lin / h8;
  out.quadratic = n / (h8 * h);
  out.used = true;
  return out;
}

}  // namespace pba
