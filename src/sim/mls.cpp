#include "sim/mls.h"

#include <Eigen/Eigenvalues>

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
